#include "dexmpc/calibration/latency_calibration.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>

#include "dexmpc/core/error.h"
#include "dexmpc/estimation/rotation.h"
#include "dexmpc/robot/phantom_kinematics.h"

namespace dexmpc {
namespace {

constexpr char kHeader[] = "time,tip_x,tip_y,tip_z,marker_x,marker_y,marker_z";
constexpr char kMagic[] = "# dexmpc latency log v1";

std::string Line(int number) { return "line " + std::to_string(number); }

// The centered moving average over [t - half_width, t + half_width] of samples (times strictly
// increasing), in place of each sample. Samples at the window's ends (to 1 us) count on both
// sides alike, so that rounding of uniform times cannot make the window lopsided (a shift).
void Smooth(const std::vector<double>& times, std::vector<Eigen::Vector3d>* values, double half_width) {
  const size_t n = times.size();
  if (half_width <= 0 || n == 0) return;
  constexpr double kTie = 1e-6;
  std::vector<Eigen::Vector3d> out(n);
  size_t lo = 0, hi = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    while (hi < n && times[hi] <= times[i] + half_width + kTie) sum += (*values)[hi++];
    while (times[lo] < times[i] - half_width - kTie) sum -= (*values)[lo++];
    out[i] = sum / static_cast<double>(hi - lo);
  }
  *values = std::move(out);
}

}  // namespace

TipMarkerPredictor::TipMarkerPredictor(const mjModel* m, const Platform& platform, int arm, const std::string& site)
    : m_(m), d_(MakeData(m)) {
  const std::vector<ModelArm>& arms = platform.arms();
  const std::string& path = platform.path();
  if (arm < 0 || arm >= static_cast<int>(arms.size())) {
    throw InputError(path, "arm " + std::to_string(arm), "not found: the model has " + std::to_string(arms.size()) + " arms");
  }
  qpos_adr_ = arms[arm].qpos_adr;
  base_mocap_ = arms[arm].base_mocap;
  phantom_ = arms[arm].phantom;
  site_ = site.empty() ? arms[arm].tip_marker : RequireId(m, mjOBJ_SITE, site, path);
  if (site_ < 0) throw InputError(path, "<site name=\"" + arms[arm].name + "_tip_marker\">", "not found");
}

Eigen::Vector3d TipMarkerPredictor::Predict(const JointArray& q, const Eigen::Vector3d& base_pos,
                                            const Eigen::Quaterniond& base_quat) {
  if (base_mocap_ >= 0) {
    Eigen::Map<Eigen::Vector3d>(d_->mocap_pos + 3 * base_mocap_) = base_pos;
    QuatToMj(base_quat.normalized(), d_->mocap_quat + 4 * base_mocap_);
  }
  return Predict(q);
}

Eigen::Vector3d TipMarkerPredictor::Predict(const JointArray& q) {
  for (int j = 0; j < kArmJoints; ++j) d_->qpos[qpos_adr_[j]] = q[j];
  mj_kinematics(m_, d_.get());
  return Eigen::Vector3d(d_->site_xpos + 3 * site_);
}

void WriteLatencyLog(const std::string& path, const LatencyLog& log) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw InputError(path, "", "cannot open the latency log for writing");
  std::fprintf(f, "%s; mocap_time=%s\n%s\n", kMagic,
               log.time_kind == LatencyLogTime::kArrival ? "arrival" : "capture", kHeader);
  // rows in time order (tips first at equal times).
  size_t a = 0, b = 0;
  const size_t na = std::min(log.tip_time.size(), log.tip.size());
  const size_t nb = std::min(log.mocap_time.size(), log.mocap_point.size());
  while (a < na || b < nb) {
    if (b >= nb || (a < na && log.tip_time[a] <= log.mocap_time[b])) {
      const Eigen::Vector3d& p = log.tip[a];
      std::fprintf(f, "%.9f,%.9g,%.9g,%.9g,nan,nan,nan\n", log.tip_time[a], p.x(), p.y(), p.z());
      ++a;
    } else {
      const Eigen::Vector3d& p = log.mocap_point[b];
      std::fprintf(f, "%.9f,nan,nan,nan,%.9g,%.9g,%.9g\n", log.mocap_time[b], p.x(), p.y(), p.z());
      ++b;
    }
  }
  const bool failed = std::ferror(f) != 0;
  if (std::fclose(f) != 0 || failed) throw InputError(path, "", "writing the latency log failed");
}

