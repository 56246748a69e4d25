// dexmpc calibrate latency LOG: the motion capture's delay behind the encoders.
// dexmpc calibrate kinematics: the arms' encoder offsets, cable ratios, fingertips and mountings
// from an exploration run on the simulated platform (docs/calibration.md).
// dexmpc calibrate dynamics: the arms' dynamic parameters from an excitation run.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>

#include "apps/dexmpc/commands.h"
#include "apps/dexmpc/interrupted.h"
#include "apps/dexmpc/plant_options.h"
#include "dexmpc/core/data_directory.h"
#include "dexmpc/robot/arm_chain.h"
#include "dexmpc/calibration/dynamics_fit.h"
#include "dexmpc/calibration/kinematic_calibration.h"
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

void AddDynamicsCommand(CLI::App* cmd) {
  struct Options {
    std::string task = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";
    std::string out = "out/dynamics.toml";
    RunOptions run;  // the simulated world's, and the kinematic calibration the run decodes with
    int periods = ExcitationSettings{}.fit_periods;
  };
  auto o = std::make_shared<Options>();
  auto* dynamics = cmd->add_subcommand(
      "dynamics", "Drive every arm along periodic trajectories and fit its dynamic parameters (docs/calibration.md)");
  dynamics->add_option("--task", o->task, "task file: its (calibrated) planning model's kinematics, in its world");
  dynamics->add_option("--out", o->out, "the dynamics file to write (TOML)");
  dynamics->add_option("--periods", o->periods, "excitation periods fitted (2 s each; a quarter as many held back)")
      ->check(CLI::Range(4, 1000));
  AddRunOptions(dynamics, {"world", "seed", "hidden_errors", "calibration"}, &o->run);
  dynamics->callback([o] {
    const Task task = LoadCalibratedTask(o->task, o->run.plant);
    const std::vector<ModelArm>& arms = task.platform.RequireArms("a dynamics calibration");
    const std::string kinematic_file = CalibrationFile(task, o->run.plant);
    const Calibration kinematic = kinematic_file.empty() ? Calibration{} : ReadCalibration(kinematic_file);
    ExcitationRunSettings run_settings;
    run_settings.phantom.seed = o->run.plant.seed;
    run_settings.phantom.random_hidden_errors = o->run.plant.hidden_errors == WorldHiddenErrors::kFromSeed;
    run_settings.excitation.fit_periods = o->periods;
    run_settings.excitation.validation_periods = std::max(2, o->periods / 4);
    run_settings.encoder_calibration =
        kinematic.kinematic ? EncoderCalibrations(*kinematic.kinematic, arms, kinematic.kinematic_path) : NominalCalibrations(arms);
    if (!kinematic.kinematic && run_settings.phantom.random_hidden_errors) {
      std::fprintf(stderr, "dexmpc: warning: no kinematic calibration: the run decodes the encoders nominally, "
                           "and the arms' hidden kinematic errors go into the fit\n");
    }
    const std::string world = o->run.plant.world.empty() ? task.world_path : o->run.plant.world;
    Stopwatch timer;
    const ExcitationRun run = RecordExcitationRun(task, world, run_settings);
    const double record_s = timer.ElapsedMs() / 1e3;
    timer.Restart();
    const std::vector<ArmDynamicsFit> fits = FitArmDynamics(task.model.get(), task.platform, run.log, run_settings.encoder_calibration);
    const double fit_s = timer.ElapsedMs() / 1e3;
    DynamicsCalibration c;
    c.model = o->task;
    c.period = run.log.period;
    if (kinematic.kinematic) {
      const std::filesystem::path out_dir = std::filesystem::absolute(o->out).parent_path();
      c.kinematic_calibration = std::filesystem::relative(std::filesystem::absolute(kinematic.kinematic_path), out_dir).string();
    }
    for (const ArmDynamicsFit& f : fits) {
      ArmDynamicsCalibration a;
      a.name = f.name;
      for (int k = 0; k < f.base.size(); ++k) {
        a.parameters.push_back(ArmDynamicsParameterName(f.base.kept[k]));
        a.definitions.push_back(f.base.Definition(k));
        a.value.push_back(f.value[k]);
        a.std.push_back(f.std[k]);
      }
      a.variance_explained = f.variance_explained;
      a.validation_rms = f.validation_rms;
      a.fit_rms = f.fit_rms;
      a.fit_samples = f.fit_samples;
      a.validation_samples = f.validation_samples;
      c.arms.push_back(std::move(a));
    }
    if (const std::filesystem::path dir = std::filesystem::path(o->out).parent_path(); !dir.empty()) {
      std::filesystem::create_directories(dir);
    }
    WriteDynamicsCalibration(o->out, c);
    std::printf("excitation %.0f s recorded in %.1f s, fitted in %.2f s\n", run.log.end_time, record_s, fit_s);
    std::printf("arm   variance explained on the held-back trajectory (yaw, thigh, shin)   torque error (mN m)\n");
    for (const ArmDynamicsCalibration& a : c.arms) {
      std::printf("%-5s %8.4f %8.4f %8.4f %30.2f %6.2f %6.2f\n", a.name.c_str(), a.variance_explained[0], a.variance_explained[1],
                  a.variance_explained[2], a.validation_rms[0] * 1e3, a.validation_rms[1] * 1e3, a.validation_rms[2] * 1e3);
    }
    std::printf("dynamics written to %s\n", o->out.c_str());
  });
}

}  // namespace

void AddCalibrateCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("calibrate",
                                 "Calibrate the platform: kinematics (exploration run), dynamics (excitation run) or latency (log)");
  cmd->require_subcommand(1);
  AddLatencyCommand(cmd);
  AddKinematicsCommand(cmd);
  AddDynamicsCommand(cmd);
}

}  // namespace dexmpc
