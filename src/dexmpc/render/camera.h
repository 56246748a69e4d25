/// \file
/// A free camera's placement, shared by the offscreen renderer and the viewer.
#pragma once

#include <mujoco/mujoco.h>

namespace dexmpc {

/// The default frames the lift: the object at the origin and the four arms within ~0.3 m of it.
struct CameraSettings {
  double lookat[3] = {0.0, 0.0, 0.08};  ///< the point looked at, world frame (m)
  double distance = 0.8;                ///< from the camera to lookat (m)
  double azimuth = 135.0;               ///< about the world z axis (degrees; MuJoCo's convention)
  double elevation = -28.0;             ///< above (positive) or below the horizon (degrees)
};

/// Sets cam to a free camera placed by settings.
void ApplyCamera(const CameraSettings& settings, mjvCamera* cam);

}  // namespace dexmpc
