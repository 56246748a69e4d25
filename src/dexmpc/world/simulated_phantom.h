/// \file
/// The simulated Phantom drivers: the Robot interface on the world model, for all its arms.
///
/// Sensing (Sense): the true model joint angles are transformed to the Phantom convention and read
/// by encoders with hidden errors, known only to the world (zero offsets and cable-ratio errors
/// against the nominal calibration the controller uses), quantized by floor, and latched with the
/// world time every sample_period.
///
/// Actuation (Actuate), per arm, each world step, in this order (Phantom convention unless said):
///   1. the newest command, or, when it is older than watchdog_timeout (or there is none yet),
///      watchdog damping τ = -b ṗ that brings the arm to rest;
///   2. saturation at the arm's torque limit (PhantomTorqueLimit, with its hidden error);
///   3. velocity limit: on a joint faster than velocity_limit, torque that would speed it up
///      further is dropped and damping on the excess speed is added;
///   4. soft virtual limits (model convention, where the hard joint ranges are): inside
///      soft_limit_margin of a range end, torque towards the end is scaled down to zero at the
///      end, and a spring and a damper (the damper only when moving towards the end) push back;
///   5. saturation at the torque limit again (the motors can do no more), then the model torques
///      τm = T⁻ᵀ τp go to the world's motors.
///
/// The safety terms use the true joint state (the simulation's stand-in for the firmware's own
/// encoder readings, which differ by the hidden errors only).
///
/// A world step is: Sense(); the controller reads and sends; Actuate(); world.Step(). Nothing
/// waits for wall-clock time. No allocation after construction.
#pragma once

#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "dexmpc/core/arm_joints.h"
#include "dexmpc/robot/encoder_model.h"
#include "dexmpc/robot/robot.h"
#include "dexmpc/world/simulated_world.h"

namespace dexmpc {

/// The kinematic errors of one arm that only the world knows (docs/calibration.md).
///
/// Encoders: the driver zeroes them with the arm held on its jig (PhantomJigPose), by hand, so the
/// arm is really at jig + jig_error there; the cables' true ratios are nominal * (1 + error). The
/// nominal calibration then reads
/// ```
///   p_read = jig + (p_true - jig - jig_error) * (1 + cable_ratio_error)      (Phantom joints)
/// ```
/// Fingertip: the fingertip (its sphere and its marker) is mounted displaced by tip_offset and
/// rotated by tip_rotation about the sphere's nominal centre, in the shin's frame. The world
/// model's fingertip geom, tip site and tip marker carry it; the planning model does not.
/// Dynamics: the arm's links, rotors, friction and motors deviate from the nominal Phantom's
/// (world_variation.h); the driver's constructor gives the world model's arm these dynamics.
struct HiddenErrors {
  JointArray jig_error{};          ///< rad, Phantom joints
  JointArray cable_ratio_error{};  ///< relative
  Eigen::Vector3d tip_offset = Eigen::Vector3d::Zero();    ///< m, shin frame
  Eigen::Vector3d tip_rotation = Eigen::Vector3d::Zero();  ///< rotation vector (rad), shin frame
  ArmDynamicsErrors dynamics;
};

/// Bounds of drawn hidden errors: encoder errors uniform in [-bound, bound] per joint; the tip's
/// offset and rotation with a uniform direction and a length uniform in [0, bound].
struct HiddenErrorBounds {
  double jig_error = 2.0 * std::numbers::pi / 180;     ///< rad
  double cable_ratio_error = 0.02;                      ///< relative
  double tip_offset = 0.003;                            ///< m
  double tip_rotation = 3.0 * std::numbers::pi / 180;  ///< rad
  ArmDynamicsErrorBounds dynamics;
};

/// An arm's kinematic errors, drawn from rng.
HiddenErrors RandomHiddenErrors(std::mt19937* rng, const HiddenErrorBounds& bounds);
/// An arm's dynamics errors, drawn from rng. The driver draws them after every arm's kinematic
/// errors, so that a seed's kinematic errors do not depend on the dynamics' draw.
ArmDynamicsErrors RandomDynamicsErrors(std::mt19937* rng, const ArmDynamicsErrorBounds& bounds);

/// The calibration the encoders really have after zeroing on the jig: decoding a count with it
/// gives the true angle.
ArmCalibration TrueCalibration(const ArmCalibration& nominal, const HiddenErrors& errors, const JointArray& jig);

struct SimulatedPhantomSettings {
  double sample_period = 0.001;  ///< encoder sampling period (s); rounded to whole world steps
  /// nominal calibration per arm; empty: each arm's NominalCalibration
  std::vector<ArmCalibration> calibration;
  JointArray jig = PhantomJigPose();  ///< where the encoders were zeroed (Phantom joints, rad)
  /// hidden errors per arm; empty: drawn (random_hidden_errors) or none
  std::vector<HiddenErrors> hidden_errors;
  bool random_hidden_errors = true;  ///< with hidden_errors empty: draw every arm's from the seed
  uint32_t seed = 1;                 ///< seeds the draw
  HiddenErrorBounds hidden_error_bounds;

