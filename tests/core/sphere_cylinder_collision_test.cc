// The analytic sphere-cylinder collision: exact distances, MuJoCo's conventions, agreement with
// the engine's MPR where MPR is exact, and how it is installed, for every model or for one.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "dexmpc/core/model.h"
#include "dexmpc/core/sphere_cylinder_collision.h"
#include "../common/temp_path.h"

namespace dexmpc {
namespace {

// A free sphere (radius 1 cm) and a tilted cylinder (radius 4 cm, half-height 5 mm: the lift
// object's lip), colliding only with each other, through an explicit pair with a margin.
constexpr char kModel[] = R"(
<mujoco>
  <option gravity="0 0 0" mpr_tolerance="1e-12"/>
  <worldbody>
    <body name="ball">
      <freejoint/>
      <geom name="ball" type="sphere" size="0.01" contype="0" conaffinity="0"/>
    </body>
    <body pos="0.1 -0.05 0.2" euler="20 -35 50">
      <geom name="disc" type="cylinder" size="0.04 0.005" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
  <contact>
    <pair geom1="ball" geom2="disc" margin="0.002"/>
  </contact>
</mujoco>)";

constexpr double kBallRadius = 0.01;
constexpr double kRadius = 0.04;
constexpr double kHalfHeight = 0.005;

class SphereCylinderCollisionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto path = testing::TestTempPath("sphere_cylinder", ".xml");
    std::ofstream(path) << kModel;
    m_ = LoadModel(path.string());
    d_ = MakeData(m_.get());
    disc_ = mj_name2id(m_.get(), mjOBJ_GEOM, "disc");
    mj_forward(m_.get(), d_.get());
  }
  void TearDown() override { UseSphereCylinderCollider(SphereCylinderCollider::kMuJoCo); }

  // Puts the ball's centre at `local` in the disc's frame and collides with `collider`.
  int Collide(const double local[3], SphereCylinderCollider collider) {
    UseSphereCylinderCollider(collider);
    const mjtNum* pos = d_->geom_xpos + 3 * disc_;
    mjtNum world[3];
    mju_mulMatVec(world, d_->geom_xmat + 9 * disc_, local, 3, 3);
    for (int i = 0; i < 3; ++i) d_->qpos[i] = pos[i] + world[i];
    mj_forward(m_.get(), d_.get());
    return d_->ncon;
  }

  // The contact's normal in the disc's frame.
  void LocalNormal(double out[3]) const { mju_mulMatTVec(out, d_->geom_xmat + 9 * disc_, d_->contact[0].frame, 3, 3); }

  ModelPtr m_;
  DataPtr d_;
  int disc_ = -1;
};

TEST_F(SphereCylinderCollisionTest, MuJoCosOwnIsTheDefaultAndTheChoiceSwitches) {
  EXPECT_EQ(CurrentSphereCylinderCollider(), SphereCylinderCollider::kMuJoCo);
  EXPECT_EQ(UseSphereCylinderCollider(SphereCylinderCollider::kAnalytic), SphereCylinderCollider::kMuJoCo);
  EXPECT_EQ(CurrentSphereCylinderCollider(), SphereCylinderCollider::kAnalytic);
  EXPECT_EQ(UseSphereCylinderCollider(SphereCylinderCollider::kMuJoCo), SphereCylinderCollider::kAnalytic);
  EXPECT_EQ(CurrentSphereCylinderCollider(), SphereCylinderCollider::kMuJoCo);
}

// One point in each region, the signed distance and the normal (from ball to disc, local) known.
TEST_F(SphereCylinderCollisionTest, GivesTheExactDistanceAndNormalInEachRegion) {
  struct Case {
    const char* region;
    double local[3];
    double dist;
    double normal[3];
  };
  const double rim = std::sqrt(0.5) * 0.003;  // 3 mm from the rim at 45 degrees
  const Case cases[] = {
      {"above the cap", {0.01, -0.02, kHalfHeight + kBallRadius - 0.001}, -0.001, {0, 0, -1}},
      {"below the cap", {0, 0.015, -(kHalfHeight + kBallRadius) + 0.0005}, -0.0005, {0, 0, 1}},
      {"beside the side", {0, -(kRadius + kBallRadius - 0.0015), 0.002}, -0.0015, {0, 1, 0}},
      {"past the rim", {kRadius + rim, 0, kHalfHeight + rim}, 0.003 - kBallRadius, {-std::sqrt(0.5), 0, -std::sqrt(0.5)}},
      {"inside, nearer the cap", {0.01, 0, 0.004}, -(0.001 + kBallRadius), {0, 0, -1}},
      {"inside, nearer the side", {0, kRadius - 0.0005, 0}, -(0.0005 + kBallRadius), {0, -1, 0}},
      {"within the margin", {0, 0, kHalfHeight + kBallRadius + 0.0015}, 0.0015, {0, 0, -1}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.region);
    ASSERT_EQ(Collide(c.local, SphereCylinderCollider::kAnalytic), 1);
    const mjContact& con = d_->contact[0];
    EXPECT_NEAR(con.dist, c.dist, 1e-15);
    double n[3];
    LocalNormal(n);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(n[i], c.normal[i], 1e-12);
    // the position lies midway between the ball's surface and the disc's, along the normal
    const mjtNum* ball = d_->geom_xpos;  // the ball is geom 0
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(con.pos[i], ball[i] + con.frame[i] * (kBallRadius + con.dist / 2), 1e-15);
    }
  }
  // beyond the margin: nothing
  const double far[3] = {0, 0, kHalfHeight + kBallRadius + 0.0025};
  EXPECT_EQ(Collide(far, SphereCylinderCollider::kAnalytic), 0);
}

