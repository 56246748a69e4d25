// The robot-rate loop of one arm (both plants'): the plan's targets through the PD, a new plan
// blended in, a resent one not, and the arm damped, counted, once its plan is stale or missing.
#include <cmath>

#include <gtest/gtest.h>

#include "dexmpc/robot/arm_servo.h"
#include "dexmpc/robot/phantom_kinematics.h"

namespace dexmpc {
namespace {

// A plan of two knots 0.1 s apart from `start`: positions p0 then p1, constant velocity, torques.
ArmPlan TwoKnots(uint64_t id, double start, const JointArray& p0, const JointArray& p1) {
  ArmPlan plan = MakeArmPlanStorage(4);
  plan.id = id;
  plan.start_time = start;
  plan.knot_dt = 0.1;
  plan.knots = 2;
  for (int k = 0; k < 2; ++k) {
    plan.knot[k].position = k == 0 ? p0 : p1;
    plan.knot[k].velocity = {0.5, 0, -0.5};
    plan.knot[k].control = {0.01, 0.02, 0.03};
    plan.knot[k].contact = {-0.1, 0.2, 0.0};
  }
  return plan;
}

// The encoders at `angles` (Phantom joints) at time t.
EncoderSample SampleAt(const PdSettings& pd, double t, const JointArray& angles = {0.1, 0.2, -0.3}) {
  return {t, AnglesToCounts(angles, pd.calibration)};
}

ArmServoSettings Settings() {
  ArmServoSettings s;
  s.feedforward = 0.5;
  s.contact_feedforward = 0.8;
  s.plan_blend = 1.0;
  s.setpoint_timeout = 0.05;
  // limits these plans and their PD stay inside (the defaults' shin starts at 35 deg, and a
  // torque here reaches 1.9 N m): command_limits_test.cc has the limits
  s.limits.position_low = {-3, -3, -3};
  s.limits.position_high = {3, 3, 3};
  s.limits.torque_limit = 10;
  return s;
}

TEST(ArmServo, FollowsTheInterpolatedPlanThroughThePd) {
  const PdSettings pd;
  ArmServo servo(pd, Settings());
  PdSettings whole_feedforward = pd;
  whole_feedforward.feedforward_scale = 1;
  PdController reference(whole_feedforward);
  ASSERT_TRUE(servo.SetPlan(TwoKnots(1, 0.0, {0, 0, 0}, {0.2, -0.4, 0.6}), 0.0));
  for (double t : {0.0, 0.001, 0.002, 0.025}) {
    const MotorCommand command = servo.Update(SampleAt(pd, t));
    JointTarget expected;
    const double w = t / 0.1;
    expected.position = {0.2 * w, -0.4 * w, 0.6 * w};
    expected.velocity = {0.5, 0, -0.5};
    // the torques on the running knot 0 (the last repeats it): feedforward u - contact_feedforward c
    expected.torque = {0.5 * 0.01 + 0.8 * 0.1, 0.5 * 0.02 - 0.8 * 0.2, 0.5 * 0.03};
    const MotorCommand want = reference.Update(SampleAt(pd, t), expected);
    EXPECT_FALSE(servo.damping());
    EXPECT_EQ(command.time, t);
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(command.torque[j], want.torque[j], 1e-12) << t << " joint " << j;
  }
  // past the last knot the plan holds it
  EXPECT_NEAR(servo.PlanTarget(0.5).position[1], -0.4, 1e-15);
  EXPECT_EQ(servo.damped_ticks(), 0u);
}

// With a target lead the PD is given the plan's target that far ahead of the sample's time.
TEST(ArmServo, ALeadTakesThePlansTargetThatFarAhead) {
  const PdSettings pd;
  ArmServoSettings led = Settings();
  led.target_lead = 0.01;
  ArmServo servo(pd, led);
  ASSERT_TRUE(servo.SetPlan(TwoKnots(1, 0.0, {0, 0, 0}, {0.2, -0.4, 0.6}), 0.0));
  servo.Update(SampleAt(pd, 0.02));
  EXPECT_NEAR(servo.target().position[0], 0.2 * 0.3, 1e-12);  // the plan's at 0.03 s
  EXPECT_NEAR(servo.target().position[2], 0.6 * 0.3, 1e-12);
}

TEST(ArmServo, DampsWithoutAPlanAndOnceItIsStale) {
  const PdSettings pd;
  const ArmServoSettings settings = Settings();
  ArmServo servo(pd, settings);
  // no plan: damped, tau = -damping * velocity (the arm moving at 1 rad/s on the yaw)
  servo.Update(SampleAt(pd, 0.000, {0.100, 0.2, -0.3}));
  const MotorCommand moving = servo.Update(SampleAt(pd, 0.010, {0.110, 0.2, -0.3}));
  EXPECT_TRUE(servo.damping());
  EXPECT_EQ(servo.damped_ticks(), 2u);
  EXPECT_NEAR(moving.torque[0], -settings.damping[0] * servo.pd().velocities()[0], 1e-12);
  EXPECT_LT(moving.torque[0], 0);
  EXPECT_NEAR(moving.torque[1], 0, 1e-9);
  // a plan heard at 0.02 s is in force until setpoint_timeout after it
  ASSERT_TRUE(servo.SetPlan(TwoKnots(1, 0.0, {0.1, 0.2, -0.3}, {0.1, 0.2, -0.3}), 0.02));
  servo.Update(SampleAt(pd, 0.02 + settings.setpoint_timeout - 1e-6));
  EXPECT_FALSE(servo.damping());
  servo.Update(SampleAt(pd, 0.02 + settings.setpoint_timeout + 1e-3));
  EXPECT_TRUE(servo.damping());
  EXPECT_EQ(servo.damped_ticks(), 3u);
  // confirmed (or sent again), it is fresh again
  servo.Confirm(0.08);
  servo.Update(SampleAt(pd, 0.1));
  EXPECT_FALSE(servo.damping());
  EXPECT_EQ(servo.damped_ticks(), 3u);
}

TEST(ArmServo, BlendsANewPlanInButNotOneSentAgain) {
  const PdSettings pd;
  ArmServo servo(pd, Settings());
  const JointArray a = {0.1, 0.1, 0.1}, b = {0.3, 0.1, 0.1};
  ArmPlan first = TwoKnots(1, 0.0, a, a);
  for (PlanKnot& k : first.knot) k.velocity = {};
  ASSERT_TRUE(servo.SetPlan(first, 0.0));
  servo.Update(SampleAt(pd, 0.0));
  EXPECT_EQ(servo.target().position, a);  // the first plan is taken as it is
  // a new plan at 0.04 s: the target starts at the old one's and reaches the new one's after
  // plan_blend x 0.04 s (the time the first was in force)
  ArmPlan second = TwoKnots(2, 0.04, b, b);
  for (PlanKnot& k : second.knot) k.velocity = {};
  ASSERT_TRUE(servo.SetPlan(second, 0.04));
  servo.Update(SampleAt(pd, 0.04));
  EXPECT_NEAR(servo.target().position[0], 0.1, 1e-12);
  servo.Update(SampleAt(pd, 0.06));
  EXPECT_NEAR(servo.target().position[0], 0.1 + 0.2 * 0.5, 1e-12);
  servo.Update(SampleAt(pd, 0.08));
  EXPECT_NEAR(servo.target().position[0], 0.3, 1e-12);
  // the same plan again (a resend, its id unchanged) is no switch
  ASSERT_TRUE(servo.SetPlan(second, 0.085));
  servo.Update(SampleAt(pd, 0.086));
  EXPECT_NEAR(servo.target().position[0], 0.3, 1e-12);
  // after damping, the next plan replaces no plan: no blend from the old one
  servo.Update(SampleAt(pd, 0.2));
  ASSERT_TRUE(servo.damping());
  ASSERT_TRUE(servo.SetPlan(TwoKnots(3, 0.2, a, a), 0.2));
  servo.Update(SampleAt(pd, 0.201));
  EXPECT_NEAR(servo.target().position[0], 0.1, 1e-12);  // the plan's own, not from 0.3
}

TEST(ArmServo, RefusesPlansItCannotFollowAndInvalidSettings) {
  const PdSettings pd;
  ArmServo servo(pd, Settings(), 2);
  ArmPlan plan = TwoKnots(1, 0.0, {}, {});
  plan.knots = 0;
  EXPECT_FALSE(servo.SetPlan(plan, 0));
  plan.knots = 3;  // more than the servo's two
  EXPECT_FALSE(servo.SetPlan(plan, 0));
  plan.knots = 2;
  plan.knot_dt = 0;
  EXPECT_FALSE(servo.SetPlan(plan, 0));
  EXPECT_FALSE(servo.has_plan());
  ArmServoSettings bad = Settings();
  bad.setpoint_timeout = 0;
  EXPECT_THROW(ArmServo(pd, bad), std::invalid_argument);
  bad = Settings();
  bad.damping[2] = -1;
  EXPECT_THROW(ArmServo(pd, bad), std::invalid_argument);
  bad = Settings();
  bad.plan_blend = -0.5;
  EXPECT_THROW(ArmServo(pd, bad), std::invalid_argument);
  bad = Settings();
  bad.target_lead = -0.01;
  EXPECT_THROW(ArmServo(pd, bad), std::invalid_argument);
  EXPECT_THROW(ArmServo(pd, Settings(), 0), std::invalid_argument);
}

}  // namespace
}  // namespace dexmpc
