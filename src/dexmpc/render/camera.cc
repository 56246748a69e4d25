#include "dexmpc/render/camera.h"

namespace dexmpc {

void ApplyCamera(const CameraSettings& settings, mjvCamera* cam) {
  mjv_defaultCamera(cam);
  cam->type = mjCAMERA_FREE;
  for (int i = 0; i < 3; ++i) cam->lookat[i] = settings.lookat[i];
  cam->distance = settings.distance;
  cam->azimuth = settings.azimuth;
  cam->elevation = settings.elevation;
}

}  // namespace dexmpc
