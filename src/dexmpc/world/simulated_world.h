/// \file
/// The stand-in for reality: the world model and its state, stepped at the world's timestep.
///
/// Only simulation-side components (simulated drivers and sensors, scenarios, logs of the truth)
/// use this class; the controller side sees the world only through them. The world owns its own
/// model copy, so that scenarios can move the arms' bases at run time.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "dexmpc/core/model.h"
#include "dexmpc/core/arm_joints.h"
#include "dexmpc/core/platform.h"
#include "dexmpc/world/world_variation.h"

namespace dexmpc {

/// One arm of the world model: its elements (the platform's, core/platform.h) and the model's own
/// fingertip geometry (shin frame), that MountFingertip displaces.
struct WorldArm : ModelArm {
  Eigen::Vector3d nominal_tip_pos = Eigen::Vector3d::Zero();
  Eigen::Vector3d nominal_geom_pos = Eigen::Vector3d::Zero();
  Eigen::Quaterniond nominal_geom_quat = Eigen::Quaterniond::Identity();
  Eigen::Vector3d nominal_marker_pos = Eigen::Vector3d::Zero();
  ArmDynamics nominal_dynamics;  ///< as loaded (world_variation.h)
};

class SimulatedWorld {
 public:
  /// Loads the world model (e.g. models/phantom_lift/world.xml) with its sphere-cylinder collider
  /// (core/sphere_cylinder_collision.h), finds its platform (core/platform.h) and starts from the
  /// keyframe "home" if there is one, else the first keyframe, else qpos0, after applying
  /// `variation` to its model (world_variation.h). Throws InputError when the model does not load,
  /// has no arm, an arm lacks one of its elements, or the variation does not apply.
  explicit SimulatedWorld(const std::string& model_path, const WorldVariation& variation = {},
                          SphereCylinderCollider collider = SphereCylinderCollider::kAnalytic);

  /// Applies `variation` to this world's model from now on (world_variation.h), the state kept: a
  /// scripted change of the held object mid-run. Throws InputError as the constructor does.
  void Vary(const WorldVariation& variation) { ApplyWorldVariation(m_.get(), platform_, variation); }

  /// Back to the initial state (time 0); keeps moved bases; ends pushes.
  void Reset();

  /// Advances one world timestep: applies the pushes in force and the arms' crank gravity
  /// (world_variation.h, CrankGravity, into qfrc_applied at the step's own kinematics), then
  /// integrates (mj_step1, mj_step2).
  void Step();
  /// Advances time by one timestep with everything held where it is (a world that waits for its
  /// experiment to begin: the sensors see it, nothing moves).
  void StandStill();

  double time() const { return d_->time; }
  double timestep() const { return m_->opt.timestep; }
  const std::string& path() const { return path_; }

  const mjModel* model() const { return m_.get(); }
  /// The world model's arms, object and target.
  const Platform& platform() const { return platform_; }
  const mjData* data() const { return d_.get(); }
  /// Mutable access for simulation-side code (e.g. placing the object). After changing positions
  /// call mj_forward(model(), data()) so that derived quantities agree.
  mjData* mutable_data() { return d_.get(); }

  int num_arms() const { return static_cast<int>(arms_.size()); }
  const WorldArm& arm(int i) const { return arms_.at(i); }
  /// The site name of arm i's fingertip marker, for the cameras to see it. Throws InputError
  /// naming this world's file and the arm when it has none (`needed_for` says what wants it).
  std::string TipMarkerName(int i, const std::string& needed_for) const;

  /// An arm's true joint positions and velocities, model convention.
  JointArray ArmPositions(int arm) const;
  JointArray ArmVelocities(int arm) const;

  /// Sets an arm's joint positions and velocities (model convention) and runs mj_forward.
  void SetArmState(int arm, const JointArray& positions, const JointArray& velocities);

  /// The generalized torques of an arm's motors for the next steps (ctrl, model convention, N m);
  /// they stay in force until set again. MuJoCo clamps them to the motors' ctrlrange.
  void SetArmTorques(int arm, const JointArray& torques);

  /// Moves an arm's base: the mocap body arm{i}_base and with it the chain's root
  /// arm{i}_turntable, then mj_forward. A turntable that is a child of the base follows it; one
  /// that is a child of the world gets the pose as its body_pos/body_quat in this world's model.
  /// quat is normalised.
  void MoveBase(int arm, const Eigen::Vector3d& pos, const Eigen::Quaterniond& quat);

  /// An arm's dynamics as the world model now carries them, and as it was loaded.
  ArmDynamics arm_dynamics(int arm) const { return ReadArmDynamics(m_.get(), arms_.at(arm)); }
  /// Gives an arm these dynamics (WriteArmDynamics) from now on, the state kept. Throws InputError
  /// as WriteArmDynamics does.
  void SetArmDynamics(int arm, const ArmDynamics& dynamics);

  /// Mounts an arm's fingertip (its sphere geom, tip site and tip marker) displaced by `offset`
  /// and rotated by the rotation vector `rotation` about the tip site's nominal position, both in
  /// the shin's frame, against the model's own geometry (not cumulative), then mj_forward.
  void MountFingertip(int arm, const Eigen::Vector3d& offset, const Eigen::Vector3d& rotation);

  /// Pushes a body: a force (N) and torque (N m), world frame, at its centre of mass
  /// (xfrc_applied), during the next steps until `duration` seconds have passed. A new push of a
  /// body replaces its previous one; kUntilReplaced: until then.
  static constexpr double kUntilReplaced = std::numeric_limits<double>::infinity();
  void Push(int body, const Eigen::Vector3d& force, const Eigen::Vector3d& torque, double duration);
  bool pushing(int body) const { return pushes_.at(body).active; }

 private:
  struct PushState {
    bool active = false;
    double end_time = 0;
    double wrench[6] = {0, 0, 0, 0, 0, 0};
  };
  void ApplyPushes();

  std::string path_;
  ModelPtr m_;
  Platform platform_;
  DataPtr d_;
  int home_key_ = -1;
  std::vector<WorldArm> arms_;
  std::vector<PushState> pushes_;  // one per body
  int active_pushes_ = 0;
};

}  // namespace dexmpc
