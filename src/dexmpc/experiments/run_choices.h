/// \file
/// The choices among a run's options (experiments/run_options.h) as enums, and the one spelling
/// of each value at the edges (the command line, Python's keywords, files, the launcher's argv).
/// Inside the library a choice is its enum; text is parsed into it (FromName) and printed from it
/// (NameOf) only where it enters or leaves.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "dexmpc/agent/agent.h"
#include "dexmpc/core/sphere_cylinder_collision.h"

namespace dexmpc {

/// The plant a run drives (experiments/plant_factory.h).
enum class PlantKind {
  kWorld,        ///< "world": the world model through the simulated robot and its PD controller
  kPlanning,     ///< "planning": the planning model as its own world, controls applied as planned
  kDistributed,  ///< "distributed": the world through the distributed system's nodes, in one process
};

/// Where the planner's state comes from.
enum class StateSource {
  kEstimate,  ///< "estimate": the estimator's, from the encoders and the motion capture
  kTruth,     ///< "truth": the simulated world's (a diagnostic)
};

/// The simulated world's hidden kinematic errors (docs/calibration.md).
enum class WorldHiddenErrors {
  kFromSeed,  ///< "default": drawn from the run's seed
  kNone,      ///< "none": a world without them (a diagnostic)
};

/// Each enum's values with their names, in documentation order (the first is the default).
template <typename E>
struct EnumNames;

template <>
struct EnumNames<PlantKind> {
  static constexpr std::pair<PlantKind, const char*> kNames[] = {
      {PlantKind::kWorld, "world"}, {PlantKind::kPlanning, "planning"}, {PlantKind::kDistributed, "distributed"}};
};
template <>
struct EnumNames<StateSource> {
  static constexpr std::pair<StateSource, const char*> kNames[] = {{StateSource::kEstimate, "estimate"},
                                                                   {StateSource::kTruth, "truth"}};
};
template <>
struct EnumNames<WorldHiddenErrors> {
  static constexpr std::pair<WorldHiddenErrors, const char*> kNames[] = {{WorldHiddenErrors::kFromSeed, "default"},
                                                                         {WorldHiddenErrors::kNone, "none"}};
};
template <>
struct EnumNames<SphereCylinderCollider> {
  static constexpr std::pair<SphereCylinderCollider, const char*> kNames[] = {
      {SphereCylinderCollider::kAnalytic, "analytic"}, {SphereCylinderCollider::kMuJoCo, "mujoco"}};
};
/// The run mode: the agent's.
template <>
struct EnumNames<AgentMode> {
  static constexpr std::pair<AgentMode, const char*> kNames[] = {{AgentMode::kLockstep, "lockstep"},
                                                                 {AgentMode::kRealTime, "realtime"}};
};

/// The name of a value ("" for a value without one, which no enum above has).
template <typename E>
const char* NameOf(E value) {
  for (const auto& [v, name] : EnumNames<E>::kNames) {
    if (v == value) return name;
  }
  return "";
}

/// The value of a name; nullopt for a name that is none of them.
template <typename E>
std::optional<E> FromName(std::string_view name) {
  for (const auto& [v, n] : EnumNames<E>::kNames) {
    if (name == n) return v;
  }
  return std::nullopt;
}

/// Every name, in documentation order.
template <typename E>
std::vector<std::string> NamesOf() {
  std::vector<std::string> names;
  for (const auto& [v, n] : EnumNames<E>::kNames) names.emplace_back(n);
  return names;
}

}  // namespace dexmpc
