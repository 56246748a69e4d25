/// \file
/// The dynamics calibration's excitation run (docs/calibration.md, "The arms' dynamics"): every arm
/// follows periodic joint trajectories, finite Fourier series (Swevers et al. 2007), under its PD
/// position controller, and every encoder sample and the torque commanded from it is kept. Two
/// trajectories of the same period follow each other: the first is fitted, the second held back
/// for validation. It sees only what a real platform gives (Robot: encoder counts, commanded
/// torques); the caller advances the robot's clock and keeps the object away from the arms.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "dexmpc/core/arm_joints.h"
#include "dexmpc/robot/position_controller.h"
#include "dexmpc/robot/robot.h"

namespace dexmpc {

struct ExcitationSettings {
  double period = 2.0;  ///< s: the trajectories' fundamental period
  int harmonics = 5;    ///< per joint, 1 .. harmonics times the fundamental (up to 2.5 Hz)
  int fit_periods = 60;        ///< periods recorded for the fit (after the ramp and a settling period)
  int validation_periods = 15;  ///< and of the held-back trajectory
  /// the PD's velocity filter during the run: the commanded torque's noise (the quantized
  /// velocity's) is what the fit must average out
  double velocity_cutoff_hz = 30;
  double to_start = 2.0;       ///< s from where the arms are to the trajectories' centre
  /// each model joint's centre and largest excursion (rad): inside every joint's soft zones, the
  /// fingertips above the floor (tests/calibration/dynamics_excitation_test.cc)
  JointArray centre = {0.0, 0.6, 1.7};
  JointArray amplitude = {0.6, 0.4, 0.5};
  uint32_t seed = 1;  ///< the harmonics' phases (the trajectory's, not the world's)
};

/// One arm's periodic trajectory: q_j(t) = centre_j + sum_k a_jk sin(k w t + phi_jk), with a_jk
/// proportional to 1/k and summing to the amplitude (so every harmonic moves the joint at the same
/// speed and the excursion stays within the amplitude).
class FourierTrajectory {
 public:
  FourierTrajectory(const ExcitationSettings& settings, uint32_t seed);
  /// Position and velocity at phase time t (s, from the series' origin), scaled by `gain` (0..1,
  /// with its rate gain_rate, 1/s: the ramps).
  void Evaluate(double t, double gain, double gain_rate, JointArray* position, JointArray* velocity) const;

 private:
  ExcitationSettings settings_;
  std::vector<std::array<double, kArmJoints>> amplitude_, phase_;  ///< per harmonic
};

struct ExcitationWindow {
  double start = 0, end = 0;  ///< robot time (s); a whole number of periods from the series' origin
};

struct ExcitationLog {
  std::vector<std::vector<EncoderSample>> encoders;  ///< per arm, in time order
  std::vector<std::vector<JointArray>> torques;      ///< per arm, commanded from each sample (Phantom joints, N m)
  double period = 0;
  ExcitationWindow fit, validation;
  double end_time = 0;
};

class ExcitationRecorder {
 public:
  /// pd: one per arm (its calibration decodes the counts for the trajectory's targets). The robot
  /// must outlive the recorder. Throws std::invalid_argument when the robot and pd have different
  /// numbers of arms.
  ExcitationRecorder(Robot* robot, std::vector<PdSettings> pd, const ExcitationSettings& settings = {});

  /// One robot tick at robot->time(): reads and keeps each arm's sample, sends its PD command
  /// towards its target. False once the run is over.
  bool Tick();

  const ExcitationLog& log() const { return log_; }
  /// The run's length from its first tick (s).
  double duration() const;

 private:
  /// The targets at time t from the run's start.
  void Target(int arm, double t, JointTarget* target) const;

  Robot* robot_;
  PositionController controller_;
  ExcitationSettings settings_;
  FourierTrajectory fit_, validation_;
  std::vector<JointArray> start_;  ///< where each arm was on the first tick (model joints)
  std::vector<JointTarget> targets_;
  ExcitationLog log_;
  bool started_ = false;
  double start_time_ = 0;
};

}  // namespace dexmpc
