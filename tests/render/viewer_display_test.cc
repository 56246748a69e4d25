// The live viewer with a trivial source: the lift world stepping with zero controls (needs a
// display: run under xvfb-run).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include "dexmpc/core/model.h"
#include "dexmpc/render/render_error.h"
#include "dexmpc/render/viewer.h"
#include "dexmpc/render/viewer_options.h"
#include "dexmpc/render/viewer_source.h"
#include "render_test_util.h"

namespace dexmpc {
namespace {

using render_test::DisplayTest;

// The world with zero controls, recording what the viewer asks of it.
class WorldSource : public ViewerSource {
 public:
  WorldSource() : model_(LoadModel(render_test::kWorld)), data_(MakeData(model_.get())) {
    target_ = model_->body_mocapid[mj_name2id(model_.get(), mjOBJ_BODY, "target")];
    Reset();
    resets = 0;
  }
  const mjModel* model() const override { return model_.get(); }
  const mjData* data() const override { return data_.get(); }
  void Advance(double seconds) override {
    ++advances;
    advanced += seconds;
    const double end = data_->time + seconds;
    while (data_->time < end - 0.5 * model_->opt.timestep) mj_step(model_.get(), data_.get());
  }
  void Reset() override {
    ++resets;
    mj_resetDataKeyframe(model_.get(), data_.get(), 0);
    mj_forward(model_.get(), data_.get());
  }
  void AddPlanTrace(mjvScene*) override { ++traces; }
  void MoveTarget(double dx, double dy, double dz) override {
    double* p = data_->mocap_pos + 3 * target_;
    p[0] += dx;
    p[1] += dy;
    p[2] += dz;
  }
  void ApplyPerturbation(const mjvPerturb& perturb) override {
    last_perturb = perturb;
    mju_zero(data_->xfrc_applied, 6 * model_->nbody);
    mjv_applyPerturbPose(model_.get(), data_.get(), &perturb, 0);
    mjv_applyPerturbForce(model_.get(), data_.get(), &perturb);
  }
  std::string Overlay() const override { return "Cost\t1.25\nPlanner\t42 Hz\nno value"; }

  const double* target() const { return data_->mocap_pos + 3 * target_; }
  mjData* mutable_data() { return data_.get(); }

  int advances = 0, resets = 0, traces = 0;
  double advanced = 0;
  mjvPerturb last_perturb{};

