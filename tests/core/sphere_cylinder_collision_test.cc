// The analytic sphere-cylinder collision: exact distances, MuJoCo's conventions, agreement with
// the engine's MPR where MPR is exact, and how each model gets its collider: registered by the
// loaders, kept by copies, dropped when the model is freed.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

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
    path_ = testing::TestTempPath("sphere_cylinder", ".xml").string();
    std::ofstream(path_) << kModel;
    m_ = LoadModel(path_);
    d_ = MakeData(m_.get());
    disc_ = mj_name2id(m_.get(), mjOBJ_GEOM, "disc");
    mj_forward(m_.get(), d_.get());
  }

  // Sets the test model's collider, puts the ball's centre at `local` in the disc's frame and
  // collides.
  int Collide(const double local[3], SphereCylinderCollider collider) {
    SetSphereCylinderCollider(m_.get(), collider);
    return Collide(m_.get(), d_.get(), local);
  }
  // The same on model m (of the test model's layout) as m's collider is.
  int Collide(const mjModel* m, mjData* d, const double local[3]) const {
    mj_forward(m, d);  // the disc's pose
    const mjtNum* pos = d->geom_xpos + 3 * disc_;
    mjtNum world[3];
    mju_mulMatVec(world, d->geom_xmat + 9 * disc_, local, 3, 3);
    for (int i = 0; i < 3; ++i) d->qpos[i] = pos[i] + world[i];
    mj_forward(m, d);
    return d->ncon;
  }
  // The test model loaded by MuJoCo alone, as a program of its own would: never registered.
  mjModel* LoadUnregistered() const {
    char error[1000] = "";
    mjModel* m = mj_loadXML(path_.c_str(), nullptr, error, sizeof(error));
    EXPECT_NE(m, nullptr) << error;
    return m;
  }

  // The contact's normal in the disc's frame.
  void LocalNormal(double out[3]) const { mju_mulMatTVec(out, d_->geom_xmat + 9 * disc_, d_->contact[0].frame, 3, 3); }

  std::string path_;
  ModelPtr m_;
  DataPtr d_;
  int disc_ = -1;
};

// The off-centre-line point where MPR's depth is biased: the two colliders' depths differ.
constexpr double kNearRim[3] = {0.046, 0.003, 0.0105};

