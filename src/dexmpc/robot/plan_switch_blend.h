/// \file
/// Bumpless plan switches at one arm's PD controller. Each plan starts from a newer state than the
/// one in force, so at a switch the targets jump, and at 30-40 ms between plans the jumps shake
/// the grasp loose. At a switch the blend keeps the jump (the old plan's target minus the new
/// one's, in position and velocity) as an offset on the new plan's targets and lets it fall
/// linearly to zero over `fraction` times the time the old plan was in force: the targets go from
/// where the old plan had them to the new plan's over about one update. The plan's torques are
/// not blended. No allocation.
#pragma once

#include "dexmpc/robot/pd_controller.h"

namespace dexmpc {

/// The controller's default fraction: over the whole time the last plan was in force.
inline constexpr double kDefaultPlanBlend = 1.0;

class PlanSwitchBlend {
 public:
  /// fraction >= 0 (0: no blending); throws std::invalid_argument otherwise.
  explicit PlanSwitchBlend(double fraction = 0);

  /// A new plan comes into force at time t: `old_target` is the one in force before it (its last
  /// target), `new_target` the new plan's at t. The first plan is taken as it is.
  void Switch(double t, const JointTarget& old_target, const JointTarget& new_target);

  /// No plan in force any more (an arm damped without setpoints): the next plan is taken as it is.
  void Reset() { has_plan_ = false; }

  /// The target at time t: the plan's, with what remains of the last switch's offset.
  JointTarget Apply(double t, const JointTarget& plan) const;

  double fraction() const { return fraction_; }
  double blend_seconds() const { return seconds_; }  ///< the last switch's blend

 private:
  double fraction_;
  bool has_plan_ = false;
  double last_switch_ = 0, seconds_ = 0;
  JointArray position_offset_{}, velocity_offset_{};
};

}  // namespace dexmpc