// MPR does not find nearest points: its depth and normal are those of the Minkowski difference
// where the line through the two centres leaves it, which for a ball beside a wide, thin disc is
// millimetres and degrees away from the nearest points. Where that line is the normal (the ball
// on the disc's axis, or in its mid-plane), MPR at tolerance 1e-12 is exact, and both must agree.
TEST_F(SphereCylinderCollisionTest, AgreesWithMprWhereTheCentreLineIsTheNormal) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1, 1), depth(0.0002, 0.003);
  for (int i = 0; i < 200; ++i) {
    const double sink = depth(rng);
    const double angle = std::numbers::pi * unit(rng);
    double center[3];
    if (i % 2 == 0) {  // in the mid-plane, beside the side
      const double r = kRadius + kBallRadius - sink;
      center[0] = r * std::cos(angle), center[1] = r * std::sin(angle), center[2] = 0;
    } else {  // on the axis, over either cap
      center[0] = 0, center[1] = 0, center[2] = (unit(rng) > 0 ? 1 : -1) * (kHalfHeight + kBallRadius - sink);
    }
    ASSERT_EQ(Collide(center, SphereCylinderCollider::kMuJoCo), 1) << "case " << i;
    const mjContact mpr = d_->contact[0];
    ASSERT_EQ(Collide(center, SphereCylinderCollider::kAnalytic), 1) << "case " << i;
    const mjContact& exact = d_->contact[0];
    EXPECT_NEAR(exact.dist, -sink, 1e-15) << "case " << i;
    EXPECT_NEAR(exact.dist, mpr.dist, 1e-9) << "case " << i;
    EXPECT_GT(mju_dot3(exact.frame, mpr.frame), std::cos(1e-6)) << "case " << i;
    // where along the normal the point sits is each method's convention (MPR's moves with the
    // disc's tilt); on the surface, the two points agree
    double offset[3];
    mju_sub3(offset, exact.pos, mpr.pos);
    mju_addToScl3(offset, exact.frame, -mju_dot3(offset, exact.frame));
    EXPECT_LT(mju_norm3(offset), 1e-8) << "case " << i;
  }
}

// A model registered with AnalyticSphereCylinderFor collides in closed form while the table holds
// MuJoCo's entry; another model in the process (a copy of it: the planner's beside the world's)
// keeps MPR, and unregistering gives the model MPR back.
TEST_F(SphereCylinderCollisionTest, ARegisteredModelTakesTheClosedFormAndOthersKeepMpr) {
  const double near_rim[3] = {0.046, 0.003, 0.0105};  // off the centre line: MPR's depth is biased
  ASSERT_EQ(Collide(near_rim, SphereCylinderCollider::kAnalytic), 1);
  const double exact = d_->contact[0].dist;
  ASSERT_EQ(Collide(near_rim, SphereCylinderCollider::kMuJoCo), 1);
  const double mpr = d_->contact[0].dist;
  ASSERT_GT(std::abs(exact - mpr), 1e-5);

  const ModelPtr other = CopyModel(m_.get());
  const DataPtr other_data = MakeData(other.get());
  mju_copy(other_data->qpos, d_->qpos, m_->nq);
  AnalyticSphereCylinderFor(m_.get(), true);
  AnalyticSphereCylinderFor(m_.get(), true);  // registered once
  ASSERT_EQ(Collide(near_rim, SphereCylinderCollider::kMuJoCo), 1);
  EXPECT_EQ(d_->contact[0].dist, exact);
  mj_forward(other.get(), other_data.get());
  ASSERT_EQ(other_data->ncon, 1);
  EXPECT_EQ(other_data->contact[0].dist, mpr);
  EXPECT_EQ(CurrentSphereCylinderCollider(), SphereCylinderCollider::kMuJoCo);

  AnalyticSphereCylinderFor(m_.get(), false);
  ASSERT_EQ(Collide(near_rim, SphereCylinderCollider::kMuJoCo), 1);
  EXPECT_EQ(d_->contact[0].dist, mpr);
}

}  // namespace
}  // namespace dexmpc
