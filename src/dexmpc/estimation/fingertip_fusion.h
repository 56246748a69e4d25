/// \file
/// The held object's position from the fingertips: while every fingertip lies on the object's side
/// (between two radii from its estimated axis, within a height band of its centre), the object's
/// position is the fingertips' centroid (the planning model's kinematics of the encoder angles: no
/// delay) plus the cameras' offset from it, low-passed at cutoff_hz:
/// ```
///   offset_k = offset_{k-1} + a (p_camera - centroid - offset_{k-1}),  a = 1 - exp(-2π f_c dt)
///                                                                       (core/low_pass.h)
///   p = centroid + offset_k
/// ```
/// a complementary filter: the fast motion of a held object from the encoders, the slow from the
/// cameras. An offset that jumps by more than max_jump from its low-pass (a fingertip sliding on
/// the object) or a fingertip off the object turns the fusion off (the cameras' position stands)
/// until the next estimate; it restarts from the cameras' offset. Measured in closed loop on the
/// world: docs/estimation.md. The object's axis is taken as vertical (it is held upright).
#pragma once

#include <vector>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "dexmpc/core/model.h"
#include "dexmpc/core/planner_state.h"

namespace dexmpc {

struct FingertipFusionSettings {
  double cutoff_hz = 2;            ///< of the offset's low-pass; <= 0: no fusion
  double contact_min_radius = 0.04;  ///< m, from the object's axis
  double contact_radius = 0.06;      ///< m
  double contact_height = 0.045;     ///< m, above or below the object's centre
  double max_jump = 0.003;           ///< m
};

class FingertipFusion {
 public:
  /// m: the planning model (must outlive this); tip_sites: each arm's fingertip site; object_qpos:
  /// the qpos address of the object's free joint. Throws std::invalid_argument for no sites or a
  /// cutoff that is not positive.
  FingertipFusion(const mjModel* m, std::vector<int> tip_sites, int object_qpos, const FingertipFusionSettings& settings);

  /// At time now, with *state the estimate from the encoders and the cameras: replaces the object's
  /// position by the fusion's when every fingertip is on the object. No allocation.
  void Fuse(double now, PlannerState* state);

  /// Of the last Fuse: every fingertip on the object's side; the position replaced.
  bool tips_on_object() const { return tips_on_object_; }
  bool active() const { return offset_valid_; }

  void Reset();

 private:
  const mjModel* m_;
  FingertipFusionSettings settings_;
  std::vector<int> tip_sites_;
  int object_qpos_;
  DataPtr kinematics_;  // the planning model at the estimated state
  bool tips_on_object_ = false;
  bool offset_valid_ = false;
  double offset_time_ = 0;
  Eigen::Vector3d offset_ = Eigen::Vector3d::Zero();  // object position minus the tips' centroid
};

}  // namespace dexmpc
