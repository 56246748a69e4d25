#include "dexmpc/calibration/exploration.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "dexmpc/robot/encoder_model.h"
#include "dexmpc/robot/phantom_kinematics.h"

namespace dexmpc {
namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;
constexpr double kMinHeight = 0.05, kMaxHeight = 0.20;  // the box's height above the base (m)
constexpr double kMinReach = 0.3, kMaxReach = 0.6;      // the box's reach, of thigh + shin

// The weight of a cosine blend at fraction s of it: 0 -> 1 with zero slope at both ends.
double Blend(double s) { return 0.5 - 0.5 * std::cos(std::numbers::pi * std::clamp(s, 0.0, 1.0)); }

JointArray Mix(const JointArray& a, const JointArray& b, double w) {
  JointArray out;
  for (int j = 0; j < kArmJoints; ++j) out[j] = a[j] + w * (b[j] - a[j]);
  return out;
}

}  // namespace

ExplorationTrajectory::ExplorationTrajectory(const ArmChain& chain, const JointArray& start,
                                             const ExplorationSettings& settings)
    : settings_(settings), start_(start), jig_(ToModelJoints(PhantomJigPose())) {
  thigh_ = chain.link[2].pos.norm();
  shin_ = std::abs(chain.tip.x());
  height_ = chain.link[0].pos.z() + chain.link[1].pos.z();
  if (!(thigh_ > 0 && shin_ > 0)) throw std::invalid_argument(chain.arm.name + ": the chain has no thigh or shin length");
  if (!(sweep_start() < settings.duration)) {
    throw std::invalid_argument("ExplorationSettings: to_jig + hold + to_sweep must be shorter than duration");
  }
  // the box's corners must be reachable: the planar distance within the two links' reach
  for (double r : {kMinReach, kMaxReach}) {
    for (double z : {kMinHeight, kMaxHeight}) {
      const double d = std::hypot(r * (thigh_ + shin_), z - height_);
      if (d >= thigh_ + shin_ || d <= std::abs(thigh_ - shin_)) {
        throw std::invalid_argument(chain.arm.name + ": the exploration box is out of the arm's reach");
      }
    }
  }
  if (!(settings.still_poses >= 0 && settings.still_move > 0 && settings.still_hold > 0)) {
    throw std::invalid_argument("ExplorationSettings: still_poses >= 0, still_move > 0 and still_hold > 0");
  }
  sweep_begin_ = Sweep(0);
  const double sweep = settings.duration - sweep_start();
  for (int k = 0; k < settings.still_poses; ++k) still_.push_back(SweepPoint(sweep * (k + 0.5) / settings.still_poses));
}

std::vector<std::array<double, 2>> ExplorationTrajectory::StillWindows() const {
  std::vector<std::array<double, 2>> windows;
  const ExplorationSettings& s = settings_;
  for (int k = 0; k < s.still_poses; ++k) {
    const double end = s.duration + (k + 1) * (s.still_move + s.still_hold);
    windows.push_back({end - 0.5 * s.still_hold, end});
  }
  return windows;
}

Eigen::Vector3d ExplorationTrajectory::SweepPoint(double t) const {
  const ExplorationSettings& s = settings_;
  const double length = thigh_ + shin_;
  const double reach_mid = 0.5 * (kMinReach + kMaxReach) * length, reach_amp = 0.5 * (kMaxReach - kMinReach) * length;
  const double z_mid = 0.5 * (kMinHeight + kMaxHeight), z_amp = 0.5 * (kMaxHeight - kMinHeight);
  return {s.yaw_amplitude * std::sin(kTwoPi * s.yaw_frequency * t), reach_mid + reach_amp * std::sin(kTwoPi * s.reach_frequency * t),
          z_mid + z_amp * std::sin(kTwoPi * s.height_frequency * t + 1.0)};
}

JointArray ExplorationTrajectory::Joints(const Eigen::Vector3d& point) const {
  const double yaw = point[0], r = point[1], h = point[2] - height_;
  // planar two-link inverse kinematics, elbow up: the shin's angle to the thigh is gamma
  const double c = (r * r + h * h - thigh_ * thigh_ - shin_ * shin_) / (2 * thigh_ * shin_);
  const double gamma = std::acos(std::clamp(c, -1.0, 1.0));
  const double elevation = std::atan2(h, r) + std::atan2(shin_ * std::sin(gamma), thigh_ + shin_ * std::cos(gamma));
  return {yaw, elevation, gamma};
}

JointArray ExplorationTrajectory::Sweep(double t) const { return Joints(SweepPoint(t)); }

void ExplorationTrajectory::Target(double t, JointArray* position, JointArray* velocity) const {
  const ExplorationSettings& s = settings_;
  const auto at = [&](double time) {
    time = std::clamp(time, 0.0, duration());
    if (time > s.duration && !still_.empty()) {
      const double period = s.still_move + s.still_hold;
      const int k = std::min(static_cast<int>((time - s.duration) / period), s.still_poses - 1);
      // blended in the box's coordinates, which keep the moves inside it as the sweep is
      const Eigen::Vector3d from = k == 0 ? SweepPoint(s.duration - sweep_start()) : still_[k - 1];
      const double w = Blend((time - s.duration - k * period) / s.still_move);
      return Joints(from + w * (still_[k] - from));
    }
    if (time < s.to_jig) return Mix(start_, jig_, Blend(time / s.to_jig));
    if (time < s.to_jig + s.hold) return jig_;
    if (time < sweep_start()) return Mix(jig_, sweep_begin_, Blend((time - s.to_jig - s.hold) / s.to_sweep));
    return Sweep(time - sweep_start());
  };
  *position = at(t);
  constexpr double h = 1e-4;
  const JointArray before = at(t - h), after = at(t + h);
  for (int j = 0; j < kArmJoints; ++j) (*velocity)[j] = (after[j] - before[j]) / (2 * h);
}

}  // namespace dexmpc