  double velocity_limit = 8.0;                 ///< Phantom joint speed beyond which torque is cut (rad/s)
  JointArray velocity_damping = {0.4, 0.4, 0.08};  ///< on the speed beyond the limit (N m s/rad)
  double soft_limit_margin = 0.15;             ///< width of the soft zone inside each joint range (rad)
  double soft_limit_stiffness = 15;            ///< spring in the soft zone (N m/rad)
  JointArray soft_limit_damping = {0.4, 0.4, 0.08};  ///< damper in the soft zone, model joints (N m s/rad)
  double watchdog_timeout = 0.05;              ///< a command older than this is ignored (s)
  /// watchdog damping at each Phantom joint (N m s/rad): strong enough that the arms' residual
  /// gravity (up to 0.016 N m at the thigh, 0.074 at the shin of a Premium 1.5) lets them creep
  /// slowly, and well below the stability bound of damping computed once per step, 2 I / dt (5
  /// for the thigh's ~2.5e-3 kg m², 1.2 for the Premium 1.0's shin, 6.2e-4 kg m²)
  JointArray watchdog_damping = {1.0, 1.0, 0.5};
};

/// What the driver did to an arm on the latest Actuate().
struct ArmDriveStatus {
  bool watchdog = false;         ///< the command was stale (or missing): the arm is being damped
  std::array<bool, kArmJoints> saturated{};         ///< the final torque hit the torque limit
  std::array<bool, kArmJoints> velocity_limited{};  ///< the joint was over velocity_limit
  std::array<bool, kArmJoints> soft_limited{};      ///< the model joint was in a soft zone
  JointArray torque{};           ///< the applied Phantom torques (N m)
  int rejected_commands = 0;     ///< commands with non-finite torques, since construction
};

class SimulatedPhantom : public Robot {
 public:
  /// The world must outlive the driver; the driver mounts the fingertips on it with their hidden
  /// errors (SimulatedWorld::MountFingertip). Throws std::invalid_argument for settings whose
  /// per-arm lists are neither empty nor one per arm, or a non-positive sample period.
  SimulatedPhantom(SimulatedWorld* world, const SimulatedPhantomSettings& settings = {});

  int num_arms() const override { return world_->num_arms(); }
  double time() const override { return world_->time(); }
  double sample_period() const override { return sample_steps_ * world_->timestep(); }
  bool ReadEncoders(int arm, EncoderSample* out) override;
  /// The torques of the last Actuate (status(arm).torque).
  bool ReadAppliedTorques(int arm, JointArray* out) override;
  /// The hand puts the arm on its jig at `angles` + its hidden jig_error, at rest (the world's
  /// arm state is set), and the encoders are zeroed there.
  bool ZeroEncoders(int arm, const JointArray& angles) override;
  void SendCommand(int arm, const MotorCommand& command) override;

  /// Latches every arm's encoders when a sample is due at the world's current time.
  void Sense();
  /// Writes the torques for the coming world step (the sequence in the file comment).
  void Actuate();

  /// Simulation side only: the hidden errors, the true calibration and the latest drive status.
  const HiddenErrors& hidden_errors(int arm) const { return arms_.at(arm).hidden; }
  const ArmCalibration& true_calibration(int arm) const { return arms_.at(arm).true_calibration; }
  const ArmCalibration& nominal_calibration(int arm) const { return arms_.at(arm).nominal; }
  /// the motors' torque limits (N m, Phantom joints): PhantomTorqueLimit with the hidden error
  const JointArray& torque_limit(int arm) const { return arms_.at(arm).torque_limit; }
  const ArmDriveStatus& status(int arm) const { return arms_.at(arm).status; }
  const SimulatedPhantomSettings& settings() const { return settings_; }

 private:
  struct ArmState {
    ArmCalibration nominal;
    HiddenErrors hidden;
    ArmCalibration true_calibration;
    bool has_sample = false;
    EncoderSample sample;
    bool has_command = false;
    MotorCommand command;
    double command_stamp = 0;  // min(command.time, time of receipt): what the watchdog ages
    ArmDriveStatus status;
    JointArray range_low{}, range_high{};  // model joint ranges (rad)
    std::array<bool, kArmJoints> limited{};
    JointArray torque_limit{};
  };
  JointArray Drive(int arm);

  SimulatedWorld* world_;
  SimulatedPhantomSettings settings_;
  int sample_steps_ = 1;           // world steps per encoder sample
  int64_t last_sample_step_ = -1;  // the world step of the latest sample
  std::vector<ArmState> arms_;
};

}  // namespace dexmpc
