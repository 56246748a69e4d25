#include "dexmpc/experiments/robot_plant.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "dexmpc/core/error.h"
#include "dexmpc/core/state.h"
#include "dexmpc/distributed/arm_setpoints.h"
#include "dexmpc/experiments/torque_plant.h"
#include "dexmpc/planners/ilqg/settings.h"
#include "dexmpc/robot/encoder_model.h"
#include "dexmpc/robot/phantom_kinematics.h"

namespace dexmpc {
namespace {

// The mocap settings, with the first arm's fingertip marker visible when a latency log is
// recorded.
SimulatedMocapSettings MocapSettings(const RobotPlantSettings& s, const SimulatedWorld& world) {
  SimulatedMocapSettings mocap = s.mocap;
  if (!s.latency_log.empty()) mocap.extra_sites.push_back(world.TipMarkerName(0, "a latency log"));
  return mocap;
}

std::vector<ArmServo> MakeServos(const std::vector<ModelArm>& arms, const RobotPlantSettings& s, int max_knots) {
  if (!s.encoder_calibration.empty() && s.encoder_calibration.size() != arms.size()) {
    throw std::invalid_argument("RobotPlantSettings: encoder_calibration must be empty or have one entry per arm");
  }
  std::vector<ArmServo> servos;
  servos.reserve(arms.size());
  for (const ModelArm& arm : arms) servos.emplace_back(PlantPdSettings(s, arm), s.servo, max_knots);
  return servos;
}

// Room for the knots of the task's plans (and at least the distributed system's).
int PlanKnots(const Task& task) {
  return std::max(kMaxPlanKnots, ReadIlqgSettings(task.model.get(), task.path).horizon + 1);
}

// The planning model's arms, one per arm of the world.
const std::vector<ModelArm>& PlanningArms(const Task& task, const SimulatedWorld& world) {
  const std::vector<ModelArm>& arms = task.platform.RequireArms("a robot plant");
  if (static_cast<int>(arms.size()) != world.num_arms()) {
    throw InputError(world.path(), "arms", "the world has " + std::to_string(world.num_arms()) + " arms, the planning model " +
                                               task.path + " " + std::to_string(arms.size()));
  }
  return arms;
}

}  // namespace

PdSettings PlantPdSettings(const RobotPlantSettings& s, const ModelArm& arm) {
  PdSettings pd = NominalPdSettings(arm.phantom);
  if (!s.encoder_calibration.empty()) pd.calibration = s.encoder_calibration.at(arm.index);
  for (double& kd : pd.kd) kd *= s.pd_gain_scale;
  return pd;
}

StateEstimatorSettings PlantEstimatorSettings(const RobotPlantSettings& s) {
  StateEstimatorSettings estimator = s.estimator;
  if (!s.encoder_calibration.empty()) estimator.calibration = s.encoder_calibration;
  return estimator;
}

RobotPlantSettings ExactlyCalibratedRobot() {
  RobotPlantSettings settings;
  settings.phantom.random_hidden_errors = false;
  return settings;
}

RobotPlant::RobotPlant(const Task& task, const std::string& world_path, const RobotPlantSettings& settings)
    : planning_(task.model.get()),
      world_(world_path, settings.world, settings.sphere_cylinder),
      phantom_(&world_, settings.phantom),
      arms_(PlanningArms(task, world_)),
      settings_(settings),
      servos_(MakeServos(arms_, settings, PlanKnots(task))),
      mocap_(world_.model(), world_.data(), MocapSettings(settings, world_)),
      estimator_(task.model.get(), task.platform, PlantEstimatorSettings(settings)),
      access_(&world_) {
  const mjModel* m = planning_;
  if (const ModelObject* object = task.platform.object()) {
    object_qpos_ = object->qpos_adr;
    object_dof_ = object->dof_adr;
    const ModelObject& world_object = world_.platform().RequireObject("the planning model's object");
    world_object_qpos_ = world_object.qpos_adr;
    world_object_dof_ = world_object.dof_adr;
  }
  plan_ = MakeArmPlanStorage(PlanKnots(task));
  applied_.assign(m->nu, 0.0);
  if (!settings_.latency_log.empty()) {
    latency_recorder_ = std::make_unique<LatencyLogRecorder>(task.model.get(), task.platform, 0, LatencyLogTime::kArrival,
                                                             servos_.at(0).pd().settings().calibration);
  }
  phantom_.Sense();
  DecodeArms();
  mocap_.Capture(world_.time());
  if (settings_.estimate) FeedEstimator();
}

void RobotPlant::DecodeArms() {
  EncoderSample sample;
  for (int arm = 0; arm < world_.num_arms(); ++arm) {
    if (phantom_.ReadEncoders(arm, &sample)) servos_[arm].Decode(sample);
  }
}

void RobotPlant::FeedEstimator() {
  EncoderSample sample;
  for (int arm = 0; arm < world_.num_arms(); ++arm) {
    if (!phantom_.ReadEncoders(arm, &sample)) continue;
    estimator_.AddEncoders(arm, sample);
    if (arm == 0 && latency_recorder_) latency_recorder_->AddEncoders(sample);
  }
  while (mocap_.Poll(world_.time(), &frame_)) {
    estimator_.AddMocapFrame(frame_);
    if (latency_recorder_) latency_recorder_->AddMocapFrame(frame_);
  }
}

void RobotPlant::WriteLatencyLog() {
  if (latency_recorder_) dexmpc::WriteLatencyLog(settings_.latency_log, latency_recorder_->log());
}

RobotPlant::~RobotPlant() {
  try {
    WriteLatencyLog();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dexmpc: %s\n", e.what());
  }
}

std::vector<ArmServoReport> RobotPlant::servo_reports() const {
  std::vector<ArmServoReport> reports;
  for (const ArmServo& servo : servos_) reports.push_back(servo.report());
  return reports;
}

void RobotPlant::Observe(PlannerState* state) {
  const mjModel* m = planning_;
  if (settings_.estimate) {
    // the estimator's view; it leaves the target's mocap pose to the caller
    estimator_.Estimate(world_.time(), state);
    return;
  }
  state->time = world_.time();
  double* qpos = state->state.data();
  double* qvel = qpos + m->nq;
  for (const ModelArm& arm : arms_) {
    const PdController& decoded = servos_[arm.index].pd();
    const JointArray angles = decoded.model_angles(), velocities = decoded.model_velocities();
    for (int j = 0; j < kArmJoints; ++j) {
      qpos[arm.qpos_adr[j]] = angles[j];
      qvel[arm.dof_adr[j]] = velocities[j];
    }
  }
  if (object_qpos_ >= 0) {
    // the object's true pose: allowed until the motion-capture estimator replaces it
    const mjData* d = world_.data();
    mju_copy(qpos + object_qpos_, d->qpos + world_object_qpos_, 7);
    mju_copy(qvel + object_dof_, d->qvel + world_object_dof_, 6);
  }
  // the bases' poses, as the world has them (likewise until the estimator sees the base markers)
  for (const ModelArm& arm : arms_) {
    const int wid = world_.arm(arm.index).base_mocap, pid = arm.base_mocap;
    mju_copy3(state->mocap_pos.data() + 3 * pid, world_.data()->mocap_pos + 3 * wid);
    mju_copy4(state->mocap_quat.data() + 4 * pid, world_.data()->mocap_quat + 4 * wid);
  }
}

void RobotPlant::Step(const Policy* policy) {
  const double t = world_.time();
  if (policy && !policy->empty()) {
    // the plan's controls now, for the logs (the servos evaluate the plan themselves)
    policy->Action(planning_, t, nullptr, applied_.data(), nullptr);
    const bool new_plan = !has_plan_ || policy->update() != plan_update_;
    for (const ModelArm& arm : arms_) {
      // a new plan is handed to the servos; the one in force is still the newest: kept fresh
      if (!new_plan) {
        servos_[arm.index].Confirm(t);
      } else if (!MakeArmPlan(planning_, *policy, arm, &plan_) || !servos_[arm.index].SetPlan(plan_, t)) {
        throw std::logic_error("RobotPlant: a plan of " + std::to_string(policy->horizon() + 1) +
                               " knots does not fit the servos' " + std::to_string(plan_.knot.size()));
      }
    }
    has_plan_ = true;
    plan_update_ = policy->update();
  }
  EncoderSample sample;
  for (int arm = 0; arm < world_.num_arms(); ++arm) {
    if (phantom_.ReadEncoders(arm, &sample)) phantom_.SendCommand(arm, servos_[arm].Update(sample));
  }
  phantom_.Actuate();
  // the drivers report the torques they applied (the estimator identifies the held mass)
  if (settings_.estimate) {
    for (int arm = 0; arm < world_.num_arms(); ++arm) estimator_.AddArmTorques(arm, t, phantom_.status(arm).torque);
  }
  const int steps = static_cast<int>(std::lround(phantom_.sample_period() / world_.timestep()));
  for (int i = 0; i < steps; ++i) {
    world_.Step();
    mocap_.Capture(world_.time());
  }
  phantom_.Sense();
  // the estimator decodes the encoders itself; the true-state path reads the servos' decoding
  if (settings_.estimate) {
    FeedEstimator();
  } else {
    DecodeArms();
  }
}

}  // namespace dexmpc
