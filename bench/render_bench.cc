// Off-screen rendering of the lift world at 1280x720 (the model's shadows, 4x MSAA): update,
// render and read back, per frame. Needs a display: xvfb-run -a build/release/render_bench
#include <benchmark/benchmark.h>

#include "dexmpc/core/model.h"
#include "dexmpc/render/offscreen_renderer.h"

namespace dexmpc {
namespace {

void BM_OffscreenFrame1280x720(benchmark::State& state) {
  ModelPtr model = LoadModel(std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/world.xml");
  DataPtr data = MakeData(model.get());
  mj_resetDataKeyframe(model.get(), data.get(), 0);
  mj_forward(model.get(), data.get());
  OffscreenRenderer renderer(model.get());
  renderer.Render(data.get());  // warm up
  for (auto _ : state) {
    mj_step(model.get(), data.get());
    benchmark::DoNotOptimize(renderer.Render(data.get()).data());
  }
}
BENCHMARK(BM_OffscreenFrame1280x720)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

}  // namespace
}  // namespace dexmpc

BENCHMARK_MAIN();
