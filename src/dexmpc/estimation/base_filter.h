/// \file
/// The pose of an arm's base from motion capture: bases stand still for long stretches and are
/// moved by hand now and then, so their poses are averaged slowly and re-acquired on a move.
///
/// Each measured pose (p_m, q_m) at time t is compared with the estimate (p, q):
///   - within move_position_threshold and move_angle_threshold: averaged in,
///       w = max(1 / n, 1 - exp(-dt / time_constant)),  p += w (p_m - p),  q = slerp(q, q_m, w)
///     where n counts the poses averaged since the last (re)start (a running mean at first, an
///     exponential average once n > time_constant / dt) and dt is the time since the previous pose;
///   - beyond a threshold: a move is suspected and the estimate is kept; when move_frames
///     consecutive poses are all beyond it and each within the thresholds of the previous one
///     (the base is somewhere else, consistently), the estimate restarts from the latest (n = 1).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dexmpc {

struct BaseFilterSettings {
  double time_constant = 0.5;              ///< of the exponential average of a still base (s)
  double move_position_threshold = 0.003;  ///< a pose farther than this from the estimate is off (m)
  double move_angle_threshold = 0.05;      ///< a pose rotated more than this from it is off (rad)
  int move_frames = 6;                     ///< consecutive consistent off poses that make a move
};

class BaseFilter {
 public:
  enum class Update {
    kStarted,        ///< the first pose, or a move confirmed: the estimate restarted from it
    kAveraged,       ///< averaged into the estimate
    kMoveSuspected,  ///< off the estimate: kept aside
  };

  /// nominal: the pose reported before the first measurement. Throws std::invalid_argument
  /// naming a bad setting.
  BaseFilter(const Eigen::Vector3d& nominal_position, const Eigen::Quaterniond& nominal_orientation,
             const BaseFilterSettings& settings = {});

  Update Add(double time, const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation);

  const Eigen::Vector3d& position() const { return position_; }
  const Eigen::Quaterniond& orientation() const { return orientation_; }
  bool seen() const { return seen_; }
  double time() const { return time_; }  ///< of the last pose averaged in (or restarted from)
  double start_time() const { return start_time_; }  ///< of the last (re)start
  int num_moves() const { return num_moves_; }  ///< moves confirmed after the first sighting
  bool move_suspected() const { return off_count_ > 0; }

 private:
  BaseFilterSettings settings_;
  Eigen::Vector3d position_;
  Eigen::Quaterniond orientation_;
  bool seen_ = false;
  double time_ = 0;
  double start_time_ = 0;
  int num_averaged_ = 0;
  int num_moves_ = 0;
  int off_count_ = 0;
  Eigen::Vector3d off_position_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond off_orientation_ = Eigen::Quaterniond::Identity();
};

}  // namespace dexmpc
