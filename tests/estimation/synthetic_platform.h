// Synthetic sensor data for estimator tests, from the planning model's kinematics (the estimation
// tests cannot link the simulated world): a scripted truth (object pose, arm joints, base poses)
// seen by encoders (quantized with the nominal calibration) and by a motion capture (noise,
// occlusion bursts, spurious points, shuffling, delivery after a latency).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "dexmpc/core/model.h"
#include "dexmpc/core/platform.h"
#include "dexmpc/core/state.h"
#include "dexmpc/core/planner_state.h"
#include "dexmpc/robot/encoder_model.h"
#include "dexmpc/robot/phantom_kinematics.h"
#include "dexmpc/robot/robot.h"
#include "dexmpc/sensors/motion_capture.h"
#include "../common/platform_arms.h"

namespace dexmpc::testing_support {

inline const std::string kTask = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/task.xml";
constexpr int kArms = 4;

// What the sensors look at, at one time.
struct Truth {
  Eigen::Vector3d object_pos = Eigen::Vector3d(0, 0, 0.06);
  Eigen::Quaterniond object_quat = Eigen::Quaterniond::Identity();
  std::array<JointArray, kArms> arms{};  // model joints
  std::array<Eigen::Vector3d, kArms> base_pos{};
  std::array<Eigen::Quaterniond, kArms> base_quat{};
};
using Script = std::function<Truth(double)>;

inline double Smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

// The integral over [0, tau] of a rate that ramps from 0 to 1 by a smoothstep over `ramp` s.
inline double RampedTime(double tau, double ramp) {
  if (tau <= 0) return 0;
  const double x = tau / ramp;
  return x < 1 ? ramp * (x * x * x - 0.5 * x * x * x * x) : ramp * 0.5 + (tau - ramp);
}

// The model's nominal base poses and home joints.
inline Truth Nominal(const mjModel* m) {
  Truth t;
  const int key = mj_name2id(m, mjOBJ_KEY, "home");
  const std::vector<ModelArm> arms = Platform(m, kTask).arms();  // a copy: the Platform is a temporary
  for (int i = 0; i < kArms; ++i) {
    const int body = arms.at(i).base_body;
    t.base_pos[i] = Eigen::Vector3d(m->body_pos + 3 * body);
    const double* q = m->body_quat + 4 * body;
    t.base_quat[i] = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    for (int j = 0; j < 3; ++j) t.arms[i][j] = key >= 0 ? m->key_qpos[key * m->nq + arms[i].qpos_adr[j]] : 0.0;
  }
  return t;
}

// The test run: rest, a 5 cm lift (0.5-1.5 s), then a 2 cm-radius circle at 0.5 Hz with a yaw
// turn of 0.3 rad/s and a 1.5 degree tilt wobble at 0.3 Hz; the arms wave around home.
// tilt_axis: the body axis of the wobble.
inline Script LiftAndCircle(const mjModel* m, const Eigen::Vector3d& tilt_axis = Eigen::Vector3d::UnitX()) {
  const Truth nominal = Nominal(m);
  const Eigen::Vector3d axis = tilt_axis.normalized();
  return [nominal, axis](double t) {
    Truth s = nominal;
    const double lift = 0.05 * Smoothstep((t - 0.5) / 1.0);
    // the circle's phase and the yaw turn at rates that ramp in smoothly
    const double phase = std::numbers::pi * RampedTime(t - 1.5, 0.5);  // 0.5 Hz
    const double r = 0.02;
    s.object_pos = Eigen::Vector3d(r * std::sin(phase), r * (1 - std::cos(phase)), 0.06 + lift);
    const double yaw = 0.3 * RampedTime(t - 1.5, 1.0);
    const double tilt = Smoothstep((t - 1.5) / 1.0) * 1.5 * std::numbers::pi / 180 *
                        std::sin(2 * std::numbers::pi * 0.3 * (t - 1.5));
    s.object_quat = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(tilt, axis);
    for (int i = 0; i < kArms; ++i) {
      for (int j = 0; j < 3; ++j) {
        s.arms[i][j] += 0.15 * std::sin(2 * std::numbers::pi * (0.4 + 0.1 * j) * t + i + 2 * j);
      }
    }
    return s;
  };
}

// The encoders: counts of the true Phantom angles with the nominal calibration.
inline EncoderSample Encoders(const Truth& truth, int arm, double t) {
  EncoderSample sample;
  sample.time = t;
  sample.counts = AnglesToCounts(ToPhantomJoints(truth.arms[arm]), testing::PlatformCalibration(arm));
  return sample;
}

struct SyntheticMocapSettings {
  double frame_rate = 240;
  double noise = 0.0003;                 // per coordinate (m)
  double occlusion_probability = 0.003;  // per marker per frame
  int occlusion_max_frames = 12;         // bursts of 1..this frames
  double spurious_rate = 0.05;           // per frame
  double latency = 0.011;                // s
  bool include_tip_marker = false;       // arm tip_arm's tip marker too
  int tip_arm = 0;
  uint32_t seed = 1;
};

// Frames of the planning model's marker sites for a scripted truth.
class SyntheticMocap {
 public:
  SyntheticMocap(const mjModel* m, const SyntheticMocapSettings& s)
      : m_(m), d_(MakeData(m)), s_(s), rng_(s.seed), platform_(m, kTask) {
    for (int i = 0; i < m->nsite; ++i) {
      const std::string name = mj_id2name(m, mjOBJ_SITE, i) ? mj_id2name(m, mjOBJ_SITE, i) : "";
      const bool tip = name.find("tip_marker") != std::string::npos;
      if (name.find("marker") == std::string::npos) continue;
      if (tip && !(s.include_tip_marker && name == "arm" + std::to_string(s.tip_arm) + "_tip_marker")) continue;
      sites_.push_back(i);
      names_.push_back(name);
    }
    occluded_.assign(sites_.size(), 0);
  }

