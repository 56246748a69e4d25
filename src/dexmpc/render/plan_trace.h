/// \file
/// A translucent trace of a plan: where the planner expects the object centre and the four
/// fingertips to be on each knot of a Policy, plus the target, as extra geoms of an mjvScene.
///
/// The positions come from mj_kinematics on a scratch mjData of the *planning* model, one knot
/// state at a time, so the trace shows the planner's own prediction (not the world's).
///
/// ```
///   PlanTrace trace(planning_model);
///   trace.Update(policy);                         // when a new plan arrives
///   mjv_updateScene(world, d, &opt, &pert, &cam, mjCAT_ALL, &scene);
///   trace.AddTo(&scene);                          // every frame, after mjv_updateScene
/// ```
#pragma once

#include <array>
#include <vector>

#include <mujoco/mujoco.h>

#include "dexmpc/core/model.h"
#include "dexmpc/core/platform.h"

namespace dexmpc {

class Policy;

struct PlanTraceSettings {
  int max_knots = 256;           ///< knots kept without allocating (more: grows once, then kept)
  bool spheres = true;           ///< a small sphere per point and knot
  bool lines = true;             ///< a line segment per point between consecutive knots
  double sphere_radius = 0.004;  ///< of the knot spheres (m)
  double line_width = 3.0;       ///< of the segments (pixels; mjGEOM_LINE)
  double target_radius = 0.012;  ///< of the target marker, a sphere (m); 0: no marker
  float object_rgba[4] = {1.0f, 0.85f, 0.2f, 0.6f};  ///< the object centre's trace (yellow)
  float tip_rgba[4] = {0.3f, 0.85f, 1.0f, 0.6f};     ///< the fingertips' traces (light blue)
  float target_rgba[4] = {0.1f, 0.9f, 0.2f, 0.35f};  ///< the target marker (green)
};

class PlanTrace {
 public:
  /// The traced points of the planning model m (its platform: `platform`): the object's site
  /// object_center, each arm's site arm{i}_tip, and the target (optional: no marker without it).
  /// m must outlive the trace and be the model the planner uses (e.g. after base calibration).
  /// Throws InputError when the object, its centre site or the arms are missing.
  PlanTrace(const mjModel* m, const Platform& platform, const PlanTraceSettings& settings = {});

  /// The traced points: the object centre, then each arm's fingertip.
  int num_points() const { return static_cast<int>(sites_.size()); }

  /// Computes the trace of policy's knot states (its states() on knots 0..horizon()), and the
  /// target at target_pos (world frame), or, when target_pos is null, where the planning model
  /// puts the target. An empty policy clears the trace. Throws std::invalid_argument when the
  /// policy's state size does not match the model. Allocation-free up to max_knots knots.
  void Update(const Policy& policy, const double* target_pos = nullptr);

  /// The same from knots states of StateDim(m) values each, back to back.
  void Update(const double* states, int knots, const double* target_pos = nullptr);

  void Clear();  ///< no trace, no marker

  /// Appends the trace's geoms to scene (category mjCAT_DECOR, translucent). Stops when the
  /// scene is full. Returns the number added. No allocation.
  int AddTo(mjvScene* scene) const;

  /// The number of geoms AddTo adds to a scene with room: per knot num_points() spheres, per pair
  /// of consecutive knots num_points() segments, and 1 target marker, as enabled by the settings.
  int GeomCount() const;

  int knots() const { return knots_; }
  /// The traced point (0: object centre, 1 + i: arm i's fingertip) on a knot, world frame.
  const double* point(int knot, int index) const { return &points_[3 * (knot * num_points() + index)]; }
  const double* target() const { return target_.data(); }

 private:
  const mjModel* model_;
  const PlanTraceSettings settings_;
  DataPtr data_;  // the scratch data of the planning model
  std::vector<int> sites_;  // object_center, then arm{i}_tip
  int target_body_ = -1;  // -1: no target body in the model
  std::array<double, 3> target_default_{};
  std::array<double, 3> target_{};
  bool has_target_ = false;
  int knots_ = 0;
  std::vector<double> points_;  // knots x num_points() x 3
};

}  // namespace dexmpc
