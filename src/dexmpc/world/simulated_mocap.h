/// \file
/// The simulated motion capture: the MotionCapture interface on the world model.
///
/// The cameras see marker sites of the world model. Frames are exposed at frame_rate on a fixed
/// grid of capture times t_k = t_0 + k / frame_rate (t_0: the first Capture() call). The caller
/// calls Capture(world_time) after every world step; for every grid time in (previous call, this
/// call] the marker positions are interpolated linearly between the two calls' positions (exact
/// to well below the noise for a 1 ms world step). Positions are computed by forward kinematics
/// from the world's qpos and mocap poses (a scratch mjData), not read from site_xpos, which after
/// mj_step still holds the positions of the step's start.
///
/// Each frame, in this order:
///   1. occlusion: a visible marker starts an occlusion burst with probability
///      occlusion_probability; a burst lasts a uniform number of frames in
///      [occlusion_min_frames, occlusion_max_frames] (windows set by Occlude() hide markers too);
///   2. noise: independent Gaussian noise of std marker_noise on every coordinate;
///   3. spurious points: a Poisson number (mean spurious_rate, at most max_spurious) of points
///      uniform in the box [spurious_min, spurious_max];
///   4. the points are shuffled (no order, no labels);
///   5. delivery: arrival_time = capture_time + latency (+ uniform jitter in [0, latency_jitter]),
///      never earlier than the previous frame's arrival; Poll(now) hands out frames that arrived.
///
/// The reported capture_time is the true capture time plus clock_offset (the tracker's own
/// clock), or the arrival time (timestamps = kArrival: the driver knows only when it got it).
///
/// Everything random comes from one std::mt19937 seeded with settings.seed: the same seed and the
/// same calls give the same frames. No allocation per frame after construction (frames wait in a
/// preallocated ring; when the caller polls too rarely the oldest waiting frame is dropped and
/// counted).
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "dexmpc/core/model.h"
#include "dexmpc/sensors/motion_capture.h"

namespace dexmpc {

/// How the simulated tracker stamps capture_time.
enum class MocapTimestamps {
  kCapture,  ///< the true capture time (world clock) + clock_offset
  kArrival,  ///< capture_time = arrival_time (a driver that does not know when frames were taken)
};

struct SimulatedMocapSettings {
  double frame_rate = 240;  ///< frames per second (Hz)
  /// The sites the cameras see, by name. Empty: every site whose name contains "marker", except
  /// fingertip markers (names containing "tip_marker").
  std::vector<std::string> sites;
  /// Further sites seen in addition, e.g. {"arm0_tip_marker"} for latency calibration.
  std::vector<std::string> extra_sites;
  double marker_noise = 0.0003;       ///< std of the Gaussian noise per coordinate (m)
  double occlusion_probability = 0.003;  ///< per visible marker per frame: chance a burst starts
  int occlusion_min_frames = 1;       ///< shortest occlusion burst (frames)
  int occlusion_max_frames = 12;      ///< longest occlusion burst (frames)
  double spurious_rate = 0.05;        ///< mean number of spurious points per frame
  int max_spurious = 4;               ///< most spurious points in one frame
  Eigen::Vector3d spurious_min = {-0.4, -0.4, 0.0};  ///< box of the spurious points (m, world)
  Eigen::Vector3d spurious_max = {0.4, 0.4, 0.4};
  bool shuffle = true;                ///< shuffle the points of every frame
  double latency = 0.011;             ///< capture to arrival (s); the paper measured ~11 ms
  double latency_jitter = 0;          ///< extra uniform delay in [0, latency_jitter] (s)
  MocapTimestamps timestamps = MocapTimestamps::kCapture;  ///< what capture_time reports
  double clock_offset = 0;            ///< added to capture_time in kCapture mode (s)
  uint32_t seed = 1;                  ///< seeds every random draw
};

/// The truth about one delivered frame, for tests and logs (never for the controller).
struct MocapFrameTruth {
  double capture_time = 0;  ///< the true capture time, world clock (s)
  /// point_site[i]: the site id that point i of the frame shows, or -1 for a spurious point.
  std::vector<int> point_site;
};

class SimulatedMocap : public MotionCapture {
 public:
  /// m and d are the world's model and data; both must outlive this object, which reads them
  /// (never writes) in Capture(). Throws InputError naming a listed site that does not exist, or
  /// when no site is selected; std::invalid_argument naming a bad setting.
  SimulatedMocap(const mjModel* m, const mjData* d, const SimulatedMocapSettings& settings = {});

  /// Takes the frames due up to world_time, the time of d's current qpos (d->time after a step).
  /// A time earlier than the previous call's (the world was reset) restarts the frame grid at
  /// world_time and discards frames not yet delivered.
  void Capture(double world_time);

  bool Poll(double now, MocapFrame* out) override;
  /// As Poll, also giving the frame's truth (point_site reuses its storage).
  bool PollWithTruth(double now, MocapFrame* out, MocapFrameTruth* truth);

  double frame_rate() const override { return settings_.frame_rate; }
  int max_points() const override { return num_sites() + settings_.max_spurious; }

  /// Hides the sites whose names start with name_prefix for capture times in [start, end), e.g.
  /// Occlude(1.0, 1.05, "object_marker") hides the object for 50 ms. Windows add up.
  void Occlude(double start, double end, std::string_view name_prefix);

  const SimulatedMocapSettings& settings() const { return settings_; }
  int num_sites() const { return static_cast<int>(sites_.size()); }
  int site(int i) const { return sites_.at(i); }  ///< the site id of the i-th seen site
  /// Frames captured, and frames dropped because nobody polled them in time.
  int64_t frames_captured() const { return frames_captured_; }
  int64_t frames_dropped() const { return frames_dropped_; }
  /// Frames captured but not delivered yet.
  int frames_pending() const { return count_; }

 private:
  struct Pending {
    MocapFrame frame;
    MocapFrameTruth truth;
  };
  struct Window {
    double start, end;
    std::vector<char> hidden;  // per seen site
  };

  // Site positions at d's current state into *out (3 x num_sites).
  void ComputePositions(Eigen::Matrix3Xd* out);
  // Makes one frame at capture time t from positions interpolated with weight w on current_.
  void MakeFrame(double t, double w);
  void Restart(double world_time);

  const mjModel* m_;
  const mjData* d_;
  SimulatedMocapSettings settings_;
  std::vector<int> sites_;
  DataPtr scratch_;  // kinematics of the world state
  std::mt19937 rng_;

  double period_ = 0;
  bool started_ = false;
  double start_time_ = 0;     // t_0
  int64_t next_index_ = 0;    // k of the next frame
  double previous_time_ = 0;  // time of previous_
  Eigen::Matrix3Xd previous_, current_;
  std::vector<int> occluded_frames_;  // per site: frames of the burst still to come
  std::vector<Window> windows_;
  std::vector<int> order_;  // shuffle scratch
  Eigen::Matrix3Xd frame_points_;
  std::vector<int> frame_sites_;

  std::vector<Pending> ring_;
  int head_ = 0, count_ = 0;
  double last_arrival_ = 0;
  int64_t frames_captured_ = 0, frames_dropped_ = 0;
};

}  // namespace dexmpc
