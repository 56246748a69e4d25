/// \file
/// The motion-capture interface: what a real Vicon (or other optical tracker) driver implements and
/// what the simulated one (world/simulated_mocap.h) implements on the world model.
///
/// A frame is a set of unlabeled, unordered 3-D points (reflective markers, and whatever else the
/// cameras mistake for one) in the world frame, in metres. Labeling the points (which is which
/// marker of which body) is the estimator's job (estimation/marker_labeling.h), not the driver's.
///
/// Times are in seconds. arrival_time is on the controller's clock (the robot clock, Robot::time())
/// and is when the frame became available to the controller. capture_time is when the cameras
/// exposed the frame, as the tracker reports it: a real tracker stamps frames on its own clock, so
/// capture_time may be offset from the controller's clock, or unknown (a driver that only knows
/// when it received the frame sets capture_time = arrival_time). The estimator therefore does not
/// rely on capture_time unless configured to (StateEstimatorSettings::mocap_timing).
#pragma once

#include <vector>

#include <Eigen/Core>

namespace dexmpc {

// Eigen::Vector3d is three packed doubles, so a vector of them maps onto a 3xN matrix.
static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double));

struct MocapFrame {
  double capture_time = 0;  ///< when the frame was exposed, as reported by the tracker (s)
  double arrival_time = 0;  ///< when the frame reached the controller, controller clock (s)
  int frame_number = 0;     ///< the tracker's frame counter (increases by 1 per captured frame)
  /// Marker positions in the world frame (m), in no particular order, unlabeled. Some markers may
  /// be missing (occluded) and some points may be spurious (reflections).
  std::vector<Eigen::Vector3d> points;

  /// Reserves room for max_points points, so that filling the frame does not allocate.
  void Reserve(int max_points) { points.reserve(max_points); }

  int num_points() const { return static_cast<int>(points.size()); }

  /// The points as a 3 x num_points() matrix (a view: valid until points changes).
  Eigen::Map<const Eigen::Matrix3Xd> PointMatrix() const {
    return Eigen::Map<const Eigen::Matrix3Xd>(points.empty() ? nullptr : points.front().data(), 3,
                                              num_points());
  }
};

/// True when both times and every coordinate of the frame are finite.
bool IsFinite(const MocapFrame& frame);

/// Copies src into *dst, reusing dst's storage (no allocation when dst has the capacity).
void CopyFrame(const MocapFrame& src, MocapFrame* dst);

class MotionCapture {
 public:
  virtual ~MotionCapture() = default;

  /// Takes the oldest frame not yet delivered whose arrival_time <= now into *out (reusing its
  /// storage) and returns true; returns false, *out unchanged, when there is none. Frames are
  /// delivered once each, in order of capture: call until false to drain them. Must not allocate
  /// when out has room for max_points() points.
  virtual bool Poll(double now, MocapFrame* out) = 0;

  /// The nominal frame rate (Hz), e.g. 240.
  virtual double frame_rate() const = 0;

  /// An upper bound on the number of points in a frame (for reserving storage).
  virtual int max_points() const = 0;
};

}  // namespace dexmpc