  // Sets the truth into the model's data and runs the kinematics.
  void Pose(const Truth& truth) {
    mju_copy(d_->qpos, m_->qpos0, m_->nq);
    for (int i = 0; i < kArms; ++i) {
      const ModelArm& arm = platform_.arm(i);
      for (int j = 0; j < 3; ++j) d_->qpos[arm.qpos_adr[j]] = truth.arms[i][j];
      const int mocap = arm.base_mocap;
      Eigen::Map<Eigen::Vector3d>(d_->mocap_pos + 3 * mocap) = truth.base_pos[i];
      const Eigen::Quaterniond q = truth.base_quat[i].normalized();
      d_->mocap_quat[4 * mocap] = q.w();
      d_->mocap_quat[4 * mocap + 1] = q.x();
      d_->mocap_quat[4 * mocap + 2] = q.y();
      d_->mocap_quat[4 * mocap + 3] = q.z();
    }
    const int object = platform_.RequireObject("the synthetic motion capture").qpos_adr;
    Eigen::Map<Eigen::Vector3d>(d_->qpos + object) = truth.object_pos;
    const Eigen::Quaterniond q = truth.object_quat.normalized();
    d_->qpos[object + 3] = q.w();
    d_->qpos[object + 4] = q.x();
    d_->qpos[object + 5] = q.y();
    d_->qpos[object + 6] = q.z();
    mj_kinematics(m_, d_.get());
  }
  Eigen::Vector3d SitePos(const std::string& name) {
    return Eigen::Vector3d(d_->site_xpos + 3 * mj_name2id(m_, mjOBJ_SITE, name.c_str()));
  }

  // Hides the sites starting with prefix for capture times in [start, end).
  void Hide(double start, double end, const std::string& prefix) { windows_.push_back({start, end, prefix}); }

  // Captures the frames due up to time t (truth from the script at each capture time).
  void Capture(double t, const Script& script) {
    while (next_ * (1.0 / s_.frame_rate) <= t + 1e-9) {
      const double capture = next_ * (1.0 / s_.frame_rate);
      Pose(script(capture));
      MocapFrame frame;
      frame.capture_time = capture;
      frame.arrival_time = capture + s_.latency;
      frame.frame_number = static_cast<int>(next_);
      std::normal_distribution<double> noise(0.0, s_.noise);
      std::uniform_real_distribution<double> unit(0.0, 1.0);
      std::uniform_int_distribution<int> burst(1, s_.occlusion_max_frames);
      for (size_t i = 0; i < sites_.size(); ++i) {
        bool hidden = false;
        if (occluded_[i] > 0) {
          --occluded_[i];
          hidden = true;
        } else if (unit(rng_) < s_.occlusion_probability) {
          occluded_[i] = burst(rng_) - 1;
          hidden = true;
        }
        for (const Window& w : windows_) {
          if (capture >= w.start && capture < w.end && names_[i].starts_with(w.prefix)) hidden = true;
        }
        const Eigen::Vector3d n(noise(rng_), noise(rng_), noise(rng_));
        if (!hidden) frame.points.push_back(Eigen::Vector3d(d_->site_xpos + 3 * sites_[i]) + n);
      }
      std::poisson_distribution<int> spurious(s_.spurious_rate);
      for (int k = std::min(spurious(rng_), 4); k > 0; --k) {
        frame.points.emplace_back(0.8 * unit(rng_) - 0.4, 0.8 * unit(rng_) - 0.4, 0.4 * unit(rng_));
      }
      std::shuffle(frame.points.begin(), frame.points.end(), rng_);
      pending_.push_back(std::move(frame));
      ++next_;
    }
  }
  bool Poll(double now, MocapFrame* out) {
    if (pending_.empty() || pending_.front().arrival_time > now) return false;
    *out = pending_.front();
    pending_.pop_front();
    return true;
  }
 private:
  struct Window {
    double start, end;
    std::string prefix;
  };
  const mjModel* m_;
  DataPtr d_;
  SyntheticMocapSettings s_;
  std::mt19937 rng_;
  Platform platform_;
  std::vector<int> sites_;
  std::vector<std::string> names_;
  std::vector<int> occluded_;
  std::vector<Window> windows_;
  std::deque<MocapFrame> pending_;
  long next_ = 0;
};

}  // namespace dexmpc::testing_support
