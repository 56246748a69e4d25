/// \file
/// The plant of the paper's system: the world model stands in for reality, the simulated Phantom
/// drivers read encoders and drive motors, and each arm's robot-rate loop (robot/arm_servo.h, the
/// same as the distributed system's drivers run) tracks the plan's joint positions and velocities.
///
/// The planner sees the arms only through the encoders, and the object and the bases only through
/// the simulated motion capture, both fused by the estimator hub (estimation/state_estimator.h).
/// With estimate = false the object's and bases' true poses are used instead (a diagnostic), and
/// the arms' joints as the servos' encoder filters decode them.
#pragma once

#include <memory>
#include <vector>

#include "dexmpc/calibration/latency_calibration.h"
#include "dexmpc/estimation/state_estimator.h"
#include "dexmpc/experiments/plant.h"
#include "dexmpc/experiments/world_access.h"
#include "dexmpc/robot/arm_servo.h"
#include "dexmpc/robot/pd_controller.h"
#include "dexmpc/task/task.h"
#include "dexmpc/world/simulated_mocap.h"
#include "dexmpc/world/simulated_phantom.h"
#include "dexmpc/world/simulated_world.h"

namespace dexmpc {

struct RobotPlantSettings {
  WorldVariation world;              ///< the world's object and friction against its model's
  /// the world model's fingertip-lip collision (core/sphere_cylinder_collision.h)
  SphereCylinderCollider sphere_cylinder = SphereCylinderCollider::kAnalytic;
  SimulatedPhantomSettings phantom;  ///< the drivers (torque limits, watchdog, hidden errors)
  /// the encoders' decoding per arm, for the PD controllers and the estimator (a kinematic
  /// calibration's EncoderCalibrations); empty: the nominal PlatformCalibration
  std::vector<ArmCalibration> encoder_calibration;
  double pd_gain_scale = 1;          ///< scales Kd (and with it Kp = 10 Kd) of every joint
  /// the robot-rate loop: feedforward, plan blend, setpoint timeout, damping (robot/arm_servo.h)
  ArmServoSettings servo;
  bool estimate = true;              ///< the planner's state from encoders + mocap (else truth)
  SimulatedMocapSettings mocap;      ///< the simulated motion capture (its seed included)
  StateEstimatorSettings estimator;  ///< the estimator hub
  /// When set: record arm 0's encoder-predicted fingertip marker and the mocap frames (with the
  /// first arm's fingertip marker added to the cameras' view) for `dexmpc calibrate latency`.
  std::string latency_log;
};

/// One arm's PD controller as the world plants run it: the platform's gains scaled by
/// pd_gain_scale and the encoders' calibration (the servo composes the feedforward).
PdSettings PlantPdSettings(const RobotPlantSettings& settings, const ModelArm& arm);
/// The estimator's settings with the encoders' calibration.
StateEstimatorSettings PlantEstimatorSettings(const RobotPlantSettings& settings);

/// The settings of a robot without hidden kinematic errors, as if exactly calibrated: for tests and
/// benchmarks of the controller that must not depend on calibration.
RobotPlantSettings ExactlyCalibratedRobot();

class RobotPlant : public Plant {
 public:
  /// world_path: the world model (e.g. the task's task:world). Throws InputError when the world
  /// lacks an arm, a joint or the object that the task's model has.
  RobotPlant(const Task& task, const std::string& world_path, const RobotPlantSettings& settings);
  ~RobotPlant() override;

  double time() const override { return world_.time(); }
  double control_period() const override { return phantom_.sample_period(); }
  void Observe(PlannerState* state) override;
  ObjectParameters identified_object() const override {
    return settings_.estimate ? estimator_.identified_object() : ObjectParameters{};
  }
  void Step(const Policy* policy) override;
  const double* applied_controls() const override { return applied_.data(); }
  bool has_estimator() const override { return settings_.estimate; }
  std::vector<ArmServoReport> servo_reports() const override;
  SimulationAccess* simulation() override { return &access_; }

  SimulatedWorld& world() { return world_; }
  SimulatedPhantom& phantom() { return phantom_; }
  const StateEstimator& estimator() const { return estimator_; }
  /// Writes the latency log, if one was asked for (also done on destruction).
  void WriteLatencyLog();

 private:
  void FeedEstimator();
  // The newest encoder samples into the servos' filters (the true-state path's arms).
  void DecodeArms();

  const mjModel* planning_;  // the planning model: layout of states and policies
  SimulatedWorld world_;
  SimulatedPhantom phantom_;
  std::vector<ModelArm> arms_;  // the planning model's, one per arm of the world
  RobotPlantSettings settings_;
  std::vector<ArmServo> servos_;  // per arm: its robot-rate loop, whose filter decodes its encoders
  SimulatedMocap mocap_;       // world side: sees the world's markers
  StateEstimator estimator_;   // controller side: sees encoders and mocap frames only
  MocapFrame frame_;
  std::unique_ptr<LatencyLogRecorder> latency_recorder_;
  ArmPlan plan_;  // scratch: an arm's plan, made from the policy
  bool has_plan_ = false;
  uint64_t plan_update_ = 0;  // the update of the plan in force
  int object_qpos_ = -1, object_dof_ = -1;  // planning model
  int world_object_qpos_ = -1, world_object_dof_ = -1;
  std::vector<double> applied_;
  SimulatedWorldAccess access_;
};

}  // namespace dexmpc
