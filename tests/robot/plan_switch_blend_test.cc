// Bumpless plan switches (plan_switch_blend.h): the jump at a switch becomes an offset that falls
// linearly to zero over the fraction of the time the old plan was in force; the first plan, a
// zero fraction and torques pass through; a switch during a blend starts from what was shown.
#include "dexmpc/robot/plan_switch_blend.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace dexmpc {
namespace {

JointTarget Target(double position, double velocity, double torque = 0) {
  JointTarget t;
  t.position = {position, 2 * position, -position};
  t.velocity = {velocity, velocity, velocity};
  t.torque = {torque, torque, torque};
  return t;
}

TEST(PlanSwitchBlend, TheJumpFallsToZeroOverTheOldPlansTime) {
  PlanSwitchBlend blend(1.0);
  blend.Switch(0.0, Target(0, 0), Target(0.1, 0));  // the first plan: taken as it is
  EXPECT_EQ(blend.Apply(0.0, Target(0.1, 0)).position[0], 0.1);
  // the second plan comes 40 ms later and is 0.05 rad off the first: blended over 40 ms
  blend.Switch(0.04, Target(0.10, 1.0), Target(0.15, 0.5));
  EXPECT_DOUBLE_EQ(blend.blend_seconds(), 0.04);
  EXPECT_DOUBLE_EQ(blend.Apply(0.04, Target(0.15, 0.5)).position[0], 0.10);  // where the old plan was
  EXPECT_DOUBLE_EQ(blend.Apply(0.04, Target(0.15, 0.5)).velocity[0], 1.0);
  EXPECT_DOUBLE_EQ(blend.Apply(0.05, Target(0.15, 0.5)).position[0], 0.15 - 0.75 * 0.05);
  EXPECT_DOUBLE_EQ(blend.Apply(0.05, Target(0.15, 0.5)).position[1], 0.30 - 0.75 * 0.10);  // per joint
  EXPECT_DOUBLE_EQ(blend.Apply(0.06, Target(0.15, 0.5)).velocity[2], 0.5 + 0.5 * 0.5);
  EXPECT_EQ(blend.Apply(0.08, Target(0.15, 0.5)).position[0], 0.15);  // over: the plan alone
  EXPECT_EQ(blend.Apply(0.05, Target(0.15, 0.5, 3.0)).torque[0], 3.0);  // torques not blended
}

TEST(PlanSwitchBlend, ASwitchDuringABlendStartsFromWhatWasShown) {
  PlanSwitchBlend blend(1.0);
  blend.Switch(0.0, Target(0, 0), Target(0, 0));
  blend.Switch(0.02, Target(0, 0), Target(0.02, 0));  // offset -0.02 over 20 ms
  // at 30 ms, half of it is left: the old plan's 0.02 was shown as 0.01
  blend.Switch(0.03, Target(0.02, 0), Target(0.05, 0));
  EXPECT_DOUBLE_EQ(blend.blend_seconds(), 0.01);
  EXPECT_NEAR(blend.Apply(0.03, Target(0.05, 0)).position[0], 0.01, 1e-15);
}

// After a reset (no plan in force: the driver damped its arm) the next plan is taken as it is,
// however far the last one was.
TEST(PlanSwitchBlend, APlanAfterAResetIsTakenAsItIs) {
  PlanSwitchBlend blend(1.0);
  blend.Switch(0.0, Target(0, 0), Target(0, 0));
  blend.Reset();
  blend.Switch(2.0, Target(0.3, 0), Target(0.1, 0));
  EXPECT_EQ(blend.Apply(2.0, Target(0.1, 0)).position[0], 0.1);
  EXPECT_EQ(blend.blend_seconds(), 0.0);
}

TEST(PlanSwitchBlend, ZeroFractionSwitchesAtOnceAndANegativeOneIsRefused) {
  PlanSwitchBlend none(0.0);
  none.Switch(0.0, Target(0, 0), Target(0, 0));
  none.Switch(0.04, Target(0.1, 0), Target(0.2, 0));
  EXPECT_EQ(none.Apply(0.04, Target(0.2, 0)).position[0], 0.2);
  EXPECT_THROW(PlanSwitchBlend(-1), std::invalid_argument);
}

}  // namespace
}  // namespace dexmpc
