/// \file
/// Kinematic calibration from an exploration run: per arm, the encoders' jig offsets and cable
/// ratio scales, the fingertip marker's position in the shin's frame and the turntable's mounting
/// on its base, fitted to the fingertip marker as the motion capture saw it; and the motion
/// capture's delay, shared by all arms, fitted alongside or given.
///
/// The steps:
///   1. the bases: each base marker is found in every frame near where the model puts it, and the
///      base's pose is the rigid fit (procrustes.h) of their mean positions;
///   2. labeling: in each frame, an arm's fingertip marker is the point nearest its prediction
///      (encoders interpolated at arrival - latency, through the current parameters), if within
///      the gate and no other arm's prediction is near (first with the nominal parameters and a
///      wide gate, then again with the first fit's and a narrow one);
///   3. Ceres (Levenberg-Marquardt, automatic derivatives through ShinPointInWorld and the
///      encoder interpolation, a Huber loss) minimizes the distance from the predicted to the
///      seen marker over the run but its last part;
///   4. ceres::Covariance gives each parameter's standard deviation (scaled by each arm's
///      residual variance); the last part of the run (validation_fraction) gives the fingertip
///      error the fit did not see.
///
/// What the run cannot separate is held fixed and said in `fixed`: the shin's encoder offset (the
/// same motion as the marker turning about the shin's axis), the base's yaw (the yaw encoder's
/// offset), the fingertip's orientation (one marker does not show it); a joint that barely moved
/// keeps its nominal ratio, with a warning.
#pragma once

#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "dexmpc/calibration/exploration_recorder.h"
#include "dexmpc/calibration/kinematic_calibration.h"
#include "dexmpc/robot/encoder_model.h"

namespace dexmpc {

struct KinematicFitSettings {
  bool fit_latency = true;       ///< fit the mocap's delay (else hold initial_latency)
  double initial_latency = 0.011;  ///< s
  double validation_fraction = 0.2;  ///< the last part of the sweep, kept out of the fit
  double first_gate = 0.02;      ///< labeling with the nominal parameters (m)
  double final_gate = 0.004;     ///< labeling with the first fit's (m)
  double separation = 0.03;      ///< no label for an arm whose prediction is this near another's (m)
  double base_marker_gate = 0.01;  ///< a base marker is looked for this near the model's (m)
  double robust_scale = 0.001;   ///< Huber loss scale (m)
  int max_iterations = 20;       ///< per pass
  double min_joint_motion = 0.2;  ///< rad over the fitted part; less: the joint's ratio is held
  int min_observations = 600;    ///< fitted observations an arm needs
  int threads = 2;
};

/// nominal: each arm's nominal encoder calibration (the one the run was recorded with). Throws
/// InputError naming the arm and the problem when the log cannot be fitted: no frames or samples,
/// a run too short, a fingertip marker seen too rarely.
/// planning: the planning model, `platform` its arms (their file names the result's model).
KinematicCalibration FitKinematics(const mjModel* planning, const Platform& platform, const ExplorationLog& log,
                                   const std::vector<ArmCalibration>& nominal, const KinematicFitSettings& settings = {});

}  // namespace dexmpc
