// dexmpc calibrate latency LOG: the motion capture's delay behind the encoders.
#include <cstdio>
#include <memory>

#include "apps/dexmpc/commands.h"
#include "dexmpc/estimation/latency_calibration.h"

namespace dexmpc {

void AddCalibrateCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("calibrate", "Calibrate from recorded logs");
  cmd->require_subcommand(1);
  auto log = std::make_shared<std::string>();
  auto* latency = cmd->add_subcommand(
      "latency", "Cross-correlate mocap against encoder-derived fingertip motion (log from run --latency-log)");
  latency->add_option("log", *log, "latency log (CSV)")->required();
  latency->callback([log] {
    const LatencyLog data = ReadLatencyLog(*log);
    const LatencyCalibration c = CalibrateLatency(data);
    if (!c.estimate.ok()) {
      throw std::runtime_error(*log + ": no latency found: " + std::string(LatencyStatusName(c.estimate.status)));
    }
    std::printf("mocap latency %.2f ms (peak correlation %.3f, %d of %d frames matched)\n", c.estimate.delay * 1e3,
                c.estimate.peak_correlation, c.num_matched, c.num_frames);
  });
}

}  // namespace dexmpc
