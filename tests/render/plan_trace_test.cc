// The plan trace's geoms for a Policy with known states (no display needed: mjvScene only).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"
#include "dexmpc/core/platform.h"
#include "dexmpc/core/state.h"
#include "dexmpc/planners/policy.h"
#include "dexmpc/render/plan_trace.h"
#include "render_test_util.h"

// Counts heap allocations while counting_allocations is set, to check "allocation-free".
// (GCC 12 takes the replaced operators, once inlined, for a new/free mismatch.)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
namespace {
bool counting_allocations = false;
int allocations = 0;
}  // namespace
void* operator new(size_t size) {
  if (counting_allocations) ++allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }

namespace dexmpc {
namespace {

class PlanTraceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = LoadModel(render_test::kTask);
    platform_ = Platform(model_.get(), render_test::kTask);
    data_ = MakeData(model_.get());
    scene_ = {};
    mjv_defaultScene(&scene_);
    mjv_makeScene(model_.get(), &scene_, 1000);
    mjv_defaultOption(&option_);
    mjv_defaultCamera(&camera_);
  }
  void TearDown() override { mjv_freeScene(&scene_); }

  // horizon+1 knot states: the home keyframe, the object moving +x 4 mm and arm 0's yaw
  // 0.01 rad per knot
  Policy MakePolicy(int horizon) const {
    const mjModel* m = model_.get();
    const int nx = StateDim(m);
    std::vector<double> states((horizon + 1) * nx, 0.0);
    for (int k = 0; k <= horizon; ++k) {
      double* x = states.data() + k * nx;
      for (int i = 0; i < m->nq; ++i) x[i] = m->key_qpos[i];
      x[12] += 0.004 * k;
      x[0] += 0.01 * k;
    }
    Policy policy;
    policy.Allocate(m, horizon);
    const std::vector<double> controls(horizon * m->nu, 0.0);
    policy.Set(1.5, 0.01, states.data(), controls.data(), nullptr, 0, 7);
    return policy;
  }

