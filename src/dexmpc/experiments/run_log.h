/// \file
/// Writes a run's log directory in the format of docs/log-format.md.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "dexmpc/core/checked_file.h"

#include "dexmpc/agent/agent.h"
#include "dexmpc/experiments/plant.h"
#include "dexmpc/task/cost.h"
#include "dexmpc/task/task.h"

namespace dexmpc {

/// One logging tick, as recorded in memory (for metrics) and in run.csv.
struct RunSample {
  double time = 0;
  double target[3] = {0, 0, 0};
  double target_quat[4] = {1, 0, 0, 0};
  WorldTruth truth;
  bool has_estimate = false;
  double est_pos[3] = {0, 0, 0};
  double est_quat[4] = {1, 0, 0, 0};
  double est_object_mass = NAN;  ///< identified mass of the held object (kg), NaN: none yet
  double est_object_radius_change = NAN;  ///< its identified radius change from the model's (m)
  double plan_object_z = NAN;
  double plan_object_yaw = NAN;  ///< rad (metrics.h's Yaw)
};

class RunLog {
 public:
  /// Creates the directory (and parents); throws InputError when it cannot write there.
  /// The task's planning model lays out the policies' states, its platform the object's and
  /// fingertips' columns, its cost the cost columns; the task outlives the log.
  RunLog(const std::string& dir, const Task& task, bool with_estimate);
  ~RunLog();
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;

  void WriteSample(const RunSample& sample, const double* term_costs, double total_cost,
                   const double* ctrl);
  void WritePlan(const Policy& policy, double publish_time);
  void WriteUpdate(const AgentUpdate& update);
  /// Every write is checked: one that fails (a full disk) throws InputError naming the file, and
  /// that file gets nothing more. A run stopped early ends between rows (the commands stop the
  /// loop on a signal, ClosedLoopSettings::stop) and Close flushes them: the files end on a whole
  /// row.
  void WriteEvent(double time, const std::string& text);
  /// Writes summary.json (one JSON object) from its already-formatted members; throws as above.
  void WriteSummary(const std::string& json_object);
  /// Flushes and closes the files (the destructor does it too, silently); nothing is written
  /// after. Throws std::runtime_error naming the first file whose data could not be written.
  void Close();

  const std::string& dir() const { return dir_; }

 private:
  CheckedFile Open(const std::string& name);

  std::string dir_;
  const mjModel* model_;
  int nterms_;
  bool with_estimate_;
  int num_tips_ = 0;     // the planning model's arms: a fingertip's columns each
  int object_qpos_ = -1;  // qpos address of the object's free joint in the planning model
  CheckedFile run_, plans_, planner_, events_;
};

}  // namespace dexmpc
