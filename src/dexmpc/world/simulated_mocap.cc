#include "dexmpc/world/simulated_mocap.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "dexmpc/core/error.h"
#include "dexmpc/core/time_slack.h"

namespace dexmpc {
namespace {

void CheckSettings(const SimulatedMocapSettings& s) {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("SimulatedMocapSettings: " + what);
  };
  if (!std::isfinite(s.frame_rate) || s.frame_rate <= 0) fail("frame_rate must be positive");
  if (!std::isfinite(s.marker_noise) || s.marker_noise < 0) fail("marker_noise must be >= 0");
  if (!std::isfinite(s.occlusion_probability) || s.occlusion_probability < 0 ||
      s.occlusion_probability > 1) {
    fail("occlusion_probability must be in [0, 1]");
  }
  if (s.occlusion_min_frames < 1 || s.occlusion_max_frames < s.occlusion_min_frames) {
    fail("occlusion frames must satisfy 1 <= occlusion_min_frames <= occlusion_max_frames");
  }
  if (!std::isfinite(s.spurious_rate) || s.spurious_rate < 0) fail("spurious_rate must be >= 0");
  if (s.max_spurious < 0) fail("max_spurious must be >= 0");
  if (!s.spurious_min.allFinite() || !s.spurious_max.allFinite() ||
      (s.spurious_max.array() < s.spurious_min.array()).any()) {
    fail("spurious_min must be finite and below spurious_max");
  }
  if (!std::isfinite(s.latency) || s.latency < 0) fail("latency must be >= 0");
  if (!std::isfinite(s.latency_jitter) || s.latency_jitter < 0) fail("latency_jitter must be >= 0");
  if (!std::isfinite(s.clock_offset)) fail("clock_offset must be finite");
}

}  // namespace

SimulatedMocap::SimulatedMocap(const mjModel* m, const mjData* d,
                               const SimulatedMocapSettings& settings)
    : m_(m), d_(d), settings_(settings), rng_(settings.seed) {
  if (!m || !d) throw std::invalid_argument("SimulatedMocap: model and data must not be null");
  CheckSettings(settings_);
  const auto add = [this](const std::string& name) {
    const int id = RequireId(m_, mjOBJ_SITE, name, "simulated mocap");
    if (std::find(sites_.begin(), sites_.end(), id) == sites_.end()) sites_.push_back(id);
  };
  if (settings_.sites.empty()) {
    for (int s = 0; s < m_->nsite; ++s) {
      const char* raw = mj_id2name(m_, mjOBJ_SITE, s);
      const std::string_view name = raw ? raw : "";
      if (name.find("marker") != std::string_view::npos &&
          name.find("tip_marker") == std::string_view::npos) {
        sites_.push_back(s);
      }
    }
  } else {
    for (const std::string& name : settings_.sites) add(name);
  }
  for (const std::string& name : settings_.extra_sites) add(name);
  if (sites_.empty()) {
    throw InputError("simulated mocap", "<site>", "no marker site selected (no site named *marker*)");
  }

  const int n = num_sites();
  period_ = 1.0 / settings_.frame_rate;
  scratch_ = MakeData(m_);
  previous_.resize(3, n);
  current_.resize(3, n);
  occluded_frames_.assign(n, 0);
  order_.reserve(max_points());
  frame_points_.resize(3, max_points());
  frame_sites_.resize(max_points());
  // frames wait for the latency (and jitter); room for that plus generous slack.
  const int capacity =
      static_cast<int>(std::ceil((settings_.latency + settings_.latency_jitter) * settings_.frame_rate)) + 16;
  ring_.resize(capacity);
  for (Pending& p : ring_) {
    p.frame.Reserve(max_points());
    p.truth.point_site.reserve(max_points());
  }
}

void SimulatedMocap::Occlude(double start, double end, std::string_view name_prefix) {
  Window window{start, end, std::vector<char>(num_sites(), 0)};
  for (int i = 0; i < num_sites(); ++i) {
    const char* raw = mj_id2name(m_, mjOBJ_SITE, sites_[i]);
    const std::string_view name = raw ? raw : "";
    window.hidden[i] = name.substr(0, name_prefix.size()) == name_prefix ? 1 : 0;
  }
  windows_.push_back(std::move(window));
}

void SimulatedMocap::ComputePositions(Eigen::Matrix3Xd* out) {
  mjData* s = scratch_.get();
  mju_copy(s->qpos, d_->qpos, m_->nq);
  mju_copy(s->mocap_pos, d_->mocap_pos, 3 * m_->nmocap);
  mju_copy(s->mocap_quat, d_->mocap_quat, 4 * m_->nmocap);
  mj_kinematics(m_, s);
  for (int i = 0; i < num_sites(); ++i) {
    out->col(i) = Eigen::Map<const Eigen::Vector3d>(s->site_xpos + 3 * sites_[i]);
  }
}

