/// \file
/// The low-level PD position controller of one arm, run at the robot rate (~1 kHz).
///
/// The plan gives desired model-joint positions, velocities and (optionally) torques; they are
/// transformed to Phantom joints and compared with the encoder angles and velocities of an
/// EncoderFilter (encoder_filter.h: the calibration, finite differences, a low-pass at
/// velocity_cutoff_hz):
/// ```
///   τp = Kp (p_des - p) + Kd (ṗ_des - ṗ) + feedforward_scale * Tᵀ τm_plan,   Kp = kp_ratio * Kd
/// ```
/// The output is a MotorCommand in the Phantom convention, stamped with the encoder sample's time.
/// It does not saturate: the driver does (and adds its safety terms). No allocation.
#pragma once

#include <vector>

#include "dexmpc/core/arm_joints.h"
#include "dexmpc/core/platform.h"
#include "dexmpc/robot/encoder_filter.h"
#include "dexmpc/robot/encoder_model.h"
#include "dexmpc/robot/robot.h"

namespace dexmpc {

struct PdSettings {
  /// derivative gain at each Phantom joint (N m s/rad); the shin's is smaller because its inertia
  /// (~2.5e-4 kg m²) is a seventh of the yaw's and thigh's (~1.5e-3 - 1.8e-3 kg m²)
  JointArray kd = {0.6, 0.6, 0.15};
  double kp_ratio = 10;               ///< Kp = kp_ratio * Kd per joint (1/s)
  double velocity_cutoff_hz = 100;    ///< low-pass on the encoder finite differences; <= 0: none
  double feedforward_scale = 0;       ///< fraction of the plan's torque added to the PD torque
  ArmCalibration calibration = Premium10Calibration();  ///< nominal encoder calibration
};

/// The defaults for a Phantom model: its nominal calibration, and for the Premium 1.5 Kd 0.9 /
/// 0.9 / 0.18 for its heavier links.
PdSettings NominalPdSettings(PhantomModel model);
/// Those of each arm of a model, in order.
std::vector<PdSettings> NominalPdSettings(const std::vector<ModelArm>& arms);

/// The fraction of the plan's contact torques that the controllers add to their PD torques unless
/// told otherwise (docs/robot.md, "contact-force feedforward"): with the PD's own push towards the
/// plan's fingertips, which the soft planning contacts put inside the object, the whole of them
/// squeezes the stiff world object harder than planned.
inline constexpr double kDefaultContactFeedforward = 0.8;

/// The plan's values for an arm at the current time, in the model convention.
struct JointTarget {
  JointArray position{};  ///< rad
  JointArray velocity{};  ///< rad/s
  JointArray torque{};    ///< N m, the plan's joint torques (model convention)
};

class PdController {
 public:
  /// Throws std::invalid_argument for negative gains or a non-positive cable ratio.
  explicit PdController(const PdSettings& settings = {});

  /// Updates the estimates from a sample and returns the command for the target. A sample whose
  /// time is not after the previous one's is not differentiated again (the estimates are kept);
  /// the first sample after construction or Reset() gives zero velocity.
  MotorCommand Update(const EncoderSample& sample, const JointTarget& target);

  /// Updates the estimates from a sample without a command: an Update with the same sample then
  /// keeps them (it is not differentiated again).
  void Decode(const EncoderSample& sample) { encoders_.Add(sample); }

  /// Forgets the previous sample and the velocity estimate.
  void Reset();

  /// The latest estimates, Phantom convention.
  const JointArray& angles() const { return encoders_.angles(); }
  const JointArray& velocities() const { return encoders_.velocities(); }
  /// The same in the model convention, for estimators and logs.
  JointArray model_angles() const;
  JointArray model_velocities() const;

  bool has_sample() const { return encoders_.has_sample(); }
  const PdSettings& settings() const { return settings_; }

 private:
  PdSettings settings_;
  EncoderFilter encoders_;
};

}  // namespace dexmpc
