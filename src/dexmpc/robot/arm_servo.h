/// \file
/// The robot-rate loop of one arm, as both plants run it (the in-process RobotPlant and the
/// distributed system's driver, distributed/driver_node.h): the plan's setpoints, the plan-switch
/// blend, the PD controller and the damping when the plan is stale or missing.
///
/// The plan reaches the servo as knots (ArmPlan): per knot k, at start_time + k knot_dt, the
/// planned joint positions and velocities (knots 0 .. knots-1) and the plan's motor torques and
/// contact torques J_cᵀ f_c (running knots 0 .. knots-2; the last knot repeats the one before).
/// At the time t of each encoder sample the servo
///   1. interpolates the knots linearly, clamped to their span (as Policy evaluates a plan);
///   2. composes the feedforward torque
///        τ_ff = feedforward * u(t) - contact_feedforward * (J_cᵀ f_c)(t)      (model joints);
///   3. blends a new plan in (plan_switch_blend.h): a plan is new when its id differs from the one
///      in force (a plan sent again is not new);
///   4. limits the target (command_limits.h: the joint ranges with their margin, the slew rate, the
///      velocity);
///   5. runs the PD (pd_controller.h) on the sample towards the limited target;
///
/// unless the plan is stale: none yet, or none set or confirmed within setpoint_timeout of the
/// sample's time. Then the arm is damped to rest, τ = -damping * (Phantom joint velocity), the
/// tick is counted in damped_ticks() (a tick that damps after one that did not in
/// damping_onsets()), and the next plan is taken without a blend. Either command then passes the
/// driver's limits on torques (command_limits.h: the velocity cut, the saturation) before it is
/// returned for Robot::SendCommand.
///
/// Times are the robot's clock (Robot::time, s), the plan's knots included. One thread (the
/// robot-rate loop) calls it. The plan's storage is sized at construction (max_knots); nothing is
/// allocated after.
#pragma once

#include <cstdint>
#include <vector>

#include "dexmpc/core/arm_joints.h"
#include "dexmpc/robot/command_limits.h"
#include "dexmpc/robot/pd_controller.h"
#include "dexmpc/robot/plan_switch_blend.h"
#include "dexmpc/robot/robot.h"

namespace dexmpc {

/// The most knots a plan of the distributed system carries (net::kMaxPolicyKnots is the same).
inline constexpr int kMaxPlanKnots = 64;

/// One knot of an arm's plan, model joints and convention.
struct PlanKnot {
  JointArray position{};  ///< rad
  JointArray velocity{};  ///< rad/s
  JointArray control{};   ///< N m: the plan's motor torques, clamped to the motors' ranges
  JointArray contact{};   ///< N m: the plan's contacts' generalized force on the joints, J_cᵀ f_c
};

/// An arm's plan: knots [0, knots) of `knot` at start_time + k knot_dt.
struct ArmPlan {
  uint64_t id = 0;        ///< which plan (the planner's update counter)
  double start_time = 0;  ///< s, robot clock
  double knot_dt = 0;     ///< s, > 0
  int knots = 0;          ///< >= 1, at most knot.size()
  std::vector<PlanKnot> knot;  ///< sized by its owner, once
};

/// An ArmPlan with room for `max_knots` knots and none in use.
ArmPlan MakeArmPlanStorage(int max_knots);

/// The one settings of the robot-rate loop (both plants).
struct ArmServoSettings {
  double feedforward = 0;  ///< fraction of the plan's motor torques added to the PD torques
  /// fraction of the plan's contact torques (their negative) added: docs/robot.md
  double contact_feedforward = kDefaultContactFeedforward;
  /// plan switches blended over this fraction of the time the last plan was in force (0: none)
  double plan_blend = kDefaultPlanBlend;
  /// the plan is evaluated this far (s) ahead of each sample's time: a diagnostic of how the PD's
  /// lead over the state a plan started from changes the hold (docs/performance.md, "Faster
  /// re-planning"); 0: at the sample's time
  double target_lead = 0;
  double setpoint_timeout = 0.05;        ///< s, robot clock: an older plan is stale
  JointArray damping = {1.0, 1.0, 0.1};  ///< N m s/rad at the Phantom joints, when stale
  CommandLimitSettings limits;           ///< the driver's limits (command_limits.h)
};

/// What an arm's loop did since its construction, for the reports.
struct ArmServoReport {
  uint64_t damped_ticks = 0;
  uint64_t damping_onsets = 0;
  CommandLimitCounts limits;
};

class ArmServo {
 public:
  /// pd: the arm's gains and encoder calibration (its feedforward_scale must be 1: the servo
  /// composes the feedforward). Throws std::invalid_argument for invalid gains, a negative
  /// plan_blend or target_lead, a non-positive setpoint_timeout or max_knots, a negative damping,
  /// or limits that CheckCommandLimitSettings refuses.
  ArmServo(const PdSettings& pd, const ArmServoSettings& settings, int max_knots = kMaxPlanKnots);

  /// The controller's newest plan, heard at robot time `now`: copied in. False (nothing changes)
  /// when it has no knots, more than max_knots, or a knot_dt that is not positive.
  bool SetPlan(const ArmPlan& plan, double now);
  /// The plan in force is still the controller's newest at `now` (it keeps it fresh).
  void Confirm(double now);

  /// One tick: decodes the sample and returns the command (stamped with the sample's time).
  MotorCommand Update(const EncoderSample& sample);
  /// Decodes a sample ahead of its tick (for a reader of pd()'s angles before the command).
  void Decode(const EncoderSample& sample) { pd_.Decode(sample); }

  /// The plan's own target at time t (no blend, no staleness); zero without a plan.
  JointTarget PlanTarget(double t) const;

  /// The last tick's target (blended and limited; zero when it damped).
  const JointTarget& target() const { return target_; }
  bool has_plan() const { return has_plan_; }
  bool damping() const { return damping_; }  ///< the last tick damped
  uint64_t damped_ticks() const { return damped_ticks_; }
  /// Ticks that damped after one that followed a plan (the first plan's wait is no onset).
  uint64_t damping_onsets() const { return damping_onsets_; }
  /// What the driver's limits changed (command_limits.h).
  const CommandLimitCounts& limit_counts() const { return limits_.counts(); }
  ArmServoReport report() const { return {damped_ticks_, damping_onsets_, limits_.counts()}; }
  /// The encoder decoding (the PD's filter): the arm's angles and velocities.
  const PdController& pd() const { return pd_; }
  const ArmServoSettings& settings() const { return settings_; }

 private:
  ArmServoSettings settings_;
  PdController pd_;
  PlanSwitchBlend blend_;
  CommandLimits limits_;
  ArmPlan plan_;
  bool has_plan_ = false;
  bool new_plan_ = false;   // set, not yet in force
  double heard_ = 0;        // robot time the plan was last set or confirmed
  JointTarget plan_target_;  // the plan's own last target, before blending
  JointTarget target_;       // the last tick's
  bool damping_ = true;
  uint64_t damped_ticks_ = 0;
  uint64_t damping_onsets_ = 0;
};

}  // namespace dexmpc
