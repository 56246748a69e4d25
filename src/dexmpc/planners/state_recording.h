/// \file
/// Sequences of planner states: recorded from a running loop, written to and read from a file,
/// and replayed (by benchmarks, and by tests that need realistic states such as a real grasp's).
///
/// File format: CSV without a header; lines starting with '#' are comments. One row per state:
/// time, then the state (StateDim values: qpos, qvel, act), mocap_pos (3 nmocap), mocap_quat
/// (4 nmocap, w first), all at full precision. The mocap bodies' velocities are not recorded: states
/// read back have them still (the recordings are of still targets).
#pragma once

#include <string>
#include <vector>

#include "dexmpc/planners/planner.h"

namespace dexmpc {

/// Forwards every call to a planner and keeps a copy of each state it is given (allocates: not
/// for the real-time path).
class RecordingPlanner : public Planner {
 public:
  explicit RecordingPlanner(Planner* inner) : inner_(inner) {}
  void SetState(const PlannerState& state) override {
    states_.push_back(state);
    inner_->SetState(state);
  }
  IterationReport Iterate() override { return inner_->Iterate(); }
  void GetPolicy(Policy* policy) const override { inner_->GetPolicy(policy); }
  void AllocatePolicy(Policy* policy) const override { inner_->AllocatePolicy(policy); }
  void Reset() override { inner_->Reset(); }
  int iterations_per_update() const override { return inner_->iterations_per_update(); }
  const std::vector<PlannerState>& states() const { return states_; }

 private:
  Planner* inner_;
  std::vector<PlannerState> states_;
};

/// Writes states to path, after a comment line. Throws InputError when the file cannot be written.
void WritePlannerStates(const std::string& path, const std::string& comment, const std::vector<PlannerState>& states);

/// Reads a file of states for model m. Throws InputError naming the file and line when a row is
/// not numbers or does not fit the model, or when the file has no states.
std::vector<PlannerState> ReadPlannerStates(const mjModel* m, const std::string& path);

}  // namespace dexmpc