void SimulatedMocap::Restart(double world_time) {
  started_ = true;
  start_time_ = world_time;
  next_index_ = 0;
  head_ = 0;
  count_ = 0;
  last_arrival_ = -std::numeric_limits<double>::infinity();
  std::fill(occluded_frames_.begin(), occluded_frames_.end(), 0);
}

void SimulatedMocap::Capture(double world_time) {
  if (!std::isfinite(world_time)) throw std::invalid_argument("SimulatedMocap::Capture: time is not finite");
  ComputePositions(&current_);
  if (!started_ || world_time < previous_time_) {
    Restart(world_time);
    previous_ = current_;
    previous_time_ = world_time;
  }
  // grid times in (previous_time_, world_time], or exactly world_time at a (re)start.
  const double span = world_time - previous_time_;
  while (true) {
    const double t = start_time_ + static_cast<double>(next_index_) * period_;
    if (t > world_time + kTimeSlack) break;
    const double w = span > 0 ? std::clamp((t - previous_time_) / span, 0.0, 1.0) : 1.0;
    MakeFrame(t, w);
    ++next_index_;
  }
  previous_ = current_;
  previous_time_ = world_time;
}

void SimulatedMocap::MakeFrame(double t, double w) {
  const SimulatedMocapSettings& s = settings_;
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> burst(s.occlusion_min_frames, s.occlusion_max_frames);

  int count = 0;
  for (int i = 0; i < num_sites(); ++i) {
    // bursts advance for every marker every frame, seen or not, so that draws do not depend on
    // the windows.
    bool hidden = false;
    if (occluded_frames_[i] > 0) {
      --occluded_frames_[i];
      hidden = true;
    } else if (s.occlusion_probability > 0 && unit(rng_) < s.occlusion_probability) {
      occluded_frames_[i] = burst(rng_) - 1;
      hidden = true;
    }
    for (const Window& window : windows_) {
      if (window.hidden[i] && t >= window.start && t < window.end) hidden = true;
    }
    Eigen::Vector3d p = (1.0 - w) * previous_.col(i) + w * current_.col(i);
    const Eigen::Vector3d n(noise(rng_), noise(rng_), noise(rng_));
    if (hidden) continue;
    frame_points_.col(count) = p + s.marker_noise * n;
    frame_sites_[count] = sites_[i];
    ++count;
  }
  if (s.spurious_rate > 0 && s.max_spurious > 0) {
    std::poisson_distribution<int> spurious(s.spurious_rate);
    const int num_spurious = std::min(spurious(rng_), s.max_spurious);
    for (int k = 0; k < num_spurious; ++k) {
      for (int a = 0; a < 3; ++a) {
        frame_points_(a, count) = s.spurious_min[a] + (s.spurious_max[a] - s.spurious_min[a]) * unit(rng_);
      }
      frame_sites_[count] = -1;
      ++count;
    }
  }
  order_.resize(count);
  for (int k = 0; k < count; ++k) order_[k] = k;
  if (s.shuffle) std::shuffle(order_.begin(), order_.end(), rng_);

  double arrival = t + s.latency;
  if (s.latency_jitter > 0) arrival += s.latency_jitter * unit(rng_);
  arrival = std::max(arrival, last_arrival_);
  last_arrival_ = arrival;

  if (count_ == static_cast<int>(ring_.size())) {  // nobody polled: drop the oldest
    head_ = (head_ + 1) % static_cast<int>(ring_.size());
    --count_;
    ++frames_dropped_;
  }
  Pending& slot = ring_[(head_ + count_) % static_cast<int>(ring_.size())];
  ++count_;
  slot.frame.capture_time = s.timestamps == MocapTimestamps::kArrival ? arrival : t + s.clock_offset;
  slot.frame.arrival_time = arrival;
  slot.frame.frame_number = static_cast<int>(frames_captured_);
  slot.frame.points.resize(count);
  slot.truth.capture_time = t;
  slot.truth.point_site.resize(count);
  for (int k = 0; k < count; ++k) {
    slot.frame.points[k] = frame_points_.col(order_[k]);
    slot.truth.point_site[k] = frame_sites_[order_[k]];
  }
  ++frames_captured_;
}

bool SimulatedMocap::Poll(double now, MocapFrame* out) { return PollWithTruth(now, out, nullptr); }

bool SimulatedMocap::PollWithTruth(double now, MocapFrame* out, MocapFrameTruth* truth) {
  if (count_ == 0) return false;
  const Pending& oldest = ring_[head_];
  if (!(oldest.frame.arrival_time <= now)) return false;
  CopyFrame(oldest.frame, out);
  if (truth) {
    truth->capture_time = oldest.truth.capture_time;
    truth->point_site.assign(oldest.truth.point_site.begin(), oldest.truth.point_site.end());
  }
  head_ = (head_ + 1) % static_cast<int>(ring_.size());
  --count_;
  return true;
}

}  // namespace dexmpc