TEST_F(SphereCylinderCollisionTest, LoadModelRegistersTheClosedFormUnlessToldOtherwise) {
  EXPECT_EQ(SphereCylinderColliderOf(m_.get()), SphereCylinderCollider::kAnalytic);
  const ModelPtr engine = LoadModel(path_, SphereCylinderCollider::kMuJoCo);
  EXPECT_EQ(SphereCylinderColliderOf(engine.get()), SphereCylinderCollider::kMuJoCo);
  SetSphereCylinderCollider(m_.get(), SphereCylinderCollider::kMuJoCo);
  EXPECT_EQ(SphereCylinderColliderOf(m_.get()), SphereCylinderCollider::kMuJoCo);
  SetSphereCylinderCollider(m_.get(), SphereCylinderCollider::kAnalytic);
  SetSphereCylinderCollider(m_.get(), SphereCylinderCollider::kAnalytic);  // registered once
  EXPECT_EQ(SphereCylinderColliderOf(m_.get()), SphereCylinderCollider::kAnalytic);
  SetSphereCylinderCollider(m_.get(), SphereCylinderCollider::kMuJoCo);  // one unregistration undoes both
  EXPECT_EQ(SphereCylinderColliderOf(m_.get()), SphereCylinderCollider::kMuJoCo);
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

// The dispatcher sends a registered model to the closed form and every other model in the process
// to MuJoCo's MPR: the same model unregistered, one loaded with MuJoCo's collider, one that MuJoCo
// loaded alone.
TEST_F(SphereCylinderCollisionTest, ARegisteredModelTakesTheClosedFormAndOthersKeepMpr) {
  ASSERT_EQ(Collide(kNearRim, SphereCylinderCollider::kAnalytic), 1);
  const double exact = d_->contact[0].dist;
  ASSERT_EQ(Collide(kNearRim, SphereCylinderCollider::kMuJoCo), 1);
  const double mpr = d_->contact[0].dist;
  ASSERT_GT(std::abs(exact - mpr), 1e-5);

  SetSphereCylinderCollider(m_.get(), SphereCylinderCollider::kAnalytic);
  const ModelPtr engine = LoadModel(path_, SphereCylinderCollider::kMuJoCo);
  const ModelPtr alone(LoadUnregistered());
  for (const mjModel* m : {engine.get(), alone.get()}) {
    const DataPtr d = MakeData(m);
    ASSERT_EQ(Collide(m, d.get(), kNearRim), 1);
    EXPECT_EQ(d->contact[0].dist, mpr);
  }
  ASSERT_EQ(Collide(m_.get(), d_.get(), kNearRim), 1);
  EXPECT_EQ(d_->contact[0].dist, exact);
}

// A copy collides as its source does (the planner's copies of the task's model).
TEST_F(SphereCylinderCollisionTest, ACopyKeepsItsSourcesCollider) {
  ASSERT_EQ(Collide(kNearRim, SphereCylinderCollider::kAnalytic), 1);
  const double exact = d_->contact[0].dist;
  const ModelPtr analytic_copy = CopyModel(m_.get());
  const ModelPtr engine = LoadModel(path_, SphereCylinderCollider::kMuJoCo);
  const ModelPtr engine_copy = CopyModel(engine.get());
  EXPECT_EQ(SphereCylinderColliderOf(analytic_copy.get()), SphereCylinderCollider::kAnalytic);
  EXPECT_EQ(SphereCylinderColliderOf(engine_copy.get()), SphereCylinderCollider::kMuJoCo);
  const DataPtr d = MakeData(analytic_copy.get());
  ASSERT_EQ(Collide(analytic_copy.get(), d.get(), kNearRim), 1);
  EXPECT_EQ(d->contact[0].dist, exact);
  // the copy is registered in its own right: unregistering the source leaves it
  SetSphereCylinderCollider(m_.get(), SphereCylinderCollider::kMuJoCo);
  EXPECT_EQ(SphereCylinderColliderOf(analytic_copy.get()), SphereCylinderCollider::kAnalytic);
}

// A model freed through ModelPtr leaves the registry: a model MuJoCo makes later, at the address
// the freed one had or not, collides with MPR, and the freed models' slots are taken again.
TEST_F(SphereCylinderCollisionTest, AFreedModelIsUnregistered) {
  ASSERT_EQ(Collide(kNearRim, SphereCylinderCollider::kMuJoCo), 1);
  const double mpr = d_->contact[0].dist;
  ModelPtr freed = CopyModel(m_.get());
  SetSphereCylinderCollider(freed.get(), SphereCylinderCollider::kAnalytic);
  const mjModel* address = freed.get();
  freed.reset();
  EXPECT_EQ(SphereCylinderColliderOf(address), SphereCylinderCollider::kMuJoCo);
  const ModelPtr later(LoadUnregistered());  // often at the freed model's address
  EXPECT_EQ(SphereCylinderColliderOf(later.get()), SphereCylinderCollider::kMuJoCo);
  const DataPtr d = MakeData(later.get());
  ASSERT_EQ(Collide(later.get(), d.get(), kNearRim), 1);
  EXPECT_EQ(d->contact[0].dist, mpr);

  // registering past the table's size throws and registers nothing; freeing models gives their
  // slots back (a process that makes models run after run never runs out)
  SetSphereCylinderCollider(m_.get(), SphereCylinderCollider::kAnalytic);  // m_ takes one slot
  for (int round = 0; round < 2; ++round) {
    std::vector<ModelPtr> copies;
    try {
      for (int i = 0; i <= kMaxAnalyticModels; ++i) copies.push_back(CopyModel(m_.get()));
      ADD_FAILURE() << "registered more than kMaxAnalyticModels models";
    } catch (const std::length_error&) {
    }
    EXPECT_EQ(copies.size(), static_cast<size_t>(kMaxAnalyticModels - 1)) << "round " << round;
  }
}

}  // namespace
}  // namespace dexmpc
