#include "dexmpc/processes/launcher.h"

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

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

}  // namespace

int Launch(const LaunchSettings& s, StopSignal* stop, nlohmann::json* summary) {
  const fs::path log(s.log_dir), dir = log / "processes";
  fs::create_directories(dir);
  const ProcessConfig& c = s.config;
  std::vector<std::string> common = {"--task", s.task_path};
  if (!s.config_path.empty()) common.insert(common.end(), {"--config", s.config_path});
  common.insert(common.end(), s.process_arguments.begin(), s.process_arguments.end());
  auto args = [&](std::vector<std::string> head, const std::string& report) {
    if (head.front() != "control") head.insert(head.end(), s.loop_arguments.begin(), s.loop_arguments.end());
    head.insert(head.begin(), s.program);
    head.insert(head.end(), common.begin(), common.end());
    head.insert(head.end(), {"--report", (dir / (report + ".json")).string()});
    return head;
  };
  auto log_of = [&](const std::string& name) { return (dir / (name + ".log")).string(); };
  for (const auto& entry : fs::directory_iterator(dir)) fs::remove(entry.path());  // a previous run's

  std::vector<std::unique_ptr<ChildProcess>> services;  // every process but the control
  services.push_back(std::make_unique<ChildProcess>("world", args({"world"}, "world"), log_of("world")));
  for (int d = 0; d < c.num_drivers(); ++d) {
    const std::string name = "robotd" + std::to_string(d);
    services.push_back(
        std::make_unique<ChildProcess>(name, args({"robotd", "--arms", Join(c.robotd_arms[d])}, name), log_of(name)));
  }
  services.push_back(std::make_unique<ChildProcess>("mocapd", args({"mocapd"}, "mocapd"), log_of("mocapd")));
  services.push_back(std::make_unique<ChildProcess>("hub", args({"hub"}, "hub"), log_of("hub")));
  auto start_control = [&](const std::string& name, const fs::path& log_dir) {
    std::vector<std::string> head = {"control", "--experiment", s.experiment, "--log", log_dir.string(),
                                     "--started-file", (dir / (name + ".started")).string()};
    head.insert(head.end(), s.control_arguments.begin(), s.control_arguments.end());
    return std::make_unique<ChildProcess>(name, args(head, name), log_of(name));
  };
  std::unique_ptr<ChildProcess> control = start_control("control", log);
  std::printf("launch: %s: world, %d drivers, mocapd, hub and control started; logs in %s\n", s.experiment.c_str(),
              c.num_drivers(), dir.c_str());
  std::fflush(stdout);

  const bool restart = std::isfinite(s.kill_control_at) && std::isfinite(s.restart_after);
  const double deadline = MonotonicNow() + (restart ? 2 : 1) * (c.startup_timeout + s.duration + 10) +
                          (restart ? s.kill_control_at + s.restart_after : 0);
  double kill_time = NAN;
  bool killed = false, restarted = false;
  int status = 0;
  std::string failure;
  while (true) {
    if (stop->requested()) {
      failure = "stopped by a signal";
      status = 130;
      break;
    }
    if (MonotonicNow() > deadline) {
      failure = "the experiment did not end in time";
      status = 1;
      break;
    }
    for (auto& p : services) {
      if (!p->Running()) {
        failure = p->name() + " exited (status " + std::to_string(p->status()) + ") during the run; its log:\n" +
                  TailOf(p->log_path(), 8);
        status = 1;
      }
    }
    if (status != 0) break;
    if (!killed && std::isfinite(s.kill_control_at)) {
      std::ifstream started(dir / "control.started");
      double t0;
      if (started >> t0 && MonotonicNow() >= t0 + s.kill_control_at) {
        control->Signal(SIGKILL);
        kill_time = MonotonicNow();
        killed = true;
        control->Wait(1.0);
        std::printf("launch: killed the control process at %.2f s of its run\n", kill_time - t0);
        std::fflush(stdout);
      }
    }
    if (killed && restart && !restarted && MonotonicNow() >= kill_time + s.restart_after) {
      control = start_control("control-restart", log / "restart");
      restarted = true;
      std::printf("launch: started a new control process\n");
      std::fflush(stdout);
    }
    if (!control->Running() && !(killed && restart && !restarted)) {
      if (control->status() != 0 && !(killed && !restart)) {
        failure = control->name() + " exited (status " + std::to_string(control->status()) + "); its log:\n" +
                  TailOf(control->log_path(), 8);
        status = 1;
      }
      if (killed && !restart) {
        // the killed run's aftermath: the drivers damp, the world stays finite
        SleepUntil(std::max(MonotonicNow(), kill_time + 1.0));
      }
      break;
    }
    SleepUntil(MonotonicNow() + 0.01);
  }
  if (control->Running()) control->Stop(kGrace);
  for (auto& p : services) p->Stop(kGrace);
  if (!failure.empty()) std::fprintf(stderr, "launch: %s\n", failure.c_str());

  const fs::path run_dir = restarted ? log / "restart" : log;
  nlohmann::json out = ReadJson((run_dir / "summary.json").string());
  if (!out.is_object()) out = nlohmann::json::object({{"experiment", s.experiment}, {"passed", false}});
  nlohmann::json processes = nlohmann::json::object();
  std::vector<nlohmann::json> drivers;
  std::vector<std::string> names = {"world", "mocapd", "hub", "control"};
  for (int d = 0; d < c.num_drivers(); ++d) names.push_back("robotd" + std::to_string(d));
  if (restarted) names.push_back("control-restart");
  for (const std::string& name : names) {
    processes[name] = ReadJson((dir / (name + ".json")).string());
    if (name.rfind("robotd", 0) == 0) drivers.push_back(processes[name]);
  }
  out["processes"] = processes;
  out["plant"] = "launch";
  if (killed) out["control_killed"] = KillFigures(drivers, kill_time);
  if (!failure.empty()) out["failure"] = failure;
  {
    std::ofstream file(log / "summary.json");
    file << out.dump(2) << "\n";
  }
  *summary = out;
  return status;
}

}  // namespace dexmpc