  // the scene as the viewer makes it, before the trace is added
  int UpdateScene() {
    mj_resetDataKeyframe(model_.get(), data_.get(), 0);
    mj_forward(model_.get(), data_.get());
    mjv_updateScene(model_.get(), data_.get(), &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
    return scene_.ngeom;
  }

  ModelPtr model_;
  Platform platform_;
  DataPtr data_;
  mjvScene scene_;
  mjvOption option_;
  mjvCamera camera_;
};

TEST_F(PlanTraceTest, AddsASphereAndASegmentPerPointAndKnotAndTheTarget) {
  const int horizon = 30;
  const Policy policy = MakePolicy(horizon);
  PlanTrace trace(model_.get(), platform_);
  trace.Update(policy);
  const int knots = horizon + 1;
  const int expected = 5 * knots + 5 * (knots - 1) + 1;  // spheres, segments, target
  EXPECT_EQ(trace.knots(), knots);
  EXPECT_EQ(trace.GeomCount(), expected);

  const int before = UpdateScene();
  EXPECT_EQ(trace.AddTo(&scene_), expected);
  ASSERT_EQ(scene_.ngeom, before + expected);
  int spheres = 0, lines = 0;
  for (int i = before; i < scene_.ngeom; ++i) {
    const mjvGeom& g = scene_.geoms[i];
    EXPECT_EQ(g.category, mjCAT_DECOR);
    EXPECT_LT(g.rgba[3], 1.0f) << "not translucent";
    spheres += g.type == mjGEOM_SPHERE;
    lines += g.type == mjGEOM_LINE;
  }
  EXPECT_EQ(spheres, 5 * knots + 1);
  EXPECT_EQ(lines, 5 * (knots - 1));
  // the target marker: last, where the planning model puts the target (5 cm above the object)
  const mjvGeom& marker = scene_.geoms[scene_.ngeom - 1];
  EXPECT_FLOAT_EQ(marker.pos[2], 0.11f);
}

TEST_F(PlanTraceTest, ShowsThePlanningModelsKinematicsOnEachKnot) {
  const mjModel* m = model_.get();
  const Policy policy = MakePolicy(10);
  PlanTrace trace(m, platform_);
  trace.Update(policy);
  const int object = mj_name2id(m, mjOBJ_SITE, "object_center");
  const int tip0 = mj_name2id(m, mjOBJ_SITE, "arm0_tip");
  const int tip3 = mj_name2id(m, mjOBJ_SITE, "arm3_tip");
  for (int k = 0; k <= 10; ++k) {
    SetState(m, data_.get(), policy.states().data() + k * StateDim(m));
    mj_kinematics(m, data_.get());
    for (int i = 0; i < 3; ++i) {
      EXPECT_DOUBLE_EQ(trace.point(k, 0)[i], data_->site_xpos[3 * object + i]);
      EXPECT_DOUBLE_EQ(trace.point(k, 1)[i], data_->site_xpos[3 * tip0 + i]);
      EXPECT_DOUBLE_EQ(trace.point(k, 4)[i], data_->site_xpos[3 * tip3 + i]);
    }
  }
  EXPECT_NEAR(trace.point(10, 0)[0] - trace.point(0, 0)[0], 0.04, 1e-12);   // the object moved
  EXPECT_GT(std::abs(trace.point(10, 1)[1] - trace.point(0, 1)[1]), 1e-3);  // arm 0 turned
  EXPECT_DOUBLE_EQ(trace.point(10, 2)[1], trace.point(0, 2)[1]);            // arm 1 did not
  // a segment joins consecutive knots
  const int before = UpdateScene();
  trace.AddTo(&scene_);
  const mjvGeom& first_segment = scene_.geoms[before + 1];  // object: sphere 0, segment 0-1
  ASSERT_EQ(first_segment.type, mjGEOM_LINE);
  EXPECT_NEAR(first_segment.pos[0], trace.point(0, 0)[0], 1e-6);
  EXPECT_NEAR(first_segment.size[2], 0.004, 1e-6);  // mjGEOM_LINE: size[2] is the length
}

TEST_F(PlanTraceTest, FollowsTheSettingsAndTheTarget) {
  const Policy policy = MakePolicy(8);
  PlanTraceSettings spheres_only;
  spheres_only.lines = false;
  spheres_only.target_radius = 0;
  PlanTrace a(model_.get(), platform_, spheres_only);
  a.Update(policy);
  EXPECT_EQ(a.GeomCount(), 5 * 9);

  PlanTraceSettings lines_only;
  lines_only.spheres = false;
  PlanTrace b(model_.get(), platform_, lines_only);
  const double target[3] = {0.05, -0.02, 0.2};
  b.Update(policy, target);
  EXPECT_EQ(b.GeomCount(), 5 * 8 + 1);
  const int before = UpdateScene();
  EXPECT_EQ(b.AddTo(&scene_), 5 * 8 + 1);
  const mjvGeom& marker = scene_.geoms[scene_.ngeom - 1];
  EXPECT_EQ(marker.type, mjGEOM_SPHERE);
  EXPECT_FLOAT_EQ(marker.pos[0], 0.05f);
  EXPECT_FLOAT_EQ(marker.pos[1], -0.02f);
  EXPECT_FLOAT_EQ(marker.pos[2], 0.2f);
  EXPECT_EQ(scene_.ngeom, before + 41);
}

TEST_F(PlanTraceTest, StopsWhenTheSceneIsFullAndClears) {
  const Policy policy = MakePolicy(30);
  PlanTrace trace(model_.get(), platform_);
  trace.Update(policy);
  const int before = UpdateScene();
  scene_.maxgeom = before + 20;  // room for 20 only (the buffer itself is larger)
  EXPECT_EQ(trace.AddTo(&scene_), 20);
  EXPECT_EQ(scene_.ngeom, scene_.maxgeom);
  EXPECT_EQ(trace.AddTo(&scene_), 0);
  scene_.maxgeom = 1000;

  trace.Update(Policy());  // an empty policy
  EXPECT_EQ(trace.GeomCount(), 0);
  trace.Update(policy);
  trace.Clear();
  EXPECT_EQ(trace.GeomCount(), 0);
  UpdateScene();
  EXPECT_EQ(trace.AddTo(&scene_), 0);
}

TEST_F(PlanTraceTest, IsAllocationFreePerFrame) {
  const Policy policy = MakePolicy(30);
  PlanTrace trace(model_.get(), platform_);
  trace.Update(policy);  // setup
  UpdateScene();
  const int before = scene_.ngeom;
  allocations = 0;
  counting_allocations = true;
  for (int frame = 0; frame < 10; ++frame) {
    trace.Update(policy);
    scene_.ngeom = before;
    trace.AddTo(&scene_);
  }
  counting_allocations = false;
  EXPECT_EQ(allocations, 0);
}

TEST_F(PlanTraceTest, RejectsAPolicyOfAnotherModel) {
  // a model with another state size: one free body
  const std::string path = render_test::TempPath("one_body.xml");
  std::FILE* file = std::fopen(path.c_str(), "w");
  ASSERT_NE(file, nullptr);
  std::fputs(
      "<mujoco><worldbody><body><freejoint/><geom size=\"0.1\"/></body></worldbody>"
      "</mujoco>",
      file);
  std::fclose(file);
  const ModelPtr other = LoadModel(path);
  std::remove(path.c_str());
  Policy policy;
  policy.Allocate(other.get(), 4);
  const std::vector<double> states(5 * StateDim(other.get()), 0.0);
  policy.Set(0, 0.01, states.data(), nullptr, nullptr, 0, 1);
  PlanTrace trace(model_.get(), platform_);
  EXPECT_THROW(trace.Update(policy), std::invalid_argument);

  // and a planning model without the traced sites
  EXPECT_THROW(PlanTrace(other.get(), Platform(other.get(), path)), InputError);
}

}  // namespace
}  // namespace dexmpc
