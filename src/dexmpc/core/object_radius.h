/// \file
/// The held object's radius as a model describes it, and changes of it: the round geoms of the
/// object's body (core/platform.h; cylinders, capsules, spheres: its body, side and lip) all grow or shrink by the
/// same amount. The world's variations (world/world_variation.h) make a world whose object is not
/// the model's; the planner (planners/ilqg/ilqg_planner.h) follows the radius the estimator
/// identifies (estimation/held_object_radius.h).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

namespace dexmpc {

/// A change of the object's radius must leave every round geom larger than this (m).
inline constexpr double kMinObjectRadius = 0.001;

class ObjectRadius {
 public:
  /// The round geoms of m's body `body`, remembering their radii as the model has them now.
  /// Throws InputError naming `path` when the body is not m's or has no cylinder.
  ObjectRadius(const mjModel* m, int body, const std::string& path);
  /// The same, or nothing for a body without a cylinder.
  static std::optional<ObjectRadius> Find(const mjModel* m, int body);

  int body() const { return body_; }
  /// The object's main cylinder, the largest by volume: the radius a change is told against.
  int main_cylinder() const { return main_cylinder_; }
  double radius() const { return main_radius_; }
  /// The smallest radius of the round geoms: a change must leave it above kMinObjectRadius.
  double smallest_radius() const;

  /// Sets every round geom's radius to its remembered one plus `change` (m) in m (a model of the
  /// same layout, e.g. a copy), with the broad phase's bounding spheres. The inertia is left as it
  /// is. No allocation. The caller checks that the change leaves every radius positive.
  void Apply(mjModel* m, double change) const;

 private:
  int body_ = -1;
  int main_cylinder_ = -1;
  double main_radius_ = 0;
  std::vector<int> geoms_;
  std::vector<double> radii_;  // geoms_' radii at construction
};

}  // namespace dexmpc
