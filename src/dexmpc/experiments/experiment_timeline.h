/// \file
/// Plays an experiment's events (experiment_file.h) on a closed loop, one call per control period:
/// targets and their turns for the planner (and the world's display), base moves, pushes and object changes in
/// the simulated world.
///
/// The first call takes the task's target as the offsets' origin and finds in the world model what
/// the events act on (an arm's base and its pose, a body to push); a body or an arm the world does
/// not have is InputError(file, "event[i].body" or "event[i].arm", problem). Events that act on the
/// world need a plant with a simulation (ClosedLoop::simulation). Events run in the file's order.
#pragma once

#include <vector>

#include "dexmpc/experiments/closed_loop.h"
#include "dexmpc/experiments/experiment_file.h"

namespace dexmpc {

class ExperimentTimeline {
 public:
  /// Borrows the spec for its lifetime.
  explicit ExperimentTimeline(const ExperimentSpec& spec);

  void Play(double time, ClosedLoop& loop);

 private:
  // What one event needs while it plays.
  struct Playing {
    bool started = false, finished = false;
    double start[3] = {0, 0, 0};   // a ramp: the target when it started
    double start_yaw = 0;          // a turn: the target's yaw when it started
    int body = -1;                 // a push: the world body
    double base_pos[3] = {0, 0, 0}, base_quat[4] = {1, 0, 0, 0};  // a base move: the base's pose before
  };
  void Resolve(ClosedLoop& loop);
  void PlayEvent(const ExperimentEvent& e, Playing& p, double t, ClosedLoop& loop);

  const ExperimentSpec& spec_;
  std::vector<Playing> playing_;
  bool resolved_ = false;
  double origin_[3] = {0, 0, 0};  // the task's target
};

}  // namespace dexmpc
