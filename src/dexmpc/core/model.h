/// \file
/// Owning handles for MuJoCo's model and data, and model loading with clear errors.
#pragma once

#include <memory>
#include <string>

#include <mujoco/mujoco.h>

#include "dexmpc/core/sphere_cylinder_collision.h"

namespace dexmpc {

/// Frees a model and unregisters its sphere-cylinder collider (core/sphere_cylinder_collision.h).
struct ModelDeleter {
  void operator()(mjModel* m) const;
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

/// Loads an MJCF (or MJB) file and gives the model its sphere-cylinder collider. Throws
/// InputError naming the file and MuJoCo's message when it does not exist or does not parse.
/// Installs InstallErrorHandler() first.
ModelPtr LoadModel(const std::string& path, SphereCylinderCollider collider = SphereCylinderCollider::kAnalytic);

/// A copy of a model (mj_copyModel), for threads that change it (e.g. base poses), with the
/// source's sphere-cylinder collider.
ModelPtr CopyModel(const mjModel* m);

DataPtr MakeData(const mjModel* m);

/// Makes MuJoCo's fatal errors (mju_error) throw std::runtime_error instead of exiting the
/// process. Idempotent.
void InstallErrorHandler();

/// The id of a named element, or throws InputError(file, `"<type name=\"...\">"`, "not found").
int RequireId(const mjModel* m, mjtObj type, const std::string& name, const std::string& file);

}  // namespace dexmpc
