#include "dexmpc/processes/launcher.h"

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include "dexmpc/core/checked_file.h"
#include "dexmpc/processes/child_process.h"
#include "dexmpc/processes/process_clock.h"

namespace dexmpc {
namespace {

namespace fs = std::filesystem;

constexpr double kGrace = 3.0;  // s a process has to stop after SIGTERM

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return nullptr;
  }
}

std::string Join(const std::vector<int>& arms) {
  std::string s;
  for (int a : arms) s += (s.empty() ? "" : ",") + std::to_string(a);
  return s;
}

// The run a killed control process had started, and what the drivers did after it died.
nlohmann::json KillFigures(const std::vector<nlohmann::json>& drivers, double kill_time) {
  nlohmann::json out = {{"killed_at_s", kill_time}};
  double worst = -1;
  bool all = true;
  for (const nlohmann::json& d : drivers) {
    double first = NAN;
    if (d.is_object() && d.contains("damping_onsets_s")) {
      for (double t : d["damping_onsets_s"]) {
        if (t >= kill_time) {
          first = t;
          break;
        }
      }
    }
    if (std::isnan(first)) {
      all = false;
    } else {
      worst = std::max(worst, first - kill_time);
    }
  }
  out["every_driver_damped"] = all;
  out["damped_within_ms"] = all ? nlohmann::json(1e3 * worst) : nlohmann::json(nullptr);
  return out;
}

// The set's command lines: every process gets the task, the config and the forwarded run options;
// the control process its planner's options, its niceness and its experiment, the others their
// scheduling; each writes its report into the processes' directory.
class ProcessSet {
 public:
  ProcessSet(const LaunchSettings& s, const fs::path& dir) : s_(s), dir_(dir) {}

  // Starts a process: `head` is its subcommand and its own options.
  std::unique_ptr<ChildProcess> Start(const std::string& name, std::vector<std::string> head) const {
    const bool control = head.front() == "control";
    if (control) {
      head.insert(head.end(), {"--nice", std::to_string(s_.control_nice)});
    } else {
      head.insert(head.end(), {"--rt-priority", std::to_string(s_.rt_priority)});
    }
    head.insert(head.begin(), s_.program);
    head.insert(head.end(), {"--task", s_.task_path});
    if (!s_.config_path.empty()) head.insert(head.end(), {"--config", s_.config_path});
    const std::vector<std::string> forwarded = ForwardedRunArguments(s_, control);
    head.insert(head.end(), forwarded.begin(), forwarded.end());
    head.insert(head.end(), {"--report", (dir_ / (name + ".json")).string()});
    return std::make_unique<ChildProcess>(name, head, (dir_ / (name + ".log")).string());
  }

  // The control process running the experiment, its log in log_dir. The restart test reads its
  // run's start from name.started.
  std::unique_ptr<ChildProcess> StartControl(const std::string& name, const fs::path& log_dir) const {
    std::vector<std::string> head = {"control", "--experiment", s_.experiment, "--log", log_dir.string()};
    if (s_.control_kill) head.insert(head.end(), {"--started-file", (dir_ / (name + ".started")).string()});
    return Start(name, head);
  }

  // The world, the drivers, the mocap and the hub.
  std::vector<std::unique_ptr<ChildProcess>> StartServices() const {
    std::vector<std::unique_ptr<ChildProcess>> services;
    services.push_back(Start("world", {"world"}));
    for (int d = 0; d < s_.config.num_drivers(); ++d) {
      services.push_back(Start(DriverName(d), {"robotd", "--arms", Join(s_.config.robotd_arms[d])}));
    }
    services.push_back(Start("mocapd", {"mocapd"}));
    services.push_back(Start("hub", {"hub"}));
    return services;
  }

  static std::string DriverName(int d) { return "robotd" + std::to_string(d); }

 private:
  const LaunchSettings& s_;
  fs::path dir_;
};

// The restart test (LaunchSettings::control_kill) during the wait: kills the control process
// when due, starts a new one when due, and says how the control's end is to be read.
class ControlKillTest {
 public:
  ControlKillTest(const ControlKill& kill, const fs::path& started_file)
      : kill_(kill), started_file_(started_file), restart_(std::isfinite(kill.restart_after)) {}

  // The time the test adds to the wait's bound, given the bound of one run.
  double ExtraTime(double run_bound) const { return restart_ ? run_bound + kill_.at + kill_.restart_after : 0; }

  // Called on every poll of the wait.
  void Poll(const ProcessSet& set, const fs::path& log, std::unique_ptr<ChildProcess>* control) {
    if (!killed_) {
      std::ifstream started(started_file_);
      double t0;
      if (started >> t0 && MonotonicNow() >= t0 + kill_.at) {
        (*control)->Signal(SIGKILL);
        kill_time_ = MonotonicNow();
        killed_ = true;
        (*control)->Wait(1.0);
        std::printf("launch: killed the control process at %.2f s of its run\n", kill_time_ - t0);
        std::fflush(stdout);
      }
    }
    if (killed_ && restart_ && !restarted_ && MonotonicNow() >= kill_time_ + kill_.restart_after) {
      *control = set.StartControl("control-restart", log / "restart");
      restarted_ = true;
      std::printf("launch: started a new control process\n");
      std::fflush(stdout);
    }
  }

