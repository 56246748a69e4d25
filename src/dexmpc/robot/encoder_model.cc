#include "dexmpc/robot/encoder_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace dexmpc {

double EncoderCalibration::CountsPerRadian() const {
  return lines * quadrature * cable_ratio / (2 * std::numbers::pi);
}

ArmCalibration Premium10Calibration() {
  ArmCalibration c;
  for (EncoderCalibration& joint : c) joint.cable_ratio = 10.0;
  return c;
}

ArmCalibration Premium15Calibration() {
  ArmCalibration c;
  c[0].cable_ratio = 13.3;
  c[1].cable_ratio = 11.2;
  c[2].cable_ratio = 11.2;
  return c;
}

ArmCalibration NominalCalibration(PhantomModel model) {
  return model == PhantomModel::kPremium15 ? Premium15Calibration() : Premium10Calibration();
}

std::vector<ArmCalibration> NominalCalibrations(const std::vector<ModelArm>& arms) {
  std::vector<ArmCalibration> calibrations;
  for (const ModelArm& arm : arms) calibrations.push_back(NominalCalibration(arm.phantom));
  return calibrations;
}

JointArray PhantomJigPose() { return {0.0, 0.4, 1.6}; }

JointArray PhantomTorqueLimit(PhantomModel model) {
  const ArmCalibration nominal = NominalCalibration(model);
  JointArray limit;
  for (int j = 0; j < kArmJoints; ++j) limit[j] = kPhantomMotorPeakTorque * nominal[j].cable_ratio;
  return limit;
}

double CountsToAngle(int32_t counts, const EncoderCalibration& calibration) {
  return (static_cast<double>(counts) - calibration.zero_counts + 0.5) / calibration.CountsPerRadian();
}

int32_t AngleToCounts(double angle, const EncoderCalibration& calibration) {
  const double counts = std::floor(angle * calibration.CountsPerRadian() + calibration.zero_counts);
  if (!std::isfinite(counts)) return 0;
  constexpr double kLow = std::numeric_limits<int32_t>::min();
  constexpr double kHigh = std::numeric_limits<int32_t>::max();
  return static_cast<int32_t>(std::clamp(counts, kLow, kHigh));
}

JointArray CountsToAngles(const CountArray& counts, const ArmCalibration& calibration) {
  JointArray angles;
  for (int j = 0; j < kArmJoints; ++j) angles[j] = CountsToAngle(counts[j], calibration[j]);
  return angles;
}

CountArray AnglesToCounts(const JointArray& angles, const ArmCalibration& calibration) {
  CountArray counts;
  for (int j = 0; j < kArmJoints; ++j) counts[j] = AngleToCounts(angles[j], calibration[j]);
  return counts;
}

}  // namespace dexmpc
