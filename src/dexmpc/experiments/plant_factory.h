/// \file
/// The plant a run drives, from its options: the task with the kinematic calibration in force, and
/// the world plant (RobotPlant), the planning model as its own world (TorquePlant) or the
/// distributed nodes on an in-memory network (DistributedPlant). The run options' table
/// (experiments/run_options.h) fills PlantOptions from the command line, Python's keywords, the
/// sweep's parameters and the launcher's argv.
#pragma once

#include <memory>
#include <string>

#include "dexmpc/estimation/state_estimator.h"
#include "dexmpc/experiments/plant.h"
#include "dexmpc/experiments/robot_plant.h"
#include "dexmpc/experiments/run_choices.h"
#include "dexmpc/net/fault_injector.h"
#include "dexmpc/task/task.h"
#include "dexmpc/world/simulated_mocap.h"
#include "dexmpc/world/world_variation.h"

namespace dexmpc {

struct PlantOptions {
  PlantKind plant = PlantKind::kWorld;  ///< kDistributed: experiments/distributed_plant.h
  net::FaultSettings network;   ///< plant kDistributed: the faults of its network links
  std::string world;               ///< world model file (default: the task's)
  unsigned seed = 1;               ///< seeds every random source of the simulated world
  double pd_gain_scale = 1;        ///< scales the PD gains of every joint
  double feedforward = 0;          ///< fraction of the plan's torques the PD controller adds
  double contact_feedforward = kDefaultContactFeedforward;  ///< fraction of the plan's contact torques it adds
  double plan_blend = kDefaultPlanBlend;  ///< plan switches blended over this fraction of the time between plans
  /// the drivers' limits on every arm (robot/command_limits.h); the processes take their config's
  CommandLimitSettings limits;
  double plan_lead = 0;  ///< s: the servos evaluate the plan this far ahead (a diagnostic)
  StateSource state = StateSource::kEstimate;  ///< the planner's state
  /// the simulated motion capture's delay (s) and noise per marker coordinate, std (m)
  double mocap_latency = SimulatedMocapSettings{}.latency;
  double mocap_noise = SimulatedMocapSettings{}.marker_noise;
  WorldVariation variation;        ///< the world's object and friction against its model's
  /// what the estimator assumes of the cameras (a user's calibration): their delay and noise
  double estimator_latency = StateEstimatorSettings{}.assumed_latency;
  double estimator_marker_noise = StateEstimatorSettings{}.labeling.marker_noise;
  bool identify_mass = true;  ///< the estimator identifies the held object's mass for the planner
  bool identify_radius = true;  ///< and its radius
  std::string latency_log;         ///< record a log for `dexmpc calibrate latency`
  /// the world's hidden kinematic errors (docs/calibration.md)
  WorldHiddenErrors hidden_errors = WorldHiddenErrors::kFromSeed;
  /// a kinematic calibration file; empty: the task's task:calibration, if any; "none": none
  std::string calibration;
  /// the sphere-cylinder collision of the task's and the world's models (the planner's copies
  /// take the task's): kAnalytic (exact: core/sphere_cylinder_collision.h) or kMuJoCo (MuJoCo
  /// 2.2.2's MPR)
  SphereCylinderCollider sphere_cylinder = SphereCylinderCollider::kAnalytic;
};

/// The kinematic calibration file in force: options.calibration, else the task's; "" for none.
std::string CalibrationFile(const Task& task, const PlantOptions& options);
/// Loads a task with options.sphere_cylinder's collider and applies the calibration in force to its
/// planning model (fingertips and turntables), before anything copies the model.
Task LoadCalibratedTask(const std::string& path, const PlantOptions& options);
/// The world's model collides as options.sphere_cylinder says. The encoders are decoded with the
/// calibration in force (pass a task from LoadCalibratedTask). Throws InputError (naming the
/// command line's options) for options that do not fit the plant.
std::unique_ptr<Plant> MakePlant(const Task& task, const PlantOptions& options);
/// The settings of the world plants (and of the processes) from the options; warns when the world's
/// arms carry hidden errors and no calibration is loaded.
RobotPlantSettings MakeRobotPlantSettings(const Task& task, const PlantOptions& options);

}  // namespace dexmpc
