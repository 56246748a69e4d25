/// \file
/// The arms' dynamics from an excitation run (docs/calibration.md, "The arms' dynamics").
///
/// Per arm: the encoder angles of each window (a whole number of the trajectories' periods) are
/// averaged over the periods (binned by phase) and fitted by a Fourier series of the period, as
/// Swevers et al. 2007 do with periodic excitation, which gives the joints' velocities and
/// accelerations analytically at every sample. The regressor at every sample and the commanded
/// torque are then averaged over the periods alike and low-passed alike (a shorter Fourier series
/// through both): the same linear filter on both sides keeps tau = Y pi, the Coulomb friction's
/// step at a reversal included, while the encoders' quantization and the PD's torque noise average
/// out. The torques are linear in the arm's 40 parameters
/// (robot/arm_dynamics.h), of which only some combinations act on the joints: the base parameters,
/// found once from the model's kinematics (BaseParameters). They are fitted by weighted least
/// squares on the fit window's filtered period (each joint weighted by its residual's spread),
/// with standard deviations; the validation window, never fitted, measures how much of the torque's
/// variance the fitted model explains per joint, on the torques averaged over its periods by phase.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "dexmpc/calibration/dynamics_excitation.h"
#include "dexmpc/core/platform.h"
#include "dexmpc/robot/arm_dynamics.h"
#include "dexmpc/robot/encoder_model.h"

namespace dexmpc {

/// The identifiable combinations of an arm's parameters. Each base parameter is one of the 40
/// (`kept`, in the order tried: joint parameters, crank, shin, thigh, turntable) plus multiples of
/// those whose torques it cannot be told from (`folded`): base = pi[kept] + folded * pi[dropped].
struct BaseParameters {
  std::vector<int> kept;
  std::vector<int> dropped;
  Eigen::MatrixXd folded;  ///< kept.size() x dropped.size()

  int size() const { return static_cast<int>(kept.size()); }
  /// The base parameters of a full parameter vector.
  Eigen::VectorXd Of(const ArmDynamicsParameters& pi) const;
  /// A full parameter vector with these base parameters (the dropped ones 0): it gives the same
  /// torques as any vector with them.
  ArmDynamicsParameters Full(const Eigen::VectorXd& base) const;
  /// "thigh.armature + thigh.Iyy" and the like (multiples other than 1 written out).
  std::string Definition(int i) const;
};

/// From Y at random states of the arm in m (its kinematics; the state's other arms untouched):
/// a column is kept when it is not, to a relative 1e-7, a combination of those kept before it.
BaseParameters FindBaseParameters(const mjModel* m, const ModelArm& arm, unsigned seed = 1);

struct DynamicsFitSettings {
  int motion_harmonics = 60;   ///< of the period, in the angles' Fourier series (30 Hz at 2 s)
  int filter_harmonics = 25;   ///< the low-pass through the torques and the regressor (12.5 Hz)
  int points_per_period = 400;  ///< where the filtered period is evaluated for the least squares
};

struct ArmDynamicsFit {
  std::string name;
  BaseParameters base;
  Eigen::VectorXd value, std;     ///< the base parameters and their standard deviations
  JointArray variance_explained{};  ///< on the validation window, per model joint (1: all)
  JointArray validation_rms{};      ///< N m, the predicted torque's error there
  JointArray fit_rms{};             ///< N m, on the fitted window
  int fit_samples = 0, validation_samples = 0;  ///< encoder samples in the windows
};

/// Fits every arm of the log. planning: the model whose kinematics the regressor uses (the
/// calibrated planning model), its platform; calibration: per arm, the decoding of the counts (the
/// kinematic calibration's). Throws std::runtime_error naming the arm when a window holds fewer
/// samples than two per motion harmonic.
std::vector<ArmDynamicsFit> FitArmDynamics(const mjModel* planning, const Platform& platform, const ExcitationLog& log,
                                           const std::vector<ArmCalibration>& calibration, const DynamicsFitSettings& settings = {});

}  // namespace dexmpc
