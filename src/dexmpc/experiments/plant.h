/// \file
/// What the closed loop runs against: the world, seen through its sensors and driven through its
/// actuators, one control period at a time.
///
/// A plant hides where the state comes from (true state, encoders, motion capture and an
/// estimator) and how a plan is executed (torques, a PD position controller on a robot, drivers
/// over the network). This is the controller's side only; a simulated world's truth and scripted
/// events are behind simulation() (simulation_access.h), which a hardware plant leaves null.
#pragma once

#include <mujoco/mujoco.h>

#include <vector>

#include "dexmpc/core/planner_state.h"
#include "dexmpc/planners/policy.h"
#include "dexmpc/robot/arm_servo.h"
#include "dexmpc/experiments/simulation_access.h"

namespace dexmpc {

class Plant {
 public:
  virtual ~Plant() = default;
  virtual double time() const = 0;
  /// The period of Step(), in seconds.
  virtual double control_period() const = 0;
  /// The state the planner should plan from, as far as the controller knows it.
  virtual void Observe(PlannerState* state) = 0;
  /// The held object's parameters as the plant's estimator identified them at the last Observe,
  /// for the planner (Planner::SetObjectParameters); NaN: not identified (the model's).
  virtual ObjectParameters identified_object() const { return {}; }
  /// Executes the plan (nullptr before the first) for one control period and advances the world.
  virtual void Step(const Policy* policy) = 0;
  /// The controls last applied to the world, in the planning model's actuator units (nu values).
  virtual const double* applied_controls() const = 0;
  /// True when Observe() gives an estimate rather than the true state (logs then carry both).
  virtual bool has_estimator() const { return false; }
  /// Per arm, in the platform's order: what its robot-rate loop did (damping onsets, the driver's
  /// limits: robot/arm_servo.h); empty for a plant without one.
  virtual std::vector<ArmServoReport> servo_reports() const { return {}; }
  /// The simulated world behind the plant, or nullptr on real hardware.
  virtual SimulationAccess* simulation() { return nullptr; }
  const SimulationAccess* simulation() const { return const_cast<Plant*>(this)->simulation(); }
};

}  // namespace dexmpc
