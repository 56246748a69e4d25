/// \file
/// The arms' gravity beyond the planning model's (robot/arm_gravity.h), fitted on the exploration
/// run's still poses (calibration/exploration.h, part 4). Held still, an arm's PD torque is what
/// holds it against gravity; averaged over each pose's window (the PD's torque is noisy from tick to
/// tick), less the model's own gravity torques, it is regressed on Y(q) by linear least squares:
/// three joints at each of the poses for four moments.
#pragma once

#include <vector>

#include <mujoco/mujoco.h>

#include "dexmpc/calibration/exploration_recorder.h"
#include "dexmpc/robot/arm_gravity.h"
#include "dexmpc/core/platform.h"
#include "dexmpc/robot/encoder_model.h"

namespace dexmpc {

struct ArmGravityFit {
  ArmGravityMoments moments{};
  ArmGravityMoments moments_std{};  ///< from the residuals' variance
  double residual_rms = 0;          ///< of the poses' torques about the fit (N m)
  int poses = 0;
};

/// Per arm of `arms` (the arms of m, the planning model with the kinematic calibration applied):
/// the fit over log.still's windows, the encoders decoded with the arm's calibration, leaving out
/// poses within 0.2 rad of a joint's range end (the arm may lean on its stop, which the torques do
/// not show). An arm with fewer than kMinStillPoses such poses gets no fit (zero moments, `poses`
/// says how many). Throws InputError when the log has no torques for every arm.
inline constexpr int kMinStillPoses = 3;
std::vector<ArmGravityFit> FitArmGravity(const mjModel* m, const std::vector<ModelArm>& arms, const ExplorationLog& log,
                                         const std::vector<ArmCalibration>& encoders);

}  // namespace dexmpc
