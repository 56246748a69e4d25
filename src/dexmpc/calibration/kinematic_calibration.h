/// \file
/// A kinematic calibration of the Phantom arms: what `dexmpc calibrate kinematics` finds and what
/// the controller side loads (the file format: docs/calibration.md).
///
/// Per arm, in the Phantom convention, with the encoders zeroed on the jig (PhantomJigPose):
/// ```
///   p_true = jig + encoder_offset + (p_read - jig) / ratio_scale
/// ```
/// where p_read is the nominal decoding of the counts and ratio_scale the true cable ratio over
/// the nominal one. The fingertip marker and the fingertip's sphere are points in the shin's
/// frame; the base correction moves the turntable against its base (arm_chain.h).
///
/// Loading it changes two things: the encoder decoding (EncoderCalibrationFor: the same formula as
/// an EncoderCalibration, so the PD controller and the estimator decode calibrated angles with no
/// extra code) and the planning model: its fingertip geometry, its turntable mounting and its
/// links' gravity (ApplyToModel).
///
/// A dynamics calibration (`dexmpc calibrate dynamics`, calibration/dynamics_fit.h) is a file of
/// its own beside the kinematic one, which it names: the arms' identified dynamic parameters.
/// --calibration takes either; ReadCalibration reads both parts of a dynamics file.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "dexmpc/robot/arm_dynamics.h"

#include "dexmpc/robot/arm_gravity.h"
#include "dexmpc/core/arm_joints.h"
#include "dexmpc/core/platform.h"
#include "dexmpc/robot/encoder_model.h"

namespace dexmpc {

struct ArmKinematicCalibration {
  std::string name;  ///< arm{i}: must match the model's arm
  JointArray jig{};  ///< where the encoders were zeroed (Phantom joints, rad)
  JointArray encoder_offset{}, encoder_offset_std{};  ///< rad
  JointArray ratio_scale = {1, 1, 1}, ratio_scale_std{};
  Eigen::Vector3d tip_marker = Eigen::Vector3d::Zero(), tip_marker_std = Eigen::Vector3d::Zero();  ///< shin frame (m)
  Eigen::Vector3d fingertip = Eigen::Vector3d::Zero();  ///< the sphere's centre, shin frame (m)
  Eigen::Vector3d base_offset = Eigen::Vector3d::Zero(), base_offset_std = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector2d base_tilt = Eigen::Vector2d::Zero(), base_tilt_std = Eigen::Vector2d::Zero();  ///< rad (x, y)
  /// the links' gravity beyond the planning model's (robot/arm_gravity.h; kg m), and the fit's
  /// torque residual (N m)
  ArmGravityMoments gravity_moment{}, gravity_moment_std{};
  double gravity_residual_rms = 0;
  /// the fit
  double residual_rms = 0;     ///< over the fitted observations (m)
  /// on the part of the run the fit did not see: the marker's error as seen (3-D RMS and largest,
  /// the motion capture's noise included), that noise (from consecutive frames) and the error
  /// without it, sqrt(rms² - noise²): the kinematic error (m)
  double validation_rms = 0, validation_max = 0;
  double validation_noise = 0, validation_kinematic_rms = 0;
  double nominal_validation_rms = 0;  ///< validation_rms of the nominal parameters: the error before (m)
  int fit_observations = 0, validation_observations = 0;
  int outliers = 0;            ///< fitted observations beyond 3 robust scales
  std::vector<std::string> fixed;     ///< parameters held at their nominal value, and why
  std::vector<std::string> warnings;  ///< what the run could not determine
};

struct KinematicCalibration {
  std::string model;          ///< the planning model it was fitted for (informative)
  double mocap_latency = 0;   ///< the motion capture's delay behind the encoders (s)
  double mocap_latency_std = 0;
  bool latency_fitted = false;  ///< fitted alongside (else given)
  int iterations = 0;         ///< Levenberg-Marquardt iterations, all passes
  std::vector<ArmKinematicCalibration> arms;

