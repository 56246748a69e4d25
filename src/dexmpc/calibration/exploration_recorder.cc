#include "dexmpc/calibration/exploration_recorder.h"

#include <stdexcept>

#include "dexmpc/robot/arm_chain.h"
#include "dexmpc/robot/phantom_kinematics.h"

namespace dexmpc {

ExplorationRecorder::ExplorationRecorder(const mjModel* planning, const Platform& platform, Robot* robot,
                                         MotionCapture* mocap, std::vector<PdSettings> pd,
                                         const ExplorationSettings& settings)
    : chains_(ReadArmChains(planning, platform)),
      robot_(robot),
      mocap_(mocap),
      controller_(std::move(pd)),
      settings_(settings),
      targets_(robot->num_arms()) {
  if (controller_.num_arms() != robot->num_arms() || platform.num_arms() != robot->num_arms()) {
    throw std::invalid_argument("ExplorationRecorder: the robot, the PD settings and the model have different arms");
  }
  log_.encoders.resize(robot->num_arms());
  log_.torques.resize(robot->num_arms());
  frame_.Reserve(mocap->max_points());
}

bool ExplorationRecorder::Tick() {
  const double now = robot_->time();
  const int arms = robot_->num_arms();
  if (!started_) {
    // start from where every arm is: wait for a sample of each
    std::vector<JointArray> start(arms);
    for (int i = 0; i < arms; ++i) {
      EncoderSample sample;
      if (!robot_->ReadEncoders(i, &sample)) return true;
      start[i] = ToModelJoints(CountsToAngles(sample.counts, controller_.arm(i).settings().calibration));
    }
    for (int i = 0; i < arms; ++i) trajectories_.emplace_back(chains_[i], start[i], settings_);
    started_ = true;
    start_time_ = now;
    log_.start_time = now;
    log_.sweep_start = now + trajectories_.front().sweep_start();
    log_.sweep_end = now + trajectories_.front().sweep_end();
    for (const std::array<double, 2>& w : trajectories_.front().StillWindows()) log_.still.push_back({now + w[0], now + w[1]});
  }
  const double t = now - start_time_;
  if (!zeroed_ && t >= settings_.to_jig + 0.5 * settings_.hold) {
    // what was recorded before counted from another zero: the log starts here
    for (int i = 0; i < arms; ++i) {
      robot_->ZeroEncoders(i, PhantomJigPose());
      controller_.arm(i).Reset();  // the reading jumped
      log_.encoders[i].clear();
      log_.torques[i].clear();
    }
    log_.frames.clear();
    log_.start_time = zero_time_ = now;
    zeroed_ = true;
  }
  for (int i = 0; i < arms; ++i) {
    trajectories_[i].Target(t, &targets_[i].position, &targets_[i].velocity);
    EncoderSample sample;
    if (!robot_->ReadEncoders(i, &sample)) continue;
    const MotorCommand command = controller_.arm(i).Update(sample, targets_[i]);
    robot_->SendCommand(i, command);
    const double newest = log_.encoders[i].empty() ? zero_time_ : log_.encoders[i].back().time;
    if (zeroed_ && sample.time > newest) {
      log_.encoders[i].push_back(sample);
      log_.torques[i].push_back(command.torque);
    }
  }
  while (mocap_->Poll(now, &frame_)) {
    if (zeroed_) log_.frames.push_back(frame_);
  }
  log_.end_time = now;
  return t < trajectories_.front().duration();
}

}  // namespace dexmpc