LatencyLog ReadLatencyLog(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the latency log");
  LatencyLog log;
  std::string text;
  int number = 0;
  bool header = false;
  while (std::getline(in, text)) {
    ++number;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (text.empty()) continue;
    if (text[0] == '#') {
      if (text.find("mocap_time=capture") != std::string::npos) log.time_kind = LatencyLogTime::kCapture;
      if (text.find("mocap_time=arrival") != std::string::npos) log.time_kind = LatencyLogTime::kArrival;
      continue;
    }
    if (!header) {
      if (text != kHeader) throw InputError(path, Line(number), std::string("expected the header '") + kHeader + "'");
      header = true;
      continue;
    }
    double v[7];
    const char* p = text.c_str();
    for (int c = 0; c < 7; ++c) {
      char* end = nullptr;
      errno = 0;
      v[c] = std::strtod(p, &end);
      if (end == p || errno == ERANGE) {
        throw InputError(path, Line(number), "column " + std::to_string(c + 1) + " is not a number");
      }
      p = end;
      if (c < 6) {
        if (*p != ',') throw InputError(path, Line(number), "expected 7 comma-separated columns");
        ++p;
      }
    }
    while (*p == ' ' || *p == '\t') ++p;
    if (*p != '\0') throw InputError(path, Line(number), "expected 7 comma-separated columns");
    if (!std::isfinite(v[0])) throw InputError(path, Line(number), "the time is not finite");
    const bool tip = std::isfinite(v[1]) && std::isfinite(v[2]) && std::isfinite(v[3]);
    const bool marker = std::isfinite(v[4]) && std::isfinite(v[5]) && std::isfinite(v[6]);
    if (tip == marker) {
      throw InputError(path, Line(number), "a row holds either a tip (columns 2-4) or a marker (5-7), finite");
    }
    if (tip) {
      if (!log.tip_time.empty() && !(v[0] > log.tip_time.back())) {
        throw InputError(path, Line(number), "tip times must increase");
      }
      log.tip_time.push_back(v[0]);
      log.tip.emplace_back(v[1], v[2], v[3]);
    } else {
      if (!log.mocap_time.empty() && v[0] < log.mocap_time.back()) {
        throw InputError(path, Line(number), "marker times must not decrease");
      }
      log.mocap_time.push_back(v[0]);
      log.mocap_point.emplace_back(v[4], v[5], v[6]);
    }
  }
  if (!header) throw InputError(path, "", "empty: no header");
  return log;
}

LatencyLogRecorder::LatencyLogRecorder(const mjModel* m, const Platform& platform, int arm, LatencyLogTime time_kind,
                                       const std::optional<ArmCalibration>& calibration)
    : predictor_(m, platform, arm), calibration_(calibration.value_or(NominalCalibration(predictor_.phantom()))) {
  log_.time_kind = time_kind;
}

void LatencyLogRecorder::SetBasePose(const Eigen::Vector3d& pos, const Eigen::Quaterniond& quat) {
  has_base_ = true;
  base_pos_ = pos;
  base_quat_ = quat;
}

bool LatencyLogRecorder::AddEncoders(const EncoderSample& sample) {
  if (!std::isfinite(sample.time)) return false;
  if (!log_.tip_time.empty() && !(sample.time > log_.tip_time.back())) return false;
  const JointArray q = ToModelJoints(CountsToAngles(sample.counts, calibration_));
  log_.tip_time.push_back(sample.time);
  log_.tip.push_back(has_base_ ? predictor_.Predict(q, base_pos_, base_quat_) : predictor_.Predict(q));
  return true;
}

