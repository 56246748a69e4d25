#include "dexmpc/estimation/fingertip_fusion.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "../common/platform_arms.h"

namespace dexmpc {
namespace {

const std::string kPlanning = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom/planning.xml";

class FingertipFusionTest : public ::testing::Test {
 protected:
  FingertipFusionTest() : m_(LoadModel(kPlanning)) {
    for (const ModelArm& arm : testing::PlatformArms()) sites_.push_back(arm.tip_site);
    object_qpos_ = m_->jnt_qposadr[mj_name2id(m_.get(), mjOBJ_JOINT, "object")];
    state_.Allocate(m_.get());
    const DataPtr d = MakeData(m_.get());
    mj_resetDataKeyframe(m_.get(), d.get(), mj_name2id(m_.get(), mjOBJ_KEY, "home"));
    mju_copy(state_.state.data(), d->qpos, m_->nq);
    mju_copy(state_.mocap_pos.data(), d->mocap_pos, 3 * m_->nmocap);
    mju_copy(state_.mocap_quat.data(), d->mocap_quat, 4 * m_->nmocap);
  }
  // The home keyframe holds every fingertip 3 cm off the object's side: these radii take them as on it.
  static FingertipFusionSettings Touching() {
    FingertipFusionSettings s;
    s.contact_min_radius = 0;
    s.contact_radius = 1.0;
    return s;
  }
  double* object() { return state_.state.data() + object_qpos_; }

  ModelPtr m_;
  std::vector<int> sites_;
  int object_qpos_ = 0;
  PlannerState state_;
};

TEST_F(FingertipFusionTest, StartsFromTheCamerasThenLowPassesTheirOffset) {
  FingertipFusion fusion(m_.get(), sites_, object_qpos_, Touching());
  const double z0 = object()[2];
  fusion.Fuse(1.0, &state_);
  EXPECT_TRUE(fusion.tips_on_object() && fusion.active());
  EXPECT_DOUBLE_EQ(object()[2], z0);  // the first offset is the cameras'
  // the cameras see the object 1 mm higher 10 ms later, the fingertips did not move: the estimate
  // follows by a = 1 - exp(-2π 2 Hz 0.01 s) of it
  object()[2] = z0 + 0.001;
  fusion.Fuse(1.01, &state_);
  const double a = 1 - std::exp(-2 * std::numbers::pi * 2 * 0.01);
  EXPECT_NEAR(object()[2], z0 + a * 0.001, 1e-12);
}

TEST_F(FingertipFusionTest, AJumpOrAFingertipOffTheObjectLeavesTheCamerasPosition) {
  FingertipFusion fusion(m_.get(), sites_, object_qpos_, Touching());
  fusion.Fuse(1.0, &state_);
  const double z = object()[2] + 0.005;  // beyond the 3 mm guard
  object()[2] = z;
  fusion.Fuse(1.01, &state_);
  EXPECT_FALSE(fusion.active());
  EXPECT_EQ(object()[2], z);
  fusion.Fuse(1.02, &state_);  // and restarts from the cameras' offset
  EXPECT_TRUE(fusion.active());
  EXPECT_DOUBLE_EQ(object()[2], z);

  FingertipFusion strict(m_.get(), sites_, object_qpos_, FingertipFusionSettings{});
  strict.Fuse(1.0, &state_);
  EXPECT_FALSE(strict.tips_on_object() || strict.active());
}

TEST_F(FingertipFusionTest, RejectsNoSitesAndNoCutoff) {
  EXPECT_THROW(FingertipFusion(m_.get(), {}, object_qpos_, Touching()), std::invalid_argument);
  FingertipFusionSettings off = Touching();
  off.cutoff_hz = 0;
  EXPECT_THROW(FingertipFusion(m_.get(), sites_, object_qpos_, off), std::invalid_argument);
}

}  // namespace
}  // namespace dexmpc
