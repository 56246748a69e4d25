#include "dexmpc/sensors/motion_capture.h"

#include <cmath>

namespace dexmpc {

bool IsFinite(const MocapFrame& frame) {
  if (!std::isfinite(frame.capture_time) || !std::isfinite(frame.arrival_time)) return false;
  for (const Eigen::Vector3d& point : frame.points) {
    if (!point.allFinite()) return false;
  }
  return true;
}

void CopyFrame(const MocapFrame& src, MocapFrame* dst) {
  dst->capture_time = src.capture_time;
  dst->arrival_time = src.arrival_time;
  dst->frame_number = src.frame_number;
  dst->points.assign(src.points.begin(), src.points.end());
}

}  // namespace dexmpc
