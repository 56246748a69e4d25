/// \file
/// The built-in exploration trajectory of kinematic calibration: where each arm is driven, by its
/// PD position controller, while the encoders and the fingertip markers are recorded.
///
/// Per arm, in three parts (model joints):
///   1. to the jig: from where the arm is to its jig pose (PhantomJigPose) in `to_jig` seconds
///      (a cosine blend in joint space), held for `hold`;
///   2. to the start of the sweep, blended the same way in `to_sweep` seconds;
///   3. the sweep, until `duration`: the shin's end traces a Lissajous path through a box in front
///      of the arm, in the arm's own cylindrical coordinates (yaw, reach from the yaw axis, height
///      above the base), and the thigh and shin angles follow by the planar two-link inverse
///      kinematics of the nominal chain (elbow up). The box scales with the arm's links
///      (reach 0.3-0.6 of thigh + shin) and keeps the shin's end 5-20 cm above the base, so
///      every joint moves over a large part of its range, no fingertip nears the floor, and with
///      every arm on the same path the fingertips stay 90 degrees apart around the platform;
///   4. still poses, after `duration`: `still_poses` points of the sweep's path, spread over it,
///      each reached in `still_move` seconds (blended in the box's coordinates) and held for
///      `still_hold`. Held still, an arm's PD torque is the torque that holds it against gravity:
///      the last half of each hold is what calibration/arm_gravity_fit.h fits (along the sweep the
///      torque's tick-to-tick noise, the PD's damping on quantized velocities, is ten times the
///      arm's gravity).
#pragma once

#include <array>
#include <vector>

#include "dexmpc/robot/arm_chain.h"
#include "dexmpc/core/arm_joints.h"

namespace dexmpc {

struct ExplorationSettings {
  double duration = 60;    ///< s, all parts
  double to_jig = 2;       ///< s
  double hold = 0.5;       ///< s
  double to_sweep = 2;     ///< s
  double yaw_amplitude = 0.52;  ///< rad (30 degrees)
  /// the sweep's frequencies (Hz): yaw, reach, height; incommensurate, so the path fills the box
  double yaw_frequency = 0.071, reach_frequency = 0.131, height_frequency = 0.193;
  int still_poses = 6;
  double still_move = 2.0;  ///< s
  double still_hold = 0.8;  ///< s
};

class ExplorationTrajectory {
 public:
  /// start: the arm's model joints when the exploration begins. Throws std::invalid_argument for
  /// a chain whose box is out of its reach or part durations that do not fit in `duration`.
  ExplorationTrajectory(const ArmChain& chain, const JointArray& start, const ExplorationSettings& settings = {});

  /// The target at time t since the start (model joints, rad and rad/s); after the end, the end.
  void Target(double t, JointArray* position, JointArray* velocity) const;

  double sweep_start() const { return settings_.to_jig + settings_.hold + settings_.to_sweep; }
  double sweep_end() const { return settings_.duration; }
  /// the whole trajectory, the still poses included
  double duration() const { return settings_.duration + settings_.still_poses * (settings_.still_move + settings_.still_hold); }
  /// the windows (times since the start) in which the arm is held still: each hold's last half
  std::vector<std::array<double, 2>> StillWindows() const;

 private:
  // the sweep's point at time t: yaw (rad), reach from the yaw axis and height above the base (m)
  Eigen::Vector3d SweepPoint(double t) const;
  JointArray Joints(const Eigen::Vector3d& point) const;  // its model joints
  JointArray Sweep(double t) const;                        // model joints at time t of the sweep
  ExplorationSettings settings_;
  JointArray start_{}, jig_{}, sweep_begin_{};
  std::vector<Eigen::Vector3d> still_;  // the still poses' points
  double thigh_ = 0, shin_ = 0, height_ = 0;  // thigh and shin lengths, thigh joint height (m)
};

}  // namespace dexmpc
