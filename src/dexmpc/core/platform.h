/// \file
/// The platform in a model: its arms, the object, the target and the bases' and object's markers,
/// found by name once, where the model is made (like mjModel to MuJoCo, or Model to Pinocchio).
/// Every part of dexmpc that reads or drives an arm's joints, motors, base or fingertip, or reads
/// the object or the target, takes its ids and addresses from a const Platform; nothing else looks
/// these elements up by name. A Platform holds ids only: it stays valid for the model it was built
/// from and for any copy of it (CopyModel), and its holder keeps it beside that model (Task,
/// SimulatedWorld).
///
/// The elements are the ones the model generator (tools/models/generate_phantom.py) writes.
/// An arm i is the set named arm{i}_...:
/// ```
///   joints    arm{i}_yaw, arm{i}_thigh, arm{i}_shin   hinges, in this order
///   motors    of the same names, each driving its joint (the plan's controls for the arm)
///   bodies    arm{i}_base (a mocap body: the base as seen by markers), arm{i}_turntable (the
///             chain's root: a child of the base, or of the world body), arm{i}_thigh, arm{i}_shin
///   sites     arm{i}_tip (the fingertip's centre, on the shin); optional: arm{i}_tip_marker, and
///             arm{i}_base_marker0, 1, ... on the base
///   geom      optional: arm{i}_tip (the fingertip sphere)
///   kind      optional: <text name="phantom:arm{i}" data="premium_1.0"> or "premium_1.5", the
///             Phantom model the arm is (its nominal calibration and gains); default premium_1.0
///   crank     optional: `<numeric name="phantom:arm{i}_crank_moment" data="G"/>`, the first
///             moment (kg m, along the shin) of the parallelogram's crank that turns with the
///             shin's angle about the shoulder; the world models carry it (world/world_variation.h)
/// ```
/// Arms are numbered from 0 without gaps: arm0, arm1, ... as long as arm{i}_yaw exists; a joint
/// arm{k}_yaw beyond the first gap is an error, not an arm silently left out.
/// The object, optional: a body "object" with a free joint "object", marker sites object_marker0,
/// 1, ... on it, and its round geoms (core/object_radius.h). The target, optional: a mocap body
/// "target" (the goal the task's cost measures against).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <mujoco/mujoco.h>

#include "dexmpc/core/arm_joints.h"
#include "dexmpc/core/object_radius.h"
#include "dexmpc/core/phantom_model.h"

namespace dexmpc {

struct ModelArm {
  int index = 0;
  std::string name;  ///< arm{i}
  PhantomModel phantom = PhantomModel::kPremium10;
  std::array<int, kArmJoints> joint{};     ///< yaw, thigh, shin
  std::array<int, kArmJoints> qpos_adr{};  ///< their qpos addresses
  std::array<int, kArmJoints> dof_adr{};   ///< their dof addresses
  std::array<int, kArmJoints> actuator{};  ///< the motors driving them: the arm's control indices
  std::array<int, kArmJoints> body{};      ///< turntable, thigh, shin
  int crank_numeric = -1;  ///< the numeric phantom:arm{i}_crank_moment (-1: none, no crank)
  int base_body = -1;
  int base_mocap = -1;          ///< the base's mocap index
  int turntable_body = -1;
  bool turntable_on_base = false;  ///< the turntable is a child of the base (else of the world)
  int shin_body = -1;
  int tip_site = -1;
  int tip_marker = -1;  ///< -1: none
  int tip_geom = -1;    ///< -1: none
  std::vector<int> base_markers;  ///< sites arm{i}_base_marker0, 1, ... (none: the base is unseen)
};

struct ModelObject {
  int joint = -1;     ///< the free joint "object"
  int body = -1;      ///< the body "object"
  int qpos_adr = -1;  ///< 7 values: position, then orientation (w, x, y, z)
  int dof_adr = -1;   ///< 6 values: linear, then angular velocity
  std::vector<int> markers;  ///< sites object_marker0, 1, ... on the body (may be none)
  int center_site = -1;      ///< optional site object_center on the body (-1: none)
  /// the round geoms and their radii (core/object_radius.h); nothing when the body has no cylinder
  std::optional<ObjectRadius> radius;
};

class Platform {
 public:
  /// Finds the platform's elements in m. `path` names the model file in errors. Throws
  /// InputError naming the element and the problem: a missing element of an arm, a joint that is
  /// not a hinge, a motor that drives another joint, a body out of the chain's order, an unknown
  /// kind, arms numbered with a gap, an object whose joint is not free, a marker on another body,
  /// a target that is not a mocap body. A model without arms, object or target (a task on another
  /// robot) is a Platform without them.
  Platform(const mjModel* m, std::string path);
  /// A platform of nothing: no arms, no object, no target.
  Platform() = default;

  const std::string& path() const { return path_; }

  int num_arms() const { return static_cast<int>(arms_.size()); }
  const std::vector<ModelArm>& arms() const { return arms_; }
  const ModelArm& arm(int i) const { return arms_.at(i); }
  /// The arms, or throws InputError(path, `"<joint name=\"arm0_yaw\">"`, ...) naming `who` for a
  /// model without arms.
  const std::vector<ModelArm>& RequireArms(std::string_view who) const;

  /// The object, or null for a model without a body "object".
  const ModelObject* object() const { return object_ ? &*object_ : nullptr; }
  /// The object, or throws InputError(path, `"<joint name=\"object\">"`, ...) naming `who`.
  const ModelObject& RequireObject(std::string_view who) const;

  /// The target's body and mocap index; -1 for a model without a mocap body "target".
  int target_body() const { return target_body_; }
  int target_mocap() const { return target_mocap_; }

  /// The fingertip sites arm{i}_tip, in arm order.
  std::vector<int> TipSites() const;

 private:
  std::string path_;
  std::vector<ModelArm> arms_;
  std::optional<ModelObject> object_;
  int target_body_ = -1;
  int target_mocap_ = -1;
};

}  // namespace dexmpc
