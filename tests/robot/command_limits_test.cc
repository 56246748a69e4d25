// The driver's limits between the PD and Robot::SendCommand (robot/command_limits.h), alone and in
// the robot-rate loop: each clamps what is beyond it and counts it, and what is within passes to
// the bit.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "dexmpc/robot/arm_servo.h"
#include "dexmpc/robot/command_limits.h"
#include "dexmpc/robot/phantom_kinematics.h"

namespace dexmpc {
namespace {

// A plan holding `position` (model joints) with `velocity`, from time 0.
ArmPlan Holding(uint64_t id, const JointArray& position, const JointArray& velocity = {}) {
  ArmPlan plan = MakeArmPlanStorage(2);
  plan.id = id;
  plan.knot_dt = 0.1;
  plan.knots = 2;
  for (PlanKnot& k : plan.knot) {
    k.position = position;
    k.velocity = velocity;
  }
  return plan;
}

// The encoders at `angles` (Phantom joints) at time t.
EncoderSample SampleAt(const PdSettings& pd, double t, const JointArray& angles) {
  return {t, AnglesToCounts(angles, pd.calibration)};
}

// The Phantom's home-like pose, inside every default range.
const JointArray kHome = {0.0, 0.45, 1.65};

TEST(CommandLimits, ASetpointOf1000RadiansCommandsNoMoreThanTheSaturation) {
  const PdSettings pd;
  const ArmServoSettings settings;  // the defaults
  ArmServo servo(pd, settings);
  ASSERT_TRUE(servo.SetPlan(Holding(1, {1000, 1000, 1000}, {1000, -1000, 1000}), 0));
  double largest = 0;
  for (int k = 0; k < 40; ++k) {  // within the setpoint timeout
    const MotorCommand command = servo.Update(SampleAt(pd, 0.001 * k, kHome));
    for (double tau : command.torque) largest = std::max(largest, std::abs(tau));
    for (int j = 0; j < kArmJoints; ++j) {
      EXPECT_LE(servo.target().position[j], settings.limits.position_high[j] - settings.limits.range_margin);
      EXPECT_LE(std::abs(servo.target().velocity[j]), settings.limits.velocity_limit);
    }
  }
  EXPECT_LE(largest, settings.limits.torque_limit);
  EXPECT_EQ(largest, settings.limits.torque_limit);  // the PD alone asks thousands of N m
  const CommandLimitCounts& counts = servo.limit_counts();
  EXPECT_EQ(counts.range, 40u);
  EXPECT_EQ(counts.velocity_target, 40u);
  EXPECT_GT(counts.saturated, 0u);
}

TEST(CommandLimits, ClampsTheTargetToTheRangesWithTheirMargin) {
  CommandLimitSettings s;
  s.slew_rate = 1e6;  // the range alone
  CommandLimits limits(s);
  JointTarget target;
  target.position = {-2.0, 3.0, 0.1};  // below the yaw's, above the thigh's, below the shin's
  limits.LimitTarget(0, kHome, &target);
  EXPECT_DOUBLE_EQ(target.position[0], s.position_low[0] + s.range_margin);
  EXPECT_DOUBLE_EQ(target.position[1], s.position_high[1] - s.range_margin);
  EXPECT_DOUBLE_EQ(target.position[2], s.position_low[2] + s.range_margin);
  EXPECT_EQ(limits.counts().range, 1u);
  // inside: untouched, to the bit, and not counted
  JointTarget inside;
  inside.position = {0.1234567890123, -0.5, 1.0};
  const JointTarget given = inside;
  limits.LimitTarget(0.001, kHome, &inside);
  EXPECT_EQ(inside.position, given.position);
  EXPECT_EQ(limits.counts().range, 1u);
}

TEST(CommandLimits, SlewsTheTargetFromThePreviousOneOrAfterDampingFromTheArm) {
  CommandLimitSettings s;
  s.slew_rate = 2;  // rad/s: 2 mrad per 1 ms tick
  CommandLimits limits(s);
  JointTarget target;
  target.position = {0, 0.5, 1.0};
  limits.LimitTarget(0, kHome, &target);  // the first tick: no step known, the range alone
  EXPECT_EQ(target.position[0], 0.0);
  for (int k = 1; k <= 3; ++k) {
    JointTarget jump;
    jump.position = {1.0, 0.5, 1.0};
    limits.LimitTarget(0.001 * k, kHome, &jump);
    EXPECT_NEAR(jump.position[0], 0.002 * k, 1e-12) << k;
    EXPECT_EQ(jump.position[1], 0.5);
  }
  EXPECT_EQ(limits.counts().slew, 3u);
  // a tick without a target (damped): the next one slews from the measured angles
  limits.NoTarget(0.004);
  JointTarget after;
  after.position = {1.0, 0.5, 1.0};
  const JointArray measured = {0.9, 0.5, 1.0};
  limits.LimitTarget(0.005, measured, &after);
  EXPECT_NEAR(after.position[0], 0.902, 1e-12);
}

TEST(CommandLimits, CutsTorqueThatSpeedsAFastJointAndCountsTheOnsetOnce) {
  const CommandLimitSettings s;
  CommandLimits limits(s);
  const JointArray fast = {s.velocity_limit + 2, 0, -(s.velocity_limit + 1)};
  for (int k = 0; k < 3; ++k) {
    MotorCommand command;
    command.torque = {0.5, 0.5, -0.5};  // speeding joints 0 and 2 further
    limits.LimitCommand(fast, &command);
    EXPECT_DOUBLE_EQ(command.torque[0], -s.velocity_damping[0] * 2);
    EXPECT_EQ(command.torque[1], 0.5);
    EXPECT_DOUBLE_EQ(command.torque[2], s.velocity_damping[2] * 1);
  }
  EXPECT_EQ(limits.counts().velocity_cut, 3u);
  EXPECT_EQ(limits.counts().velocity_cut_onsets, 1u);
  // a torque braking the joint stays, with the damping added
  MotorCommand braking;
  braking.torque = {-0.3, 0, 0};
  limits.LimitCommand(fast, &braking);
  EXPECT_DOUBLE_EQ(braking.torque[0], -0.3 - s.velocity_damping[0] * 2);
  // slow again, then fast: a second onset
  MotorCommand command;
  limits.LimitCommand({0, 0, 0}, &command);
  limits.LimitCommand(fast, &command);
  EXPECT_EQ(limits.counts().velocity_cut_onsets, 2u);
}

TEST(CommandLimits, SaturatesTheTorqueAndPassesWhatIsWithinToTheBit) {
  const CommandLimitSettings s;
  CommandLimits limits(s);
  MotorCommand command;
  command.torque = {6000, -6000, 0.987654321};
  limits.LimitCommand({0, 0, 0}, &command);
  EXPECT_EQ(command.torque[0], s.torque_limit);
  EXPECT_EQ(command.torque[1], -s.torque_limit);
  EXPECT_EQ(command.torque[2], 0.987654321);
  EXPECT_EQ(limits.counts().saturated, 1u);
  EXPECT_FALSE(CommandLimitCounts{}.any());
  EXPECT_TRUE(limits.counts().any());
}

TEST(CommandLimits, LimitsThatDoNotBindLeaveTheServoAsWithoutThem) {
  const PdSettings pd;
  ArmServoSettings wide;
  wide.limits.position_low = {-100, -100, -100};
  wide.limits.position_high = {100, 100, 100};
  wide.limits.slew_rate = 1e9;
  wide.limits.torque_limit = 1e9;
  wide.limits.velocity_limit = 1e9;
  ArmServo unbounded(pd, wide);
  ArmServo limited(pd, ArmServoSettings{});
  const ArmPlan plan = Holding(1, ToModelJoints(JointArray{0.01, 0.46, 1.2}), {0.1, -0.1, 0.2});
  ASSERT_TRUE(unbounded.SetPlan(plan, 0));
  ASSERT_TRUE(limited.SetPlan(plan, 0));
  for (int k = 0; k < 20; ++k) {
    const EncoderSample sample = SampleAt(pd, 0.001 * k, {0.0, 0.45 + 1e-4 * k, 1.2});
    EXPECT_EQ(limited.Update(sample).torque, unbounded.Update(sample).torque) << k;
  }
  EXPECT_FALSE(limited.limit_counts().any());
}

TEST(CommandLimits, TheServoCountsItsDampingOnsetsButNotTheWaitForTheFirstPlan) {
  const PdSettings pd;
  ArmServo servo(pd, ArmServoSettings{});
  servo.Update(SampleAt(pd, 0.000, kHome));  // no plan yet: damped, no onset
  ASSERT_TRUE(servo.SetPlan(Holding(1, ToModelJoints(kHome)), 0.001));
  servo.Update(SampleAt(pd, 0.001, kHome));
  servo.Update(SampleAt(pd, 0.2, kHome));  // stale: damped
  servo.Update(SampleAt(pd, 0.201, kHome));
  EXPECT_EQ(servo.damping_onsets(), 1u);
  servo.Confirm(0.202);
  servo.Update(SampleAt(pd, 0.202, kHome));
  servo.Update(SampleAt(pd, 0.4, kHome));
  EXPECT_EQ(servo.report().damping_onsets, 2u);
  EXPECT_EQ(servo.report().damped_ticks, 4u);
}

TEST(CommandLimits, RefusesSettingsWithoutRoomOrLimit) {
  CommandLimitSettings bad;
  bad.range_margin = 2;  // wider than half the shin's range
  EXPECT_THROW(CommandLimits{bad}, std::invalid_argument);
  for (double CommandLimitSettings::*field :
       {&CommandLimitSettings::slew_rate, &CommandLimitSettings::torque_limit, &CommandLimitSettings::velocity_limit}) {
    CommandLimitSettings s;
    s.*field = 0;
    EXPECT_THROW(CommandLimits{s}, std::invalid_argument);
    s.*field = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(CommandLimits{s}, std::invalid_argument);
  }
  ArmServoSettings servo;
  servo.limits.velocity_damping[1] = -1;
  EXPECT_THROW(ArmServo(PdSettings{}, servo), std::invalid_argument);
}

}  // namespace
}  // namespace dexmpc
