// The distributed system's processes (docs/distributed.md): dexmpc world | robotd | mocapd | hub |
// control, each one process of the paper's set, and dexmpc launch, which runs them all.
#include <sys/resource.h>
#include <unistd.h>

#include <climits>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>

#include "apps/dexmpc/commands.h"
#include "apps/dexmpc/loop_options.h"
#include "apps/dexmpc/plant_options.h"
#include "apps/dexmpc/report_runner.h"
#include "dexmpc/core/data_directory.h"
#include "dexmpc/core/error.h"
#include "dexmpc/experiments/scenario.h"
#include "dexmpc/processes/driver_process.h"
#include "dexmpc/processes/hub_process.h"
#include "dexmpc/processes/launcher.h"
#include "dexmpc/processes/mocap_process.h"
#include "dexmpc/processes/network_plant.h"
#include "dexmpc/processes/process_clock.h"
#include "dexmpc/processes/process_report.h"
#include "dexmpc/processes/scheduling.h"
#include "dexmpc/processes/world_process.h"

namespace dexmpc {
namespace {

// What every process command takes: the config, the task, the world's and the controller's
// options (the same in every process of a set: launch passes them on), a report and a bound.
struct ProcessOptions {
  std::string config;
  std::string task = DataPath("models/phantom_lift/task.xml");
  std::string report;
  double duration = INFINITY;
  int rt_priority = 0;
  RunOptions run;  // the world's and the controller's; the control process's planner's
};

// What every process of a set and `launch` share.
void AddSetOptions(CLI::App* cmd, ProcessOptions* o) {
  cmd->add_option("--config", o->config, "the processes' config file (docs/distributed.md; default: loopback)");
  cmd->add_option("--task", o->task, "task file");
  AddRunOptions(cmd, kWorldOptions | kControllerOptions, &o->run);
}

void AddProcessOptions(CLI::App* cmd, ProcessOptions* o) {
  AddSetOptions(cmd, o);
  cmd->add_option("--report", o->report, "write the process's report (JSON) here when it ends");
  cmd->add_option("--duration", o->duration, "end after this many seconds")->check(CLI::PositiveNumber);
}

// The loop processes (not the control: its planner would take the cores from them).
void AddPriorityOption(CLI::App* cmd, ProcessOptions* o) {
  cmd->add_option("--rt-priority", o->rt_priority,
                  "run the loop under SCHED_FIFO at this priority (1-99; needs the privilege; 0: normal)")
      ->check(CLI::Range(0, 99));
}

ProcessConfig Config(const ProcessOptions& o) { return o.config.empty() ? ProcessConfig{} : ReadProcessConfig(o.config); }

std::string WorldPath(const Task& task, const PlantOptions& o) { return o.world.empty() ? task.world_path : o.world; }

// A process's exit status becomes the program's.
void Exit(int status) {
  if (status != 0) throw CLI::RuntimeError(status);
}

std::vector<int> ParseArms(const std::string& text) {
  std::vector<int> arms;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    try {
      size_t used = 0;
      const int arm = std::stoi(item, &used);
      if (used != item.size() || arm < 0) throw std::invalid_argument(item);
      arms.push_back(arm);
    } catch (const std::exception&) {
      throw InputError("", "--arms", "must be a list of arm numbers, e.g. 0,1 (got \"" + text + "\")");
    }
  }
  return arms;
}

// Registers one of the loop processes (world, robotd, mocapd, hub): the set's options, a report,
// a bound and a priority. Its callback runs `run` under that priority with a stop signal, and
// run's exit status becomes the program's.
CLI::App* AddLoopProcess(CLI::App& app, const std::string& name, const std::string& help,
                         std::function<int(const ProcessOptions&, StopSignal*)> run) {
  auto o = std::make_shared<ProcessOptions>();
  auto* cmd = app.add_subcommand(name, help);
  AddProcessOptions(cmd, o.get());
  AddPriorityOption(cmd, o.get());
  cmd->callback([o, name, run] {
    StopSignal stop;
    UseRealTimePriority(o->rt_priority, name.c_str());
    Exit(run(*o, &stop));
  });
  return cmd;
}

// What every process's settings take from its options.
template <typename Settings>
Settings ProcessSettings(const ProcessOptions& o) {
  Settings s;
  s.config = Config(o);
  s.duration = o.duration;
  s.report = o.report;
  return s;
}

void AddWorldProcess(CLI::App& app) {
  AddLoopProcess(app, "world", "The simulated world in real time: the arms and the cameras of the set",
                 [](const ProcessOptions& o, StopSignal* stop) {
                   const Task task = LoadCalibratedTask(o.task, o.run.plant);
                   const RobotPlantSettings robot = MakeRobotPlantSettings(task, o.run.plant);
                   auto s = ProcessSettings<WorldProcessSettings>(o);
                   s.world_path = WorldPath(task, o.run.plant);
                   s.variation = robot.world;
                   s.sphere_cylinder = robot.sphere_cylinder;
                   s.phantom = robot.phantom;
                   s.mocap = robot.mocap;
                   return RunWorldProcess(s, stop);
                 });
}

void AddDriverProcess(CLI::App& app) {
  auto arms = std::make_shared<std::string>();
  CLI::App* cmd = AddLoopProcess(
      app, "robotd", "A robot driver: up to two arms' PD loops, safety and encoder stream",
      [arms](const ProcessOptions& o, StopSignal* stop) {
        const Task task = LoadCalibratedTask(o.task, o.run.plant);
        const RobotPlantSettings robot = MakeRobotPlantSettings(task, o.run.plant);
        auto s = ProcessSettings<DriverProcessSettings>(o);
        CheckArms(s.config, task.platform.num_arms());
        const std::vector<int> mine = ParseArms(*arms);
        s.driver = -1;
        for (int d = 0; d < s.config.num_drivers(); ++d) {
          if (s.config.robotd_arms[d] == mine) s.driver = d;
        }
        if (s.driver < 0) {
          throw InputError(s.config.path.empty() ? "(default config)" : s.config.path, "robotd.arms",
                           "no driver drives arms " + *arms);
        }
        const std::vector<ModelArm>& planning_arms = task.platform.RequireArms("robotd");
        for (int arm : mine) s.pd.push_back(PlantPdSettings(robot, planning_arms.at(arm)));
        s.servo = robot.servo;
        return RunDriverProcess(s, stop);
      });
  cmd->add_option("--arms", *arms, "the arms it drives, as in the config's robotd.arms (e.g. 0,1)")->required();
}

void AddMocapProcess(CLI::App& app) {
  AddLoopProcess(app, "mocapd", "The motion capture: the cameras' frames to the hub",
                 [](const ProcessOptions& o, StopSignal* stop) {
                   return RunMocapProcess(ProcessSettings<MocapProcessSettings>(o), stop);
                 });
}

void AddHubProcess(CLI::App& app) {
  AddLoopProcess(app, "hub", "The estimation hub: encoders and mocap in, the state to the controller",
                 [](const ProcessOptions& o, StopSignal* stop) {
                   const Task task = LoadCalibratedTask(o.task, o.run.plant);
                   const RobotPlantSettings robot = MakeRobotPlantSettings(task, o.run.plant);
                   auto s = ProcessSettings<HubProcessSettings>(o);
                   s.estimator = PlantEstimatorSettings(robot);
                   return RunHubProcess(task, s, stop);
                 });
}

void AddControlProcess(CLI::App& app) {
  struct Options {
    ProcessOptions process;
    std::string experiment, log, started_file;
    bool world_access = true;
    int nice = 0;
  };
  auto o = std::make_shared<Options>();
  o->process.run.loop.threads = 1;
  auto* cmd = app.add_subcommand("control", "The controller: the agent and planner, plans to the drivers");
  cmd->add_option("task", o->process.task, "task file (or --task)");
  cmd->add_option("--experiment", o->experiment,
                  "run this experiment's script and figures (default: none: the task alone for --duration, 60 s "
                  "unless given): a built-in name or an experiment file");
  cmd->add_option("--log", o->log, "log directory (default: none)");
  cmd->add_option("--started-file", o->started_file, "write the host clock's time of the run's start here");
  cmd->add_flag("!--no-world-access", o->world_access,
                "no simulated world to read the truth from and script events in (real hardware)");
  AddRunOptions(cmd, kPlannerOptions, &o->process.run);
  cmd->add_option("--nice", o->nice, "lower the process's scheduling priority by this (0-19): the drivers' loops on "
                                     "the same host come first")
      ->check(CLI::Range(0, 19));
  AddProcessOptions(cmd, &o->process);
  cmd->callback([o] {
    StopSignal stop;
    if (o->nice > 0 && setpriority(PRIO_PROCESS, 0, o->nice) != 0) std::perror("control: setpriority");
    const ProcessOptions& p = o->process;
    const ProcessConfig config = Config(p);
    const Task task = LoadCalibratedTask(p.task, p.run.plant);
    std::unique_ptr<Scenario> scenario = o->experiment.empty() ? nullptr : MakeScenario(o->experiment);
    const double duration = scenario ? scenario->duration() : (std::isfinite(p.duration) ? p.duration : 60.0);
    LoopOptions loop_options = p.run.loop;
    loop_options.mode = AgentMode::kRealTime;
    LoopAgent agent = MakeLoopAgent(task, loop_options);
    const RobotPlantSettings robot = MakeRobotPlantSettings(task, p.run.plant);
    NetworkPlantSettings ns;
    ns.config = config;
    if (o->world_access) {
      RemoteWorldSettings world;  // its peers and receive rules come from the config (NetworkPlant)
      world.world_path = WorldPath(task, p.run.plant);
      world.variation = robot.world;
      world.phantom = robot.phantom;
      ns.world = world;
    }
    NetworkPlant plant(task, ns);
    std::printf("control: %s on %s, waiting for the hub's state\n", task.path.c_str(), config.control.ToString().c_str());
    std::fflush(stdout);
    if (!plant.Connect(config.startup_timeout, &stop)) {
      if (stop.requested()) Exit(130);
      throw std::runtime_error("control: no state from the hub (" + config.hub.ToString() + ") within " +
                               std::to_string(static_cast<int>(config.startup_timeout)) + " s");
    }
    if (!o->started_file.empty()) {
      std::ofstream(o->started_file) << std::to_string(MonotonicNow()) << "\n";
    }
    std::printf("control: the state is here; the run starts\n");
    std::fflush(stdout);
    ClosedLoopSettings settings;
    settings.duration = duration;
    settings.log_dir = o->log;
    ClosedLoop loop(task, &plant, agent.agent.get(), settings);
    loop.Begin();
    while (!loop.done() && !stop.requested()) {
      loop.Step([&](double t, ClosedLoop& l) {
        if (scenario) scenario->Script(t, l);
      });
      agent.agent->Hold(!plant.state_fresh());
    }
    loop.End();
    nlohmann::json report = plant.Report();
    report["process"] = "control";
    report["cpu_s"] = CpuSeconds();
    report["planner_updates_per_second"] = loop.real_time_report().updates_per_second;
    report["max_lag_ms"] = loop.real_time_report().max_lag_ms;
    if (scenario && loop.log()) {
      const ScenarioResult result = scenario->Summarize(loop);
      loop.log()->WriteSummary(result.figures.dump(2));
      std::printf("%s\n", result.text().c_str());
    }
    if (loop.log()) loop.log()->Close();
    WriteProcessReport(p.report, report);
    PrintRealTimeReport(loop.real_time_report(), loop_options);
    if (stop.requested()) Exit(130);
  });
}

void AddLaunch(CLI::App& app) {
  struct Options {
    std::string experiment, log;
    ProcessOptions process;
    double kill_control_at = NAN, restart_after = NAN;
    bool no_report = false;
    int nice = 10;
    int rt_priority = 20;
  };
  auto o = std::make_shared<Options>();
  o->process.run.loop.threads = 1;  // the control process's
  auto* cmd = app.add_subcommand("launch", "Run an experiment on the distributed system: every process on this host");
  cmd->add_option("experiment", o->experiment, "a built-in experiment (" + ScenarioNameList() + ") or an experiment file")
      ->required();
  cmd->add_option("--log", o->log, "log directory (default out/launch-EXPERIMENT)");
  AddRunOptions(cmd, kPlannerOptions, &o->process.run);  // the control process's
  cmd->add_option("--kill-control-at", o->kill_control_at, "kill the control process this long into its run (s)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--restart-control-after", o->restart_after, "and start a new one this long after (s)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--control-nice", o->nice, "the control process's --nice (0: as the others)")->check(CLI::Range(0, 19));
  cmd->add_option("--rt-priority", o->rt_priority,
                  "the world's, drivers', mocap's and hub's --rt-priority (SCHED_FIFO; 0: normal priority)")
      ->check(CLI::Range(0, 99));
  cmd->add_flag("--no-report", o->no_report, "skip the plots");
  AddSetOptions(cmd, &o->process);
  cmd->callback([o, cmd] {
    StopSignal stop;
    LaunchSettings s;
    char exe[PATH_MAX];
    const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0) throw std::runtime_error("launch: cannot find its own executable");
    s.program.assign(exe, static_cast<size_t>(n));
    s.experiment = o->experiment;
    const std::unique_ptr<Scenario> scenario = MakeScenario(o->experiment);
    s.duration = scenario->duration();
    // the experiment's task and world, as `dexmpc experiment` runs it, unless the command names others
    const ExperimentSetup setup = scenario->setup();
    if (cmd->get_option("--task")->count() == 0 && !setup.task.empty()) o->process.task = setup.task;
    if (cmd->get_option("--world")->count() == 0 && !setup.world.empty()) o->process.run.plant.world = setup.world;
    s.config_path = o->process.config;
    s.config = Config(o->process);
    // a bad task or calibration fails here, not in six processes; and the warning of hidden
    // errors without a calibration is said here too
    const Task task = LoadCalibratedTask(o->process.task, o->process.run.plant);
    MakeRobotPlantSettings(task, o->process.run.plant);
    CheckArms(s.config, task.platform.num_arms());
    s.task_path = o->process.task;
    s.run = o->process.run;
    s.control_nice = o->nice;
    s.rt_priority = o->rt_priority;
    s.log_dir = o->log.empty() ? "out/launch-" + o->experiment : o->log;
    if (std::isfinite(o->kill_control_at)) s.control_kill = ControlKill{o->kill_control_at, o->restart_after};
    nlohmann::json summary;
    const int status = Launch(s, &stop, &summary);
    std::printf("%s\n", summary.dump().c_str());
    std::printf("launch: %s: %s; log in %s\n", o->experiment.c_str(),
                summary.value("passed", false) ? "targets met" : "targets NOT met", s.log_dir.c_str());
    if (status == 0 && !o->no_report && !std::isfinite(o->kill_control_at) && RunReport(s.log_dir) != 0) {
      throw std::runtime_error("the report failed for " + s.log_dir);
    }
    Exit(status);
  });
}

}  // namespace

void AddProcessCommands(CLI::App& app) {
  AddWorldProcess(app);
  AddDriverProcess(app);
  AddMocapProcess(app);
  AddHubProcess(app);
  AddControlProcess(app);
  AddLaunch(app);
}

}  // namespace dexmpc
