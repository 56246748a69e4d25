/// \file
/// Records a kinematic-calibration run through the driver interfaces: each arm is driven along
/// its exploration trajectory by its PD position controller while every encoder sample, the
/// torque commanded from it, and every motion-capture frame are kept. It sees only what a real platform gives (Robot, MotionCapture);
/// the caller advances the robot's clock (a simulated world, or real time).
#pragma once

#include <array>
#include <vector>

#include <mujoco/mujoco.h>

#include "dexmpc/calibration/exploration.h"
#include "dexmpc/robot/position_controller.h"
#include "dexmpc/robot/robot.h"
#include "dexmpc/sensors/motion_capture.h"

namespace dexmpc {

struct ExplorationLog {
  std::vector<std::vector<EncoderSample>> encoders;  ///< per arm, in time order
  /// per arm, the torques commanded from each of those samples (Phantom joints, N m); empty when
  /// the platform gave none (the arms' gravity is then not fitted)
  std::vector<std::vector<JointArray>> torques;
  std::vector<MocapFrame> frames;                    ///< in order of arrival
  double start_time = 0;   ///< robot time the encoders were zeroed on the jig: the log's start (s)
  double sweep_start = 0;  ///< robot time at which the sweeps began (s)
  double sweep_end = 0;    ///< and ended (s); the still poses follow
  std::vector<std::array<double, 2>> still;  ///< robot-time windows in which the arms are held still
  double end_time = 0;     ///< robot time of the last tick (s)
};

class ExplorationRecorder {
 public:
  /// planning: the planning model and its platform (its arms' chains shape the trajectories); pd:
  /// one per arm (with the nominal calibration: the one being calibrated). The robot and the
  /// motion capture must outlive the recorder.
  ExplorationRecorder(const mjModel* planning, const Platform& platform, Robot* robot, MotionCapture* mocap,
                      std::vector<PdSettings> pd, const ExplorationSettings& settings = {});

  /// One robot tick at robot->time(): reads and keeps the encoders, sends each arm's PD command
  /// towards its target, keeps the frames that arrived; halfway through the hold at the jig pose
  /// it zeroes every arm's encoders there (Robot::ZeroEncoders: the arm is put on its jig). False
  /// once the exploration is over (the arms are then held at the trajectory's end).
  bool Tick();

  const ExplorationLog& log() const { return log_; }

 private:
  std::vector<ArmChain> chains_;  // the planning model's arms
  Robot* robot_;
  MotionCapture* mocap_;
  PositionController controller_;
  ExplorationSettings settings_;
  std::vector<ExplorationTrajectory> trajectories_;  // made on the first tick, from where the arms are
  std::vector<JointTarget> targets_;
  MocapFrame frame_;
  ExplorationLog log_;
  bool started_ = false;
  bool zeroed_ = false;
  double start_time_ = 0;  // robot time of the first tick
  double zero_time_ = 0;   // robot time the encoders were zeroed
};

}  // namespace dexmpc