bool LatencyLogRecorder::AddMocapFrame(const MocapFrame& frame, std::span<const int> point_owner) {
  if (!IsFinite(frame)) return false;
  const double t = log_.time_kind == LatencyLogTime::kArrival ? frame.arrival_time : frame.capture_time;
  if (!log_.mocap_time.empty() && t < log_.mocap_time.back()) return false;
  for (int i = 0; i < frame.num_points(); ++i) {
    if (!point_owner.empty() && (i >= static_cast<int>(point_owner.size()) || point_owner[i] >= 0)) continue;
    log_.mocap_time.push_back(t);
    log_.mocap_point.push_back(frame.points[i]);
  }
  return true;
}

void LatencyLogRecorder::Reserve(double seconds) {
  const size_t tips = static_cast<size_t>(std::max(seconds, 0.0) * 1000.0) + 1;
  const size_t points = static_cast<size_t>(std::max(seconds, 0.0) * 240.0 * 3.0) + 1;
  log_.tip_time.reserve(tips);
  log_.tip.reserve(tips);
  log_.mocap_time.reserve(points);
  log_.mocap_point.reserve(points);
}

LatencyCalibration CalibrateLatency(const LatencyLog& log, const LatencyCalibrationSettings& settings) {
  LatencyCalibration result;
  const size_t num_tips = std::min(log.tip_time.size(), log.tip.size());
  const size_t num_points = std::min(log.mocap_time.size(), log.mocap_point.size());
  if (num_tips < 2 || !(settings.match_gate > 0)) return result;

  std::vector<double> times;
  std::vector<Eigen::Vector3d> tips;
  const double lo_lag = settings.latency.min_lag, hi_lag = settings.latency.max_lag;
  for (size_t begin = 0; begin < num_points;) {
    const double t = log.mocap_time[begin];
    size_t end = begin;
    while (end < num_points && log.mocap_time[end] == t) ++end;
    ++result.num_frames;
    // predictions the frame may show: tips at t - max_lag .. t - min_lag.
    const auto first = std::lower_bound(log.tip_time.begin(), log.tip_time.begin() + num_tips, t - hi_lag);
    const auto last = std::upper_bound(log.tip_time.begin(), log.tip_time.begin() + num_tips, t - lo_lag);
    double best = std::numeric_limits<double>::infinity();
    size_t best_point = end;
    for (size_t k = begin; k < end; ++k) {
      for (auto it = first; it < last; ++it) {
        const double d = (log.mocap_point[k] - log.tip[it - log.tip_time.begin()]).norm();
        if (d < best) {
          best = d;
          best_point = k;
        }
      }
    }
    if (best_point < end && best <= settings.match_gate) {
      times.push_back(t);
      tips.push_back(log.mocap_point[best_point]);
    }
    begin = end;
  }
  result.num_matched = static_cast<int>(times.size());
  if (result.num_matched < std::max(settings.min_frames, 2)) return result;

  std::vector<double> tip_times(log.tip_time.begin(), log.tip_time.begin() + num_tips);
  std::vector<Eigen::Vector3d> predicted(log.tip.begin(), log.tip.begin() + num_tips);
  Smooth(tip_times, &predicted, settings.smoothing);
  Smooth(times, &tips, settings.smoothing);
  const Eigen::Map<const Eigen::VectorXd> times_a(tip_times.data(), static_cast<Eigen::Index>(num_tips));
  const Eigen::Map<const Eigen::Matrix3Xd> values_a(predicted.front().data(), 3, static_cast<Eigen::Index>(num_tips));
  const Eigen::Map<const Eigen::VectorXd> times_b(times.data(), static_cast<Eigen::Index>(times.size()));
  const Eigen::Map<const Eigen::Matrix3Xd> values_b(tips.front().data(), 3, static_cast<Eigen::Index>(tips.size()));
  result.estimate = EstimateLatency(times_a, values_a, times_b, values_b, settings.latency);
  return result;
}

}  // namespace dexmpc
