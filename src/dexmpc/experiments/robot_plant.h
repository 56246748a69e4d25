// The plant of the paper's system: the world model stands in for reality, the simulated Phantom
// drivers read encoders and drive motors, and a PD position controller at the robot rate tracks
// the plan's joint positions and velocities.
//
// The planner sees the arms only through the encoders, and the object and the bases only through
// the simulated motion capture, both fused by the estimator hub (estimation/state_estimator.h).
// With estimate = false the object's and bases' true poses are used instead (a diagnostic).
#pragma once

#include <memory>
#include <vector>

#include "dexmpc/calibration/latency_calibration.h"
#include "dexmpc/estimation/state_estimator.h"
#include "dexmpc/experiments/plant.h"
#include "dexmpc/experiments/world_access.h"
#include "dexmpc/robot/encoder_filter.h"
#include "dexmpc/robot/pd_controller.h"
#include "dexmpc/robot/position_controller.h"
#include "dexmpc/task/task.h"
#include "dexmpc/robot/plan_switch_blend.h"
#include "dexmpc/world/simulated_mocap.h"
#include "dexmpc/world/simulated_phantom.h"
#include "dexmpc/world/simulated_world.h"

namespace dexmpc {

struct RobotPlantSettings {
  WorldVariation world;              // the world's object and friction against its model's
  // the world model's fingertip-lip collision (core/sphere_cylinder_collision.h)
  SphereCylinderCollider sphere_cylinder = SphereCylinderCollider::kAnalytic;
  SimulatedPhantomSettings phantom;  // the drivers (torque limits, watchdog, hidden errors)
  // the encoders' decoding per arm, for the PD controllers and the estimator (a kinematic
  // calibration's EncoderCalibrations); empty: the nominal PlatformCalibration
  std::vector<ArmCalibration> encoder_calibration;
  double pd_gain_scale = 1;          // scales Kd (and with it Kp = 10 Kd) of every joint
  double feedforward = 0;            // fraction of the plan's torques added to the PD torques
  // fraction of the plan's contact torques (minus J_cᵀ f_c on the arm joints) added
  double contact_feedforward = kDefaultContactFeedforward;
  // plan switches blended over this fraction of the time the last plan was in force (0: none;
  // robot/plan_switch_blend.h)
  double plan_blend = kDefaultPlanBlend;
  double velocity_cutoff_hz = 30;    // low-pass of the encoder velocities (estimate = false)
  bool estimate = true;              // the planner's state from encoders + mocap (else truth)
  SimulatedMocapSettings mocap;      // the simulated motion capture (its seed included)
  StateEstimatorSettings estimator;  // the estimator hub
  // When set: record arm 0's encoder-predicted fingertip marker and the mocap frames (with the
  // first arm's fingertip marker added to the cameras' view) for `dexmpc calibrate latency`.
  std::string latency_log;
};

// One arm's PD controller as the world plants run it: the platform's gains scaled by
// pd_gain_scale, the encoders' calibration, and the feedforward composed by the plant (its
// targets' torques are added whole: feedforward_scale 1).
PdSettings PlantPdSettings(const RobotPlantSettings& settings, const ModelArm& arm);
// The estimator's settings with the encoders' calibration.
StateEstimatorSettings PlantEstimatorSettings(const RobotPlantSettings& settings);

// The settings of a robot without hidden kinematic errors, as if exactly calibrated: for tests and
// benchmarks of the controller that must not depend on calibration.
RobotPlantSettings ExactlyCalibratedRobot();

class RobotPlant : public Plant {
 public:
  // world_path: the world model (e.g. the task's task:world). Throws InputError when the world
  // lacks an arm, a joint or the object that the task's model has.
  RobotPlant(const Task& task, const std::string& world_path, const RobotPlantSettings& settings);
  ~RobotPlant() override;

  double time() const override { return world_.time(); }
  double control_period() const override { return phantom_.sample_period(); }
  void Observe(PlannerState* state) override;
  void Step(const Policy* policy) override;
  const double* applied_controls() const override { return applied_.data(); }
  bool has_estimator() const override { return settings_.estimate; }
  SimulationAccess* simulation() override { return &access_; }

  SimulatedWorld& world() { return world_; }
  SimulatedPhantom& phantom() { return phantom_; }
  const StateEstimator& estimator() const { return estimator_; }
  // Writes the latency log, if one was asked for (also done on destruction).
  void WriteLatencyLog();

 private:
  void ReadArms();
  void FeedEstimator();

  const mjModel* planning_;  // the planning model: layout of states and policies
  SimulatedWorld world_;
  SimulatedPhantom phantom_;
  std::vector<ModelArm> arms_;  // the planning model's, one per arm of the world
  PositionController controller_;
  RobotPlantSettings settings_;
  SimulatedMocap mocap_;       // world side: sees the world's markers
  StateEstimator estimator_;   // controller side: sees encoders and mocap frames only
  MocapFrame frame_;
  std::unique_ptr<LatencyLogRecorder> latency_recorder_;
  std::vector<JointTarget> targets_;
  std::vector<JointTarget> plan_targets_;  // the plan's own, before blending
  std::vector<PlanSwitchBlend> blends_;
  uint64_t plan_update_ = 0;  // the update of the plan in force
  int object_qpos_ = -1, object_dof_ = -1;  // planning model
  int world_object_qpos_ = -1, world_object_dof_ = -1;
  std::vector<double> plan_qpos_, plan_qvel_, plan_contact_, work_;
  std::vector<double> applied_;
  // the arms as the encoders give them (model convention)
  std::vector<EncoderFilter> arm_encoders_;  // the true-state path's decoding (estimate = false)
  std::vector<JointArray> arm_angles_, arm_velocities_;  // model joints
  SimulatedWorldAccess access_;
};

}  // namespace dexmpc