  /// The arm of that name, or nullptr.
  const ArmKinematicCalibration* arm(const std::string& name) const;
};

/// The decoding of an arm's encoders that gives calibrated angles: nominal with the ratio scale
/// and the offset folded into cable_ratio and zero_counts.
ArmCalibration EncoderCalibrationFor(const ArmCalibration& nominal, const ArmKinematicCalibration& arm);

/// Per arm of a model, by name: its nominal calibration (by its Phantom model) with the
/// calibration applied. Throws InputError (naming `path`) when the calibration's arms are not the
/// model's.
std::vector<ArmCalibration> EncoderCalibrations(const KinematicCalibration& calibration, const std::vector<ModelArm>& arms,
                                                const std::string& path);

/// Writes the fingertips (geom and site arm{i}_tip, site arm{i}_tip_marker), the turntables'
/// mounting (body_pos, body_quat of arm{i}_turntable) and the links' gravity moments (their
/// centres of mass: AddArmGravityMoments) into a model whose arms are the calibration's, e.g. a
/// task's planning model before a planner copies it. Once, to a model as loaded: the mounting and
/// the moments are taken against the model's own. Throws InputError naming
/// `path` (the calibration file) when an arm of either is missing from the other. `platform`: m's
/// (or that of the model m is a copy of).
void ApplyToModel(const KinematicCalibration& calibration, mjModel* m, const Platform& platform, const std::string& path);

/// The physical bounds of a calibration's values, which the reader holds every file to: what a
/// zeroing on the jig (the hidden errors are within 2 deg), a cable (2 %), a fingertip's mounting
/// (3 mm) and a base's can be off by, with wide room; a point of the shin frame lies within the
/// shin's reach.
struct CalibrationBounds {
  double encoder_offset_deg = 10;  ///< |offset|, and its std
  double ratio_scale_error = 0.2;  ///< |scale - 1|, and its std
  double shin_point_mm = 300;      ///< |coordinate| of the tip marker and the fingertip, shin frame
  double tip_error_mm = 50;        ///< the tip marker's std
  double base_offset_mm = 50;      ///< |coordinate| of a base's offset, and its std
  double base_tilt_deg = 10;       ///< |tilt|, and its std
};
inline constexpr CalibrationBounds kCalibrationBounds;

/// The calibration was fitted for the planning model `platform` was read from: its `model` names
/// the same file (the file's name and its folder's; the checkout may have moved). Throws
/// InputError(path, "model", ...) otherwise.
void CheckCalibrationModel(const KinematicCalibration& calibration, const Platform& platform, const std::string& path);

/// The file (TOML). Write throws InputError when the file cannot be written; Read throws
/// InputError naming the file, the key and the problem (a syntax error with its line, a missing or
/// mistyped key, a value out of range or outside kCalibrationBounds, an unknown format version).
void WriteKinematicCalibration(const std::string& path, const KinematicCalibration& calibration);
KinematicCalibration ReadKinematicCalibration(const std::string& path);

/// One arm's identified dynamics: its base parameters (calibration/dynamics_fit.h), each named by
/// the parameter of robot/arm_dynamics.h it is kept as, with what is folded into it.
struct ArmDynamicsCalibration {
  std::string name;
  std::vector<std::string> parameters;   ///< ArmDynamicsParameterName of each
  std::vector<std::string> definitions;  ///< "thigh.armature + thigh.Iyy", informative
  std::vector<double> value, std;        ///< SI: kg, kg m, kg m^2, N m s/rad, N m
  JointArray variance_explained{};       ///< on the held-back trajectory, per model joint
  JointArray validation_rms{}, fit_rms{};  ///< N m
  int fit_samples = 0, validation_samples = 0;

  /// A parameter vector with these values (the others 0): the torques of the identified model
  /// (ComputeArmDynamicsRegressor times it).
  ArmDynamicsParameters Parameters() const;
};

struct DynamicsCalibration {
  std::string model;                  ///< the task it was measured for (informative)
  std::string kinematic_calibration;  ///< the file whose decoding the run used, relative to this one; "": none
  double period = 0;                  ///< the excitation's period (s)
  std::vector<ArmDynamicsCalibration> arms;

  const ArmDynamicsCalibration* arm(const std::string& name) const;
};

/// The file (TOML, docs/calibration.md), `kind = "dynamics"`: errors as the kinematic file's, and an
/// unknown parameter name, lists of different lengths or a parameter named twice.
void WriteDynamicsCalibration(const std::string& path, const DynamicsCalibration& calibration);
DynamicsCalibration ReadDynamicsCalibration(const std::string& path);

/// Writes the arms' identified gravity into a model, after the kinematic calibration if there is
/// one: the links' gravity moments (AddArmGravityMoments) that make m's gravity torques those of
/// the identified parameters, the crank's included (it turns with the shin's angle, as a moment
/// of the shin does), fitted over poses drawn across each arm's joint ranges. The moments replace,
/// in effect, the kinematic calibration's still-pose ones, which the joints' Coulomb friction
/// biases; the held object's mass is read against these torques (estimation/held_object_mass.h).
/// The model's inertia, armature and damping are left as they are. Throws InputError naming
/// `path` when an arm of the platform is not in the calibration, or a link is massless.
void ApplyIdentifiedGravity(const DynamicsCalibration& calibration, mjModel* m, const Platform& platform,
                            const std::string& path);

/// What --calibration loads: a kinematic file, or a dynamics file with the kinematic file it names
/// (relative to the dynamics file; none when it names none).
struct Calibration {
  std::optional<KinematicCalibration> kinematic;
  std::string kinematic_path;  ///< where it was read from ("": none)
  std::optional<DynamicsCalibration> dynamics;
};
Calibration ReadCalibration(const std::string& path);

}  // namespace dexmpc
