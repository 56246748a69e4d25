/// \file
/// The held object's mass and radius, identified while the fingers hold it off the floor: held
/// when every fingertip lies on the object's side (as the fingertip fusion judges it) and the
/// object is at least min_lift above where it was first estimated. The mass (held_object_mass.h)
/// is identified from the arms' torques, once every arm has reported them; the radius
/// (held_object_radius.h) from the fingertips' distance to the object's axis, read only while the
/// bases are settled (the estimator hub judges that). The planner takes both as its model's object
/// (ObjectParameters, Planner::SetObjectParameters). One thread; no allocation after
/// construction.
#pragma once

#include <optional>
#include <vector>

#include <mujoco/mujoco.h>

#include "dexmpc/core/input_status.h"
#include "dexmpc/core/planner_state.h"
#include "dexmpc/estimation/held_object_mass.h"
#include "dexmpc/estimation/held_object_radius.h"
#include "dexmpc/core/arm_joints.h"
#include "dexmpc/core/platform.h"

namespace dexmpc {

struct HeldObjectIdentificationSettings {
  bool identify_mass = true;
  bool identify_radius = true;  ///< only for an object with a cylinder (core/object_radius.h)
  double min_lift = 0.01;       ///< above the object's first estimated height (m)
  HeldObjectMassSettings mass;
  HeldObjectRadiusSettings radius;
};

class HeldObjectIdentification {
 public:
  /// planning: the planning model (must outlive this), `platform` its arms and object
  /// (core/platform.h). Throws InputError as HeldObjectMass and HeldObjectRadius do for a
  /// missing element or a setting out of range.
  HeldObjectIdentification(const mjModel* planning, const Platform& platform,
                           const HeldObjectIdentificationSettings& settings);

  /// Whether anything is identified (the mass, the radius or both).
  bool enabled() const { return mass_.has_value() || radius_.has_value(); }

  /// The torques arm `arm` (0 <= arm < the arms given; the caller checks) applied at `time`, in
  /// Phantom joints and signs as a driver reports them. kNonFinite (and dropped) for a non-finite
  /// time or torque.
  InputStatus AddArmTorques(int arm, double time, const JointArray& phantom_torques);

  /// One update at `now` from the estimate's state (the arms' encoders, the object's pose) given
  /// whether every fingertip is on the object's side and every base is settled.
  void Update(double now, bool tips_on_object, bool bases_settled, const PlannerState& estimate);
  /// The mass and radius change identified at the last update (NaN while not identified or off).
  const ObjectParameters& identified() const { return identified_; }

  /// nullptr when off.
  const HeldObjectMass* mass() const { return mass_ ? &*mass_ : nullptr; }
  const HeldObjectRadius* radius() const { return radius_ ? &*radius_ : nullptr; }

 private:
  const mjModel* m_;
  int object_qpos_;
  double min_lift_;
  std::optional<HeldObjectMass> mass_;
  std::optional<HeldObjectRadius> radius_;
  std::vector<JointArray> arm_torques_;  // model convention, per arm
  std::vector<bool> has_torques_;
  double rest_height_ = NAN;  // the object's height at the first update
  ObjectParameters identified_;
};

}  // namespace dexmpc
