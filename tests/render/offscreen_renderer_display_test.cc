// Offscreen rendering of the lift world (needs a display: run under xvfb-run).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "dexmpc/core/model.h"
#include "dexmpc/planners/policy.h"
#include "dexmpc/render/offscreen_renderer.h"
#include "dexmpc/render/plan_trace.h"
#include "dexmpc/render/render_error.h"
#include "dexmpc/render/video_writer.h"
#include "render_test_util.h"

namespace dexmpc {
namespace {

using render_test::CountOrange;
using render_test::DisplayTest;

class OffscreenRendererTest : public DisplayTest {
 protected:
  void SetUp() override {
    DisplayTest::SetUp();
    model_ = LoadModel(render_test::kWorld);
    data_ = MakeData(model_.get());
    mj_resetDataKeyframe(model_.get(), data_.get(), 0);
    mj_forward(model_.get(), data_.get());
  }
  ModelPtr model_;
  DataPtr data_;
};

bool AllOneColour(const std::vector<unsigned char>& rgb) {
  for (size_t i = 3; i < rgb.size(); i += 3) {
    if (rgb[i] != rgb[0] || rgb[i + 1] != rgb[1] || rgb[i + 2] != rgb[2]) return false;
  }
  return true;
}

TEST_F(OffscreenRendererTest, FramesTheObjectAtTheImageCentre) {
  OffscreenRenderer renderer(model_.get());  // defaults: 1280x720, the lift's framing
  const std::vector<unsigned char>& rgb = renderer.Render(data_.get());
  ASSERT_EQ(renderer.width(), 1280);
  ASSERT_EQ(renderer.height(), 720);
  ASSERT_EQ(rgb.size(), 1280u * 720 * 3);
  EXPECT_FALSE(AllOneColour(rgb));

  const render_test::OrangeStats orange = CountOrange(rgb.data(), 1280, 720);
  // the cylinder (7 cm wide, 12 cm tall at ~1 m) covers several thousand pixels
  EXPECT_GT(orange.count, 3000);
  EXPECT_NEAR(orange.mean_x, 640, 0.1 * 1280) << "the object is not centred horizontally";
  EXPECT_NEAR(orange.mean_y, 360, 0.15 * 720) << "the object is not centred vertically";
  // and top row first: the floor (light grey) is at the bottom, not the background
  const unsigned char* bottom = rgb.data() + 3 * (719 * 1280 + 640);
  EXPECT_GT(bottom[0] + bottom[1] + bottom[2], 3 * 120) << "the image looks upside down";
}

TEST_F(OffscreenRendererTest, FollowsTheStateAndTheCamera) {
  OffscreenSettings settings;
  settings.width = 320;
  settings.height = 240;
  OffscreenRenderer renderer(model_.get(), settings);
  const int centre = CountOrange(renderer.Render(data_.get()).data(), 320, 240).count;
  ASSERT_GT(centre, 0);
  // the object moved out of view: no orange left
  data_->qpos[model_->jnt_qposadr[mj_name2id(model_.get(), mjOBJ_JOINT, "object")]] = 5.0;
  mj_forward(model_.get(), data_.get());
  EXPECT_EQ(CountOrange(renderer.Render(data_.get()).data(), 320, 240).count, 0);
  // back, but the camera looks elsewhere
  mj_resetDataKeyframe(model_.get(), data_.get(), 0);
  mj_forward(model_.get(), data_.get());
  renderer.camera()->lookat[0] = 3.0;
  EXPECT_EQ(CountOrange(renderer.Render(data_.get()).data(), 320, 240).count, 0);
}

TEST_F(OffscreenRendererTest, RaisesTheOffscreenBufferForLargerFrames) {
  OffscreenSettings settings;
  settings.width = 1920;  // the model's offwidth x offheight is 1280x720
  settings.height = 1080;
  OffscreenRenderer renderer(model_.get(), settings);
  const std::vector<unsigned char>& rgb = renderer.Render(data_.get());
  ASSERT_EQ(rgb.size(), 1920u * 1080 * 3);
  EXPECT_GT(CountOrange(rgb.data(), 1920, 1080).count, 3000 * 2);
  EXPECT_EQ(model_->vis.global.offwidth, 1280) << "the caller's model was changed";
}

TEST_F(OffscreenRendererTest, RejectsBadSizes) {
  OffscreenSettings settings;
  settings.width = 0;
  EXPECT_THROW(OffscreenRenderer(model_.get(), settings), RenderError);
  settings.width = 100000;  // beyond any GL implementation's renderbuffer size
  settings.height = 100000;
  try {
    OffscreenRenderer renderer(model_.get(), settings);
    FAIL() << "a 100000x100000 buffer was accepted";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("larger than this OpenGL allows"), std::string::npos)
        << e.what();
  } catch (const std::exception& e) {
    FAIL() << "not a RenderError: " << e.what();
  }
}

TEST_F(OffscreenRendererTest, DrawsThePlanTrace) {
  const ModelPtr planning = LoadModel(render_test::kTask);
  const int nx = planning->nq + planning->nv + planning->na;
  const int horizon = 30;
  std::vector<double> states((horizon + 1) * nx, 0.0);
  for (int k = 0; k <= horizon; ++k) {
    double* x = states.data() + k * nx;
    for (int i = 0; i < planning->nq; ++i) x[i] = planning->key_qpos[i];
    x[12] += 0.004 * k;  // the object moves 12 cm sideways and 6 cm up: out of its own body
    x[14] += 0.002 * k;
  }
  Policy policy;
  policy.Allocate(planning.get(), horizon);
  const std::vector<double> controls(horizon * planning->nu, 0.0);
  policy.Set(0, 0.01, states.data(), controls.data(), nullptr, 0, 1);
  PlanTraceSettings trace_settings;
  trace_settings.sphere_radius = 0.008;
  PlanTrace trace(planning.get(), Platform(planning.get(), render_test::kTask), trace_settings);
  trace.Update(policy);

  OffscreenSettings settings;
  settings.width = 640;
  settings.height = 360;
  OffscreenRenderer renderer(model_.get(), settings);
  renderer.UpdateScene(data_.get());
  const int before = renderer.scene()->ngeom;
  const std::vector<unsigned char> plain = renderer.RenderScene();
  renderer.UpdateScene(data_.get());
  EXPECT_EQ(trace.AddTo(renderer.scene()), trace.GeomCount());
  EXPECT_EQ(renderer.scene()->ngeom, before + trace.GeomCount());
  const std::vector<unsigned char>& traced = renderer.RenderScene();
  int changed = 0;
  for (size_t i = 0; i < plain.size(); i += 3) changed += plain[i] != traced[i];
  EXPECT_GT(changed, 500) << "the trace is not visible";
  // Render(d, &trace) is the same as UpdateScene + AddTo + RenderScene
  EXPECT_EQ(renderer.Render(data_.get(), &trace), traced);
}

TEST_F(OffscreenRendererTest, RecordsATwoSecondVideo) {
  const std::string path = render_test::TempPath("lift.mp4");
  OffscreenSettings settings;
  settings.width = 640;
  settings.height = 360;
  settings.samples = 0;  // fast settings: the test is about the video, not the looks
  settings.shadow_size = 0;
  OffscreenRenderer renderer(model_.get(), settings);
  VideoSettings video;
  video.width = 640;
  video.height = 360;
  video.fps = 30;
  VideoWriter writer(path, video);
  // 2 s of the world (zero controls), a frame every 1/30 s of simulated time
  for (int frame = 0; frame < 60; ++frame) {
    char stamp[32];
    std::snprintf(stamp, sizeof(stamp), "t = %.3f s", data_->time);
    writer.Write(renderer.Render(data_.get(), nullptr, stamp));
    while (data_->time < (frame + 1) / 30.0 - 0.5 * model_->opt.timestep) {
      mj_step(model_.get(), data_.get());
    }
  }
  writer.Close();
  EXPECT_EQ(writer.frames(), 60);
  EXPECT_NEAR(data_->time, 2.0, 1e-3);
  const render_test::VideoInfo info = render_test::Probe(path);
  EXPECT_EQ(info.frames, 60);
  EXPECT_EQ(info.width, 640);
  EXPECT_EQ(info.height, 360);
  std::filesystem::remove(path);
}

// In a fresh process (a death test re-runs this binary), where GLFW was never initialised.
TEST(OffscreenRendererDeathTest, ReportsAMissingDisplay) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        const ModelPtr model = LoadModel(render_test::kWorld);
        render_test::ExitZeroIfItAsksForXvfb("renderer", [&] { OffscreenRenderer renderer(model.get()); });
      },
      ::testing::ExitedWithCode(0), "no usable display");
}

}  // namespace
}  // namespace dexmpc