 private:
  ModelPtr model_;
  DataPtr data_;
  int target_ = -1;
};

TEST_F(DisplayTest, ViewerRendersFramesAndWritesAScreenshotShowingTheObject) {
  const std::string path = render_test::TempPath("viewer.png");
  std::filesystem::remove(path);
  ViewerSettings settings;
  ParseViewerOptions({"--frames", "10", "--screenshot", path}, &settings);
  WorldSource source;
  {
    Viewer viewer(&source, settings);
    EXPECT_EQ(viewer.Run(), 10);
    EXPECT_EQ(viewer.frames(), 10);
  }
  EXPECT_EQ(source.advances, 10);
  EXPECT_GT(source.data()->time, 0.0);
  EXPECT_GE(source.traces, 10);

  // a valid PNG (read by ffmpeg) of the window, with the object near its centre
  const render_test::Image image = render_test::DecodeWithFfmpeg(path);
  ASSERT_EQ(image.width, 1280) << "not a PNG ffmpeg can read: " << path;
  ASSERT_EQ(image.height, 720);
  ASSERT_EQ(image.rgb.size(), 1280u * 720 * 3);
  const render_test::OrangeStats orange = render_test::CountOrange(image.rgb.data(), 1280, 720);
  EXPECT_GT(orange.count, 3000);
  EXPECT_NEAR(orange.mean_x, 640, 128);
  EXPECT_NEAR(orange.mean_y, 360, 108);
  std::filesystem::remove(path);
}

TEST_F(DisplayTest, ViewerKeysPauseStepResetMoveTheTargetAndQuit) {
  WorldSource source;
  ViewerSettings settings;
  settings.width = 320;
  settings.height = 240;
  settings.target_step = 0.01;
  Viewer viewer(&source, settings);
  ASSERT_TRUE(viewer.Frame());
  EXPECT_FALSE(viewer.paused());

  viewer.OnKey(GLFW_KEY_SPACE, GLFW_PRESS, 0);
  EXPECT_TRUE(viewer.paused());
  const double paused_at = source.data()->time;
  ASSERT_TRUE(viewer.Frame());
  ASSERT_TRUE(viewer.Frame());
  EXPECT_EQ(source.data()->time, paused_at) << "ran while paused";

  // right arrow when paused: one step
  viewer.OnKey(GLFW_KEY_RIGHT, GLFW_PRESS, 0);
  ASSERT_TRUE(viewer.Frame());
  EXPECT_NEAR(source.data()->time, paused_at + source.model()->opt.timestep, 1e-12);

  // arrows and page keys: the target (shift+right moves it even when paused)
  const double x0 = source.target()[0], y0 = source.target()[1], z0 = source.target()[2];
  viewer.OnKey(GLFW_KEY_RIGHT, GLFW_PRESS, GLFW_MOD_SHIFT);
  viewer.OnKey(GLFW_KEY_UP, GLFW_PRESS, 0);
  viewer.OnKey(GLFW_KEY_UP, GLFW_REPEAT, 0);
  viewer.OnKey(GLFW_KEY_PAGE_DOWN, GLFW_PRESS, 0);
  EXPECT_NEAR(source.target()[0], x0 + 0.01, 1e-12);
  EXPECT_NEAR(source.target()[1], y0 + 0.02, 1e-12);
  EXPECT_NEAR(source.target()[2], z0 - 0.01, 1e-12);
  viewer.OnKey(GLFW_KEY_LEFT, GLFW_PRESS, 0);
  viewer.OnKey(GLFW_KEY_DOWN, GLFW_PRESS, 0);
  viewer.OnKey(GLFW_KEY_PAGE_UP, GLFW_PRESS, 0);
  EXPECT_NEAR(source.target()[0], x0, 1e-12);
  EXPECT_NEAR(source.target()[1], y0 + 0.01, 1e-12);
  EXPECT_NEAR(source.target()[2], z0, 1e-12);
  EXPECT_NEAR(source.data()->time, paused_at + source.model()->opt.timestep, 1e-12);

  viewer.OnKey(GLFW_KEY_BACKSPACE, GLFW_PRESS, 0);
  EXPECT_EQ(source.resets, 1);
  EXPECT_EQ(source.data()->time, 0.0);

  viewer.OnKey(GLFW_KEY_SPACE, GLFW_PRESS, 0);
  EXPECT_FALSE(viewer.paused());
  ASSERT_TRUE(viewer.Frame());
  EXPECT_GT(source.data()->time, 0.0);

  viewer.OnKey(GLFW_KEY_ESCAPE, GLFW_PRESS, 0);
  EXPECT_FALSE(viewer.Frame());
}

TEST_F(DisplayTest, ViewerSelectsAndPerturbsTheObjectWithTheMouse) {
  WorldSource source;
  ViewerSettings settings;
  settings.start_paused = true;
  Viewer viewer(&source, settings);
  ASSERT_TRUE(viewer.Frame());
  const int object = mj_name2id(source.model(), mjOBJ_BODY, "object");

  // ctrl+double-click on the object, at the middle of the window's object pixels
  const double x = 640, y = 370;
  viewer.OnMouseButton(GLFW_MOUSE_BUTTON_LEFT, GLFW_PRESS, GLFW_MOD_CONTROL, x, y);
  viewer.OnMouseButton(GLFW_MOUSE_BUTTON_LEFT, GLFW_RELEASE, GLFW_MOD_CONTROL, x, y);
  viewer.OnMouseButton(GLFW_MOUSE_BUTTON_LEFT, GLFW_PRESS, GLFW_MOD_CONTROL, x, y);
  viewer.OnMouseButton(GLFW_MOUSE_BUTTON_LEFT, GLFW_RELEASE, GLFW_MOD_CONTROL, x, y);
  ASSERT_EQ(viewer.selected_body(), object);

  // ctrl+right drag: translate it
  viewer.OnMouseButton(GLFW_MOUSE_BUTTON_RIGHT, GLFW_PRESS, GLFW_MOD_CONTROL, x, y);
  viewer.OnMouseMove(x + 40, y - 60);
  ASSERT_TRUE(viewer.Frame());
  EXPECT_EQ(source.last_perturb.select, object);
  EXPECT_EQ(source.last_perturb.active, mjPERT_TRANSLATE);
  const double* xpos = source.data()->xpos + 3 * object;
  const double* refpos = source.last_perturb.refpos;
  EXPECT_GT(std::hypot(refpos[0] - xpos[0], refpos[1] - xpos[1], refpos[2] - xpos[2]), 0.01)
      << "the drag did not move the reference";
  // the source turned the active perturbation into a spring force on the object
  double force = 0;
  for (int i = 0; i < 6; ++i) force += std::abs(source.data()->xfrc_applied[6 * object + i]);
  EXPECT_GT(force, 0.0);
  viewer.OnMouseButton(GLFW_MOUSE_BUTTON_RIGHT, GLFW_RELEASE, GLFW_MOD_CONTROL, x + 40, y - 60);
  ASSERT_TRUE(viewer.Frame());
  EXPECT_EQ(source.last_perturb.active, 0);

  // plain drags move the camera; a double-click on the background deselects
  const double azimuth = viewer.camera()->azimuth;
  viewer.OnMouseButton(GLFW_MOUSE_BUTTON_LEFT, GLFW_PRESS, 0, 100, 100);
  viewer.OnMouseMove(200, 100);
  viewer.OnMouseButton(GLFW_MOUSE_BUTTON_LEFT, GLFW_RELEASE, 0, 200, 100);
  EXPECT_NE(viewer.camera()->azimuth, azimuth);
  // the wheel zooms as in MuJoCo's samples: up (positive) moves away, down comes closer
  const double distance = viewer.camera()->distance;
  viewer.OnScroll(2);
  EXPECT_GT(viewer.camera()->distance, distance);
  viewer.OnScroll(-4);
  EXPECT_LT(viewer.camera()->distance, distance);
  viewer.OnMouseButton(GLFW_MOUSE_BUTTON_LEFT, GLFW_PRESS, 0, 640, 20);
  viewer.OnMouseButton(GLFW_MOUSE_BUTTON_LEFT, GLFW_RELEASE, 0, 640, 20);
  viewer.OnMouseButton(GLFW_MOUSE_BUTTON_LEFT, GLFW_PRESS, 0, 640, 20);
  EXPECT_EQ(viewer.selected_body(), 0);
}

// In a fresh process (a death test re-runs this binary), where GLFW was never initialised.
TEST(ViewerDeathTest, ReportsAMissingDisplay) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        WorldSource source;
        render_test::ExitZeroIfItAsksForXvfb("viewer", [&] { Viewer viewer(&source); });
      },
      ::testing::ExitedWithCode(0), "no usable display");
}

}  // namespace
}  // namespace dexmpc