  // The control process is down by the test's doing and a new one is yet to start.
  bool AwaitsRestart() const { return killed_ && restart_ && !restarted_; }
  // The control process was killed for good: its exit status is the test's, not a failure.
  bool KilledForGood() const { return killed_ && !restart_; }
  // After a kill for good, the run's aftermath: the drivers damp, the world stays finite.
  void WaitForAftermath() const {
    if (KilledForGood()) SleepUntil(std::max(MonotonicNow(), kill_time_ + 1.0));
  }
  bool restarted() const { return restarted_; }

  // Adds the kill's figures (what the drivers did after it) to the summary.
  void Summarize(const std::vector<nlohmann::json>& drivers, nlohmann::json* summary) const {
    if (killed_) (*summary)["control_killed"] = KillFigures(drivers, kill_time_);
  }

 private:
  ControlKill kill_;
  fs::path started_file_;
  bool restart_;
  double kill_time_ = NAN;
  bool killed_ = false, restarted_ = false;
};

struct WaitResult {
  int status = 0;       // 0: the experiment ran to its end; 1: a failure; 130: stopped by a signal
  std::string failure;  // "" or what went wrong
};

// Waits for the control process to end (bounded by deadline), watching every other process.
WaitResult WaitForRun(const ProcessSet& set, const fs::path& log, double deadline, StopSignal* stop,
                      const std::vector<std::unique_ptr<ChildProcess>>& services,
                      std::unique_ptr<ChildProcess>* control, ControlKillTest* test) {
  while (true) {
    if (stop->requested()) return {130, "stopped by a signal"};
    if (MonotonicNow() > deadline) return {1, "the experiment did not end in time"};
    for (const auto& p : services) {
      if (!p->Running()) {
        return {1, p->name() + " exited (status " + std::to_string(p->status()) + ") during the run; its log:\n" +
                       TailOf(p->log_path(), 8)};
      }
    }
    if (test) test->Poll(set, log, control);
    ChildProcess& c = **control;
    if (!c.Running() && !(test && test->AwaitsRestart())) {
      WaitResult result;
      if (c.status() != 0 && !(test && test->KilledForGood())) {
        result = {1, c.name() + " exited (status " + std::to_string(c.status()) + "); its log:\n" +
                         TailOf(c.log_path(), 8)};
      }
      if (test) test->WaitForAftermath();
      return result;
    }
    SleepUntil(MonotonicNow() + 0.01);
  }
}

// The experiment's summary (the control process's run's) with every process's report.
nlohmann::json Summarize(const LaunchSettings& s, const fs::path& log, const fs::path& dir,
                         const WaitResult& result, const ControlKillTest* test) {
  const bool restarted = test && test->restarted();
  nlohmann::json out = ReadJson(((restarted ? log / "restart" : log) / "summary.json").string());
  if (!out.is_object()) out = nlohmann::json::object({{"experiment", s.experiment}, {"passed", false}});
  nlohmann::json processes = nlohmann::json::object();
  std::vector<nlohmann::json> drivers;
  std::vector<std::string> names = {"world", "mocapd", "hub", "control"};
  for (int d = 0; d < s.config.num_drivers(); ++d) names.push_back(ProcessSet::DriverName(d));
  if (restarted) names.push_back("control-restart");
  for (const std::string& name : names) {
    processes[name] = ReadJson((dir / (name + ".json")).string());
    if (name.rfind("robotd", 0) == 0) drivers.push_back(processes[name]);
  }
  out["processes"] = processes;
  out["plant"] = "launch";
  if (test) test->Summarize(drivers, &out);
  if (!result.failure.empty()) out["failure"] = result.failure;
  return out;
}

}  // namespace

std::vector<std::string> ForwardedRunArguments(const LaunchSettings& s, bool control) {
  return RunOptionArguments(s.run, kWorldOptions | kControllerOptions | (control ? kPlannerOptions : 0u));
}

int Launch(const LaunchSettings& s, StopSignal* stop, nlohmann::json* summary) {
  const fs::path log(s.log_dir), dir = log / "processes";
  fs::create_directories(dir);
  for (const auto& entry : fs::directory_iterator(dir)) fs::remove(entry.path());  // a previous run's
  const ProcessSet set(s, dir);
  std::optional<ControlKillTest> test;
  if (s.control_kill) test.emplace(*s.control_kill, dir / "control.started");

  const std::vector<std::unique_ptr<ChildProcess>> services = set.StartServices();
  std::unique_ptr<ChildProcess> control = set.StartControl("control", log);
  std::printf("launch: %s: world, %d drivers, mocapd, hub and control started; logs in %s\n", s.experiment.c_str(),
              s.config.num_drivers(), dir.c_str());
  std::fflush(stdout);

  const double run_bound = s.config.startup_timeout + s.duration + 10;
  const double deadline = MonotonicNow() + run_bound + (test ? test->ExtraTime(run_bound) : 0);
  const WaitResult result = WaitForRun(set, log, deadline, stop, services, &control, test ? &*test : nullptr);
  if (control->Running()) control->Stop(kGrace);
  for (const auto& p : services) p->Stop(kGrace);
  if (!result.failure.empty()) std::fprintf(stderr, "launch: %s\n", result.failure.c_str());

  *summary = Summarize(s, log, dir, result, test ? &*test : nullptr);
  WriteTextFile((log / "summary.json").string(), summary->dump(2) + "\n");
  return result.status;
}

}  // namespace dexmpc
