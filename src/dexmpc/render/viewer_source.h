/// \file
/// What a Viewer shows and controls: implemented by the closed-loop code (world, agent, planner).
/// The viewer calls every method from its own (the main) thread, once per frame at most:
/// ```
///   ApplyPerturbation, Advance (when running) or single steps, data (copied), AddPlanTrace.
/// ```
#pragma once

#include <string>

#include <mujoco/mujoco.h>

namespace dexmpc {

class ViewerSource {
 public:
  virtual ~ViewerSource() = default;

  /// The world model drawn. The same model for the viewer's lifetime.
  virtual const mjModel* model() const = 0;

  /// The world state to draw: read (copied) by the viewer right after Advance returns.
  virtual const mjData* data() const = 0;

  /// Runs the loop for this much simulated time (s): the wall-clock time since the last frame
  /// scaled by the viewer's real-time factor, or one model timestep for a single step.
  virtual void Advance(double seconds) = 0;

  /// Back to the initial state (backspace).
  virtual void Reset() = 0;

  /// Appends the current plan's trace to scene (e.g. PlanTrace::AddTo); called after the viewer's
  /// mjv_updateScene, every frame. May add nothing.
  virtual void AddPlanTrace(mjvScene* scene) = 0;

  /// Moves the target by (dx, dy, dz), world frame (m) (arrow and page keys).
  virtual void MoveTarget(double dx, double dy, double dz) = 0;

  /// The mouse perturbation, every frame before Advance: perturb.select is the selected body
  /// (0: none), perturb.active the mjtPertBit being applied (0: none). The usual implementation,
  /// on the world data before stepping (and kept while stepping):
  /// ```
  ///   mju_zero(d->xfrc_applied, 6 * m->nbody);
  ///   mjv_applyPerturbPose(m, d, &perturb, 0);  // moves mocap bodies
  ///   mjv_applyPerturbForce(m, d, &perturb);    // pushes dynamic bodies
  /// ```
  virtual void ApplyPerturbation(const mjvPerturb& perturb) = 0;

  /// Text shown in the top-left corner: lines "name  value" (e.g. cost, planner rate, phase
  /// times). A tab separates the name column from the value column.
  virtual std::string Overlay() const = 0;
};

}  // namespace dexmpc
