#include "dexmpc/experiments/plant_factory.h"

#include <cstdio>

#include "dexmpc/calibration/kinematic_calibration.h"
#include "dexmpc/core/error.h"
#include "dexmpc/core/sphere_cylinder_collision.h"
#include "dexmpc/experiments/distributed_plant.h"
#include "dexmpc/experiments/robot_plant.h"
#include "dexmpc/experiments/torque_plant.h"
#include "dexmpc/robot/arm_chain.h"

namespace dexmpc {

std::string CalibrationFile(const Task& task, const PlantOptions& o) {
  if (o.calibration == "none") return "";
  return o.calibration.empty() ? task.calibration_path : o.calibration;
}

Task LoadCalibratedTask(const std::string& path, const PlantOptions& o) {
  Task task = LoadTask(path, o.sphere_cylinder);
  const std::string file = CalibrationFile(task, o);
  if (file.empty()) return task;
  const Calibration c = ReadCalibration(file);
  if (c.kinematic) {
    CheckCalibrationModel(*c.kinematic, task.platform, c.kinematic_path);
    ApplyToModel(*c.kinematic, task.model.get(), task.platform, c.kinematic_path);
  }
  // the identified gravity, which the held object's mass is read against; PD position control
  // uses nothing else of the identified dynamics
  if (c.dynamics) ApplyIdentifiedGravity(*c.dynamics, task.model.get(), task.platform, file);
  return task;
}

RobotPlantSettings MakeRobotPlantSettings(const Task& task, const PlantOptions& o) {
  RobotPlantSettings settings;
  settings.pd_gain_scale = o.pd_gain_scale;
  settings.servo.feedforward = o.feedforward;
  settings.servo.contact_feedforward = o.contact_feedforward;
  settings.servo.plan_blend = o.plan_blend;
  settings.servo.limits = o.limits;
  settings.servo.target_lead = o.plan_lead;
  settings.estimate = o.state == StateSource::kEstimate;
  settings.mocap.seed = o.seed;
  settings.mocap.latency = o.mocap_latency;
  settings.mocap.marker_noise = o.mocap_noise;
  settings.world = o.variation;
  settings.sphere_cylinder = o.sphere_cylinder;
  settings.estimator.assumed_latency = o.estimator_latency;
  settings.estimator.labeling.marker_noise = o.estimator_marker_noise;
  settings.estimator.identify_mass = o.identify_mass;
  settings.estimator.identify_radius = o.identify_radius;
  settings.latency_log = o.latency_log;
  settings.phantom.seed = o.seed;
  settings.phantom.random_hidden_errors = o.hidden_errors == WorldHiddenErrors::kFromSeed;
  const std::string file = CalibrationFile(task, o);
  const Calibration calibration = file.empty() ? Calibration{} : ReadCalibration(file);
  if (calibration.kinematic) {
    settings.encoder_calibration =
        EncoderCalibrations(*calibration.kinematic, task.platform.RequireArms("a kinematic calibration"), calibration.kinematic_path);
  } else if (settings.phantom.random_hidden_errors) {
    std::fprintf(stderr,
                 "dexmpc: warning: the world's arms carry hidden kinematic errors (seed %u) and no calibration is "
                 "loaded: run `dexmpc calibrate kinematics --seed %u --out FILE` and pass --calibration FILE "
                 "(or --hidden-errors none)\n",
                 o.seed, o.seed);
  }
  return settings;
}

std::unique_ptr<Plant> MakePlant(const Task& task, const PlantOptions& o) {
  if (o.plant != PlantKind::kDistributed && o.network.any()) {
    throw InputError("", "--link-loss, --link-jitter, --link-duplication, --link-reordering", "need --plant distributed");
  }
  if (o.plant == PlantKind::kPlanning) {
    if (!o.variation.empty()) throw InputError("", "--plant planning", "the world variations need --plant world");
    return std::make_unique<TorquePlant>(task);
  }
  const RobotPlantSettings settings = MakeRobotPlantSettings(task, o);
  const std::string world = o.world.empty() ? task.world_path : o.world;
  if (o.plant == PlantKind::kDistributed) {
    if (o.state != StateSource::kEstimate) throw InputError("", "--plant distributed", "plans from the hub's estimate: no --state truth");
    if (!o.latency_log.empty()) throw InputError("", "--plant distributed", "--latency-log needs --plant world");
    DistributedPlantSettings distributed;
    distributed.robot = settings;
    distributed.network = o.network;
    distributed.network.seed = o.seed;
    return std::make_unique<DistributedPlant>(task, world, distributed);
  }
  return std::make_unique<RobotPlant>(task, world, settings);
}

}  // namespace dexmpc
