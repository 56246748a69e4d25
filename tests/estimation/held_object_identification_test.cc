// The held object's identification gates its parts: the mass is identified only while the
// fingertips are on the object, the object is lifted min_lift above where it was first estimated
// and every arm has reported torques; off, or not held, it writes NaN (the model's object).
#include "dexmpc/estimation/held_object_identification.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dexmpc/task/task.h"

namespace dexmpc {
namespace {

const std::string kLift = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";

class HeldObjectIdentificationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    task_ = LoadTask(kLift);
    m_ = task_.model.get();
    object_qpos_ = task_.platform.object()->qpos_adr;
    state_.Allocate(m_);
    task_.InitialState(state_.state.data());
  }
  // Updates at 1 kHz for `seconds`, the object raised by `lift` after the first update; the
  // torques hold each arm's links up and push a little (any torques carry some mass).
  void Run(HeldObjectIdentification* id, double seconds, double lift, bool tips_on_object, int arms_with_torques) {
    for (int a = 0; a < arms_with_torques; ++a) ASSERT_EQ(id->AddArmTorques(a, 0, {0.01, 0.2, 0.1}), InputStatus::kAccepted);
    const double rest = state_.state[object_qpos_ + 2];
    for (int k = 0; k <= 1000 * seconds; ++k) {
      state_.state[object_qpos_ + 2] = rest + (k > 0 ? lift : 0.0);
      id->Update(0.001 * k, tips_on_object, true, state_);
    }
  }
  Task task_;
  const mjModel* m_ = nullptr;
  int object_qpos_ = -1;
  PlannerState state_;
};

TEST_F(HeldObjectIdentificationTest, IdentifiesTheMassOnlyWhileHeldLiftedAndWithEveryArmsTorques) {
  HeldObjectIdentificationSettings settings;
  settings.identify_radius = false;
  {
    HeldObjectIdentification id(m_, task_.platform, settings);
    Run(&id, 1.0, 0.02, true, task_.platform.num_arms());
    EXPECT_TRUE(std::isfinite(id.identified().mass));  // held for longer than min_held
    EXPECT_TRUE(std::isnan(id.identified().radius_change));
  }
  {
    HeldObjectIdentification id(m_, task_.platform, settings);
    Run(&id, 1.0, 0.5 * settings.min_lift, true, task_.platform.num_arms());
    EXPECT_TRUE(std::isnan(id.identified().mass)) << "not lifted enough";
  }
  {
    HeldObjectIdentification id(m_, task_.platform, settings);
    Run(&id, 1.0, 0.02, false, task_.platform.num_arms());
    EXPECT_TRUE(std::isnan(id.identified().mass)) << "fingertips off the object";
  }
  {
    HeldObjectIdentification id(m_, task_.platform, settings);
    Run(&id, 1.0, 0.02, true, task_.platform.num_arms() - 1);
    EXPECT_TRUE(std::isnan(id.identified().mass)) << "an arm without torques";
  }
}

TEST_F(HeldObjectIdentificationTest, OffItIdentifiesNothing) {
  HeldObjectIdentificationSettings settings;
  settings.identify_mass = false;
  settings.identify_radius = false;
  HeldObjectIdentification id(m_, task_.platform, settings);
  EXPECT_FALSE(id.enabled());
  EXPECT_EQ(id.mass(), nullptr);
  EXPECT_EQ(id.radius(), nullptr);
  id.Update(0, true, true, state_);
  EXPECT_TRUE(std::isnan(id.identified().mass));
  EXPECT_TRUE(std::isnan(id.identified().radius_change));
}

TEST_F(HeldObjectIdentificationTest, DropsNonFiniteTorques) {
  HeldObjectIdentification id(m_, task_.platform, HeldObjectIdentificationSettings{});
  EXPECT_NE(id.radius(), nullptr);  // the lift's object has a cylinder
  EXPECT_EQ(id.AddArmTorques(0, NAN, {0, 0, 0}), InputStatus::kNonFinite);
  EXPECT_EQ(id.AddArmTorques(0, 0, {0, INFINITY, 0}), InputStatus::kNonFinite);
  EXPECT_EQ(id.AddArmTorques(0, 0, {0, 0.1, 0}), InputStatus::kAccepted);
}

}  // namespace
}  // namespace dexmpc
