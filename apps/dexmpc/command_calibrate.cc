// dexmpc calibrate latency LOG: the motion capture's delay behind the encoders.
// dexmpc calibrate kinematics: the arms' encoder offsets, cable ratios, fingertips and mountings
// from an exploration run on the simulated platform (docs/calibration.md).
#include <cstdio>
#include <memory>
#include <numbers>

#include "apps/dexmpc/commands.h"
#include "apps/dexmpc/interrupted.h"
#include "apps/dexmpc/plant_options.h"
#include "dexmpc/core/data_directory.h"
#include "dexmpc/robot/arm_chain.h"
#include "dexmpc/calibration/kinematic_fit.h"
#include "dexmpc/core/timer.h"
#include "dexmpc/calibration/latency_calibration.h"
#include "dexmpc/experiments/calibration_run.h"
#include "dexmpc/processes/stop_signal.h"

namespace dexmpc {
namespace {

void AddLatencyCommand(CLI::App* cmd) {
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

void AddKinematicsCommand(CLI::App* cmd) {
  struct Options {
    std::string task = DataPath("models/phantom_lift/task.xml");
    std::string out = "out/calibration.toml";
    RunOptions run;  // the simulated world's: world, seed, hidden errors, motion capture
    double duration = ExplorationSettings{}.duration;
    double latency = -1;  // < 0: fitted
  };
  auto o = std::make_shared<Options>();
  auto* kinematics = cmd->add_subcommand(
      "kinematics", "Drive every arm through an exploration run and fit its kinematic errors (docs/calibration.md)");
  kinematics->add_option("--task", o->task, "task file: its planning model is calibrated, in its world");
  kinematics->add_option("--out", o->out, "the calibration file to write (TOML)");
  kinematics->add_option("--duration", o->duration, "length of the exploration run (s)")->check(CLI::Range(5.0, 600.0));
  kinematics->add_option("--assume-mocap-latency", o->latency,
                         "hold the motion capture's delay at this value (s; from `calibrate latency`) instead of fitting it")
      ->check(CLI::Range(0.0, 0.2));
  AddRunOptions(kinematics, {"world", "seed", "hidden_errors", "mocap_latency", "mocap_noise"}, &o->run);
  kinematics->callback([o] {
    StopSignal stop;  // from here Ctrl-C and SIGTERM end the exploration early
    const Task task = LoadTask(o->task);
    CalibrationRunSettings run_settings;
    run_settings.phantom.seed = o->run.plant.seed;
    run_settings.phantom.random_hidden_errors = o->run.plant.hidden_errors == WorldHiddenErrors::kFromSeed;
    run_settings.mocap.seed = o->run.plant.seed;
    run_settings.mocap.latency = o->run.plant.mocap_latency;
    run_settings.mocap.marker_noise = o->run.plant.mocap_noise;
    run_settings.exploration.duration = o->duration;
    run_settings.stop = [&stop] { return stop.requested(); };
    const std::string world = o->run.plant.world.empty() ? task.world_path : o->run.plant.world;
    Stopwatch timer;
    const CalibrationRun run = RecordCalibrationRun(task, world, run_settings);
    const double record_s = timer.ElapsedMs() / 1e3;
    if (run.interrupted) {
      throw Interrupted(stop.signal_number(), "calibrate kinematics: interrupted during the exploration; " + o->out +
                                                  " is not written");
    }
    KinematicFitSettings fit_settings;
    if (o->latency >= 0) {
      fit_settings.fit_latency = false;
      fit_settings.initial_latency = o->latency;
    }
    const std::vector<ArmCalibration> nominal = NominalCalibrations(task.platform.RequireArms("a kinematic calibration"));
    timer.Restart();
    const KinematicCalibration c = FitKinematics(task.model.get(), task.platform, run.log, nominal, fit_settings);
    const double fit_s = timer.ElapsedMs() / 1e3;
    WriteKinematicCalibration(o->out, c);
    std::printf("exploration %.0f s (%zu mocap frames) recorded in %.1f s, fitted in %.2f s (%d iterations); "
                "mocap latency %.2f ms (%s)\n",
                run.log.end_time - run.log.start_time, run.log.frames.size(), record_s, fit_s, c.iterations,
                c.mocap_latency * 1e3, c.latency_fitted ? "fitted" : "given");
    constexpr double kDeg = 180 / std::numbers::pi;
    std::printf("arm   fingertip error (validation, mm): before  after  kinematic   offsets (deg)       ratio scales\n");
    for (const ArmKinematicCalibration& a : c.arms) {
      std::printf("%-5s %40.2f %6.2f %10.2f   %6.2f %6.2f %6.2f   %.4f %.4f %.4f\n", a.name.c_str(),
                  a.nominal_validation_rms * 1e3, a.validation_rms * 1e3, a.validation_kinematic_rms * 1e3,
                  a.encoder_offset[0] * kDeg, a.encoder_offset[1] * kDeg, a.encoder_offset[2] * kDeg, a.ratio_scale[0],
                  a.ratio_scale[1], a.ratio_scale[2]);
      for (const std::string& w : a.warnings) std::printf("  warning: %s\n", w.c_str());
    }
    std::printf("arm   gravity beyond the model (g mm): thigh along, across; shin along, across\n");
    for (const ArmKinematicCalibration& a : c.arms) {
      const ArmGravityMoments& g = a.gravity_moment;
      std::printf("%-5s %8.0f %8.0f %8.0f %8.0f\n", a.name.c_str(), g[0] * 1e6, g[1] * 1e6, g[2] * 1e6, g[3] * 1e6);
    }
    std::printf("calibration written to %s\n", o->out.c_str());
  });
}

}  // namespace

void AddCalibrateCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("calibrate", "Calibrate the platform: kinematics (exploration run) or latency (log)");
  cmd->require_subcommand(1);
  AddLatencyCommand(cmd);
  AddKinematicsCommand(cmd);
}

}  // namespace dexmpc
