#include "dexmpc/experiments/robot_plant.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "dexmpc/core/error.h"
#include "dexmpc/core/state.h"
#include "dexmpc/experiments/torque_plant.h"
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

PositionController MakeController(const std::vector<ModelArm>& arms, const RobotPlantSettings& s) {
  if (!s.encoder_calibration.empty() && s.encoder_calibration.size() != arms.size()) {
    throw std::invalid_argument("RobotPlantSettings: encoder_calibration must be empty or have one entry per arm");
  }
  std::vector<PdSettings> settings;
  for (const ModelArm& arm : arms) settings.push_back(PlantPdSettings(s, arm));
  return PositionController(std::move(settings));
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
  pd.feedforward_scale = 1;  // the plant composes the feedforward torque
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
      controller_(MakeController(arms_, settings)),
      settings_(settings),
      mocap_(world_.model(), world_.data(), MocapSettings(settings, world_)),
      estimator_(task.model.get(), task.platform, PlantEstimatorSettings(settings)),
      access_(&world_) {
  const mjModel* m = planning_;
  const int arms = world_.num_arms();
  if (const ModelObject* object = task.platform.object()) {
    object_qpos_ = object->qpos_adr;
    object_dof_ = object->dof_adr;
    const ModelObject& world_object = world_.platform().RequireObject("the planning model's object");
    world_object_qpos_ = world_object.qpos_adr;
    world_object_dof_ = world_object.dof_adr;
  }
  targets_.resize(arms);
  plan_targets_.resize(arms);
  blends_.assign(arms, PlanSwitchBlend(settings_.plan_blend));
  for (int arm = 0; arm < arms; ++arm) {
    arm_encoders_.emplace_back(controller_.arm(arm).settings().calibration,
                               EncoderFilterSettings{.velocity_cutoff_hz = settings_.velocity_cutoff_hz});
  }
  arm_angles_.assign(arms, JointArray{});
  arm_velocities_.assign(arms, JointArray{});
  plan_qpos_.assign(m->nq, 0.0);
  plan_qvel_.assign(m->nv, 0.0);
  plan_contact_.assign(m->nv, 0.0);
  applied_.assign(m->nu, 0.0);
  if (!settings_.latency_log.empty()) {
    latency_recorder_ = std::make_unique<LatencyLogRecorder>(task.model.get(), task.platform, 0, LatencyLogTime::kArrival,
                                                             controller_.arm(0).settings().calibration);
  }
  phantom_.Sense();
  ReadArms();
  mocap_.Capture(world_.time());
  if (settings_.estimate) FeedEstimator();
  // until the first plan, hold the arms where they are
  for (int arm = 0; arm < arms; ++arm) {
    targets_[arm].position = arm_angles_[arm];
    targets_[arm].velocity = {0, 0, 0};
  }
}

void RobotPlant::ReadArms() {
  // encoder counts -> Phantom angles and filtered velocities (encoder_filter.h) -> model joints
  EncoderSample sample;
  for (int arm = 0; arm < world_.num_arms(); ++arm) {
    if (!phantom_.ReadEncoders(arm, &sample)) continue;
    EncoderFilter& encoders = arm_encoders_[arm];
    encoders.Add(sample);
    arm_angles_[arm] = ToModelJoints(encoders.angles());
    arm_velocities_[arm] = ToModelJoints(encoders.velocities());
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
    for (int j = 0; j < kArmJoints; ++j) {
      qpos[arm.qpos_adr[j]] = arm_angles_[arm.index][j];
      qvel[arm.dof_adr[j]] = arm_velocities_[arm.index][j];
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
    // the plan's joint positions and velocities now, and the feedforward: its controls and the
    // torques with which its contacts press (docs/robot.md)
    policy->PlannedState(planning_, t, plan_qpos_.data(), plan_qvel_.data());
    policy->Action(planning_, t, nullptr, applied_.data(), nullptr);
    policy->PlannedContactForce(t, plan_contact_.data());
    const bool new_plan = policy->update() != plan_update_;
    plan_update_ = policy->update();
    for (const ModelArm& arm : arms_) {
      JointTarget target;
      for (int j = 0; j < kArmJoints; ++j) {
        target.position[j] = plan_qpos_[arm.qpos_adr[j]];
        target.velocity[j] = plan_qvel_[arm.dof_adr[j]];
        target.torque[j] = settings_.feedforward * applied_[arm.actuator[j]] -
                           settings_.contact_feedforward * plan_contact_[arm.dof_adr[j]];
      }
      PlanSwitchBlend& blend = blends_[arm.index];
      if (new_plan) blend.Switch(t, plan_targets_[arm.index], target);
      plan_targets_[arm.index] = target;
      targets_[arm.index] = blend.Apply(t, target);
    }
  }
  controller_.Step(&phantom_, targets_);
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
  // the estimator decodes the encoders itself; the plant's own decoding serves estimate = false
  if (settings_.estimate) {
    FeedEstimator();
  } else {
    ReadArms();
  }
}

}  // namespace dexmpc
