// The push experiment's settings: checked when the scenario is made, and its length follows them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dexmpc/core/error.h"
#include "dexmpc/experiments/scenario.h"

namespace dexmpc {
namespace {

using ::testing::HasSubstr;

TEST(ScenarioSettings, PushLengthFollowsTheArmPush) {
  EXPECT_EQ(MakeScenario("push")->duration(), 10.0);
  ScenarioSettings late;
  late.push.arm_time = 9.0;
  EXPECT_EQ(MakeScenario("push", late)->duration(), 12.0);
  // other experiments ignore the push settings
  EXPECT_EQ(MakeScenario("lift-drop", late)->duration(), 12.0);
}

TEST(ScenarioSettings, PushesThatDoNotFitAreErrors) {
  const auto expect_error = [](PushSettings p, const char* problem) {
    ScenarioSettings s;
    s.push = p;
    try {
      MakeScenario("push", s);
      ADD_FAILURE() << "no error for " << problem;
    } catch (const InputError& e) {
      EXPECT_EQ(e.element(), "push");
      EXPECT_THAT(e.problem(), HasSubstr(problem));
    }
  };
  PushSettings overlap;
  overlap.arm_time = overlap.object_time + 0.1;
  expect_error(overlap, "after the object push");
  PushSettings early;
  early.object_time = 0.5;
  expect_error(early, "after 1 s");
  PushSettings negative;
  negative.object_force = -1;
  expect_error(negative, ">= 0");
  PushSettings zero_length;
  zero_length.length = 0;
  expect_error(zero_length, "positive");
}

}  // namespace
}  // namespace dexmpc
