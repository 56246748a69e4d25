/// \file
/// Encoder counts <-> joint angles with a nominal calibration.
///
/// A Phantom joint is driven by a capstan cable from a motor whose optical encoder has `lines`
/// cycles per motor revolution, decoded in quadrature (x4). At the joint:
/// ```
///   counts per radian = lines * quadrature / (2π) * cable_ratio
///   angle = (counts - zero_counts + 1/2) / counts_per_radian  (Phantom convention, rad; the
///                                                             middle of the count)
/// ```
/// The defaults: 1024 lines x 4 and cable ratio 10 for the Premium 1.0 arms (6519 counts/rad,
/// 1.53e-4 rad/count); 13.3 / 11.2 / 11.2 for the Premium 1.5 (8670 / 7301 / 7301 counts/rad,
/// 1.15e-4 / 1.37e-4 rad/count).
#pragma once

#include "dexmpc/core/arm_joints.h"
#include "dexmpc/core/phantom_model.h"
#include "dexmpc/core/platform.h"

#include <array>
#include <vector>

namespace dexmpc {

struct EncoderCalibration {
  double lines = 1024;       ///< encoder cycles per motor revolution
  double quadrature = 4;     ///< counts per cycle (x4 decoding)
  double cable_ratio = 10;   ///< motor revolutions per joint revolution
  double zero_counts = 0;    ///< the count at joint angle 0 (Phantom convention)

  double CountsPerRadian() const;
};

using ArmCalibration = std::array<EncoderCalibration, kArmJoints>;

/// Nominal calibrations of the two Phantom models on the platform.
ArmCalibration Premium10Calibration();  ///< cable ratios 10 / 10 / 10
ArmCalibration Premium15Calibration();  ///< cable ratios 13.3 / 11.2 / 11.2

/// The nominal calibration of a Phantom model. On the paper's platform arms 0-2 are Premium 1.0
/// and arm 3 a Premium 1.5; a model file says which each of its arms is (core/platform.h).
ArmCalibration NominalCalibration(PhantomModel model);

/// The nominal encoder calibration of each arm, by its Phantom model.
std::vector<ArmCalibration> NominalCalibrations(const std::vector<ModelArm>& arms);

/// The jig pose (Phantom joints, rad): where an arm is held, by hand on its jig, when its driver
/// zeroes the encoders, so that a nominal calibration reads these angles there. Model joints
/// (0, 0.4, 2.0): the thigh 23 degrees up, the shin 115 degrees down from it.
JointArray PhantomJigPose();

/// The joint torque a Phantom's motors can give (N m, Phantom joints): the Maxon RE25's peak
/// torque, 0.129 N m, times the nominal cable ratio (1.29 / 1.29 / 1.29 for a Premium 1.0,
/// 1.72 / 1.44 / 1.44 for a 1.5).
inline constexpr double kPhantomMotorPeakTorque = 0.129;
JointArray PhantomTorqueLimit(PhantomModel model);

/// The angle (rad) a count stands for: the middle of the count,
/// ```
///   (counts - zero_counts + 1/2) / counts_per_radian.
/// ```
/// An encoder floors (AngleToCounts), so the true angle lies in [edge, edge + 1 count); the middle
/// is the unbiased estimate (the edge would read half a count low on average) and its error is
/// within half a count. This is the one decoding: the run-time filter (encoder_filter.h) and the
/// calibrations (calibration/) all read counts through it, so a calibration fitted to these angles
/// decodes what the controller reads.
double CountsToAngle(int32_t counts, const EncoderCalibration& calibration);

/// The count an encoder shows at an angle: floor(angle * counts_per_radian + zero_counts), i.e.
/// the last edge passed. Saturates at the int32 range; a non-finite result gives 0.
int32_t AngleToCounts(double angle, const EncoderCalibration& calibration);

JointArray CountsToAngles(const CountArray& counts, const ArmCalibration& calibration);
CountArray AnglesToCounts(const JointArray& angles, const ArmCalibration& calibration);

}  // namespace dexmpc
