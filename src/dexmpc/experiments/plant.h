// What the closed loop runs against: the world, seen through its sensors and driven through its
// actuators, one control period at a time.
//
// A plant hides where the state comes from (true state, encoders, motion capture and an
// estimator) and how a plan is executed (torques, a PD position controller on a robot). The
// world's true state is exposed separately, for logging and scoring only.
#pragma once

#include <mujoco/mujoco.h>

#include "dexmpc/planners/planner_state.h"
#include "dexmpc/planners/policy.h"

namespace dexmpc {

// The world's true state of the things a log records.
struct WorldTruth {
  double object_pos[3] = {0, 0, 0};
  double object_quat[4] = {1, 0, 0, 0};
  double tips[4][3] = {};
  int num_tips = 0;
  bool has_object = false;
};

class Plant {
 public:
  virtual ~Plant() = default;
  virtual double time() const = 0;
  // The period of Step(), in seconds.
  virtual double control_period() const = 0;
  // The state the planner should plan from, as far as the controller knows it.
  virtual void Observe(PlannerState* state) = 0;
  // Executes the plan (nullptr before the first) for one control period and advances the world.
  virtual void Step(const Policy* policy) = 0;
  // The controls last applied to the world, in the planning model's actuator units (nu values).
  virtual const double* applied_controls() const = 0;
  // Sets the target mocap body (a task parameter) in the world, for display.
  virtual void SetTarget(const double pos[3]) = 0;
  // For logging and scoring only: never given to the planner.
  virtual WorldTruth Truth() const = 0;
  // Scripted events in the world (the paper moves bases by hand and pushes the object).
  // Sets the pose of arm `arm`'s base (a mocap body) in the world.
  virtual void MoveBase(int arm, const double pos[3], const double quat[4]) = 0;
  // Applies a constant external force (N, world frame, at the body's centre of mass) to a body of
  // the world until changed; zero clears it.
  virtual void ApplyForce(int body, const double force[3]) = 0;
  // The world model and its state, for scripts, videos and viewers (never for the planner).
  virtual const mjModel* world_model() const = 0;
  virtual const mjData* world_data() const = 0;
  // Mutable world state, for a viewer's mouse perturbations only.
  virtual mjData* mutable_world_data() = 0;
  // True when Observe() gives an estimate rather than the true state (logs then carry both).
  virtual bool has_estimator() const { return false; }
};

}  // namespace dexmpc
