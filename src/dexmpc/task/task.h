/// \file
/// A task: the planning model with its platform, the cost declared in it, and the world model it
/// names.
#pragma once

#include <string>

#include "dexmpc/core/model.h"
#include "dexmpc/core/platform.h"
#include "dexmpc/task/cost.h"

namespace dexmpc {

struct Task {
  std::string path;        ///< the task file
  ModelPtr model;          ///< the planning model (the task file itself)
  Platform platform;       ///< the model's arms, object and target (core/platform.h)
  Cost cost;
  std::string world_path;  ///< `<text name="task:world">`, relative to the task file; else the task
  std::string keyframe;    ///< `<text name="task:keyframe">`: the initial state's keyframe; else 0
  /// `<text name="task:calibration">`: a kinematic calibration file (docs/calibration.md), relative
  /// to the task file; empty: none. Loading it is the caller's (LoadTask only checks it exists).
  std::string calibration_path;

  /// The initial state: the keyframe named by task:keyframe, or the model's first keyframe, or
  /// qpos0 at rest. Writes StateDim(model) values.
  void InitialState(double* x) const;
};

/// Loads a task file; its model collides spheres with cylinders as `collider` says
/// (core/sphere_cylinder_collision.h). Throws InputError naming the file, the element and the
/// problem.
Task LoadTask(const std::string& path, SphereCylinderCollider collider = SphereCylinderCollider::kAnalytic);

/// Resolves `relative` against the folder of `file` (absolute paths are kept).
std::string ResolveBeside(const std::string& file, const std::string& relative);

}  // namespace dexmpc
