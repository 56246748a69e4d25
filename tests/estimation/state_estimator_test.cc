// The estimator hub on synthetic sensor data from the planning model's kinematics: encoders
// quantized with the nominal calibration, motion capture with noise, 11 ms delay, occlusion
// bursts and spurious points. The object is tracked through a lift and a circle, through a 50 ms
// occlusion, a moved base is re-acquired, and non-finite input never reaches the state.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "dexmpc/core/error.h"
#include "dexmpc/estimation/rotation.h"
#include "dexmpc/estimation/state_estimator.h"
#include "synthetic_platform.h"
#include "../common/input_error.h"
#include "../common/temp_path.h"

namespace dexmpc {
namespace {

using testing::InputErrorOf;
using testing_support::Encoders;
using testing_support::kArms;
using testing_support::kTask;
using testing_support::Nominal;
using testing_support::Script;
using testing_support::SyntheticMocap;
using testing_support::SyntheticMocapSettings;
using testing_support::Truth;

constexpr double kDegree = std::numbers::pi / 180;

struct Model {
  ModelPtr m = LoadModel(kTask);
  Platform platform{m.get(), kTask};
  int object_qpos = m->jnt_qposadr[mj_name2id(m.get(), mjOBJ_JOINT, "object")];
  int object_dof = m->jnt_dofadr[mj_name2id(m.get(), mjOBJ_JOINT, "object")];
  int BaseMocap(int arm) const {
    return m->body_mocapid[mj_name2id(m.get(), mjOBJ_BODY, ("arm" + std::to_string(arm) + "_base").c_str())];
  }
  int ArmQpos(int arm, int j) const { return platform.arm(arm).qpos_adr[j]; }
};

// The planning model's text (models/phantom/planning.xml: one file) with each edit's first string
// replaced by its second wherever it occurs, loaded from a file of the test's own, and its platform.
using Edits = std::vector<std::pair<std::string, std::string>>;
struct EditedModel {
  explicit EditedModel(const Edits& edits) {
    std::ifstream in(std::string(DEXMPC_SOURCE_DIR) + "/models/phantom/planning.xml");
    std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (const auto& [from, to] : edits) {
      EXPECT_NE(xml.find(from), std::string::npos) << from;
      for (size_t at = 0; (at = xml.find(from, at)) != std::string::npos; at += to.size()) xml.replace(at, from.size(), to);
    }
    path = testing::TestTempPath("state_estimator", ".xml").string();
    std::ofstream(path) << xml;
    m = LoadModel(path);
    platform = Platform(m.get(), path);
  }
  std::string path;
  ModelPtr m;
  Platform platform;
};

Eigen::Vector3d ObjectPos(const Model& model, const PlannerState& s) {
  return Eigen::Vector3d(s.state.data() + model.object_qpos);
}
Eigen::Quaterniond ObjectQuat(const Model& model, const PlannerState& s) {
  return QuatFromMj(s.state.data() + model.object_qpos + 3);
}

// Runs the sensors and the estimator at 1 kHz for `duration` s; every 10 ms estimates and calls
// evaluate(t, truth at t, estimate).
template <typename Evaluate>
void Simulate(const Model& model, StateEstimator* estimator, SyntheticMocap* mocap, const Script& script,
              double duration, Evaluate evaluate) {
  PlannerState estimate;
  estimate.Allocate(model.m.get());
  MocapFrame frame;
  const int steps = static_cast<int>(std::lround(duration / 0.001));
  for (int k = 0; k <= steps; ++k) {
    const double t = 0.001 * k;
    const Truth truth = script(t);
    for (int arm = 0; arm < kArms; ++arm) {
      ASSERT_EQ(estimator->AddEncoders(arm, Encoders(truth, arm, t)), InputStatus::kAccepted);
    }
    mocap->Capture(t, script);
    while (mocap->Poll(t, &frame)) ASSERT_EQ(estimator->AddMocapFrame(frame), InputStatus::kAccepted);
    if (k % 10 == 0) {
      estimator->Estimate(t, &estimate);
      evaluate(t, truth, estimate);
    }
  }
}

// Simulate with an estimator of `settings` on cameras of `cameras`; evaluate(t, truth at t,
// estimate, estimator).
template <typename Evaluate>
void SimulateWith(const Model& model, const Script& script, const SyntheticMocapSettings& cameras,
                  const StateEstimatorSettings& settings, double duration, Evaluate evaluate) {
  SyntheticMocap mocap(model.m.get(), cameras);
  StateEstimator estimator(model.m.get(), model.platform, settings);
  Simulate(model, &estimator, &mocap, script, duration,
           [&](double t, const Truth& truth, const PlannerState& s) { evaluate(t, truth, s, estimator); });
}

// Root mean square and largest error of the object and arms over a run.
struct Errors {
  double position2 = 0, angle2 = 0, velocity2 = 0;
  double max_position = 0, max_angle = 0, max_counts = 0;
  int n = 0;
  double position_rms() const { return std::sqrt(position2 / n); }
  double angle_rms() const { return std::sqrt(angle2 / n); }
  double velocity_rms() const { return std::sqrt(velocity2 / n); }
};

void Accumulate(const Model& model, const Script& script, double t, const Truth& truth, const PlannerState& s,
                Errors* e) {
  const double position = (ObjectPos(model, s) - truth.object_pos).norm();
  const double angle = AngleBetween(ObjectQuat(model, s), truth.object_quat);
  const double h = 1e-4;
  const Eigen::Vector3d velocity = (script(t + h).object_pos - script(t - h).object_pos) / (2 * h);
  const Eigen::Vector3d estimated_velocity(s.state.data() + model.m->nq + model.object_dof);
  e->position2 += position * position;
  e->angle2 += angle * angle;
  e->velocity2 += (estimated_velocity - velocity).squaredNorm();
  e->max_position = std::max(e->max_position, position);
  e->max_angle = std::max(e->max_angle, angle);
  for (int arm = 0; arm < kArms; ++arm) {
    JointArray q;
    for (int j = 0; j < 3; ++j) q[j] = s.state[model.ArmQpos(arm, j)];
    const JointArray p = ToPhantomJoints(q), p_true = ToPhantomJoints(truth.arms[arm]);
    const ArmCalibration c = testing::PlatformCalibration(arm);
    for (int j = 0; j < 3; ++j) {
      e->max_counts = std::max(e->max_counts, std::abs(p[j] - p_true[j]) * c[j].CountsPerRadian());
    }
  }
  ++e->n;
}

TEST(StateEstimator, FindsTheModelsArmsObjectAndBases) {
  const Model model;
  StateEstimator estimator(model.m.get(), model.platform);
  EXPECT_EQ(estimator.num_arms(), 4);
  const MarkerLabeler& labeler = estimator.labeler();
  ASSERT_EQ(labeler.num_bodies(), 5);
  EXPECT_EQ(labeler.layout(0).name, "object");
  EXPECT_EQ(labeler.layout(0).points.cols(), 4);
  EXPECT_NEAR(labeler.layout(0).points(2, 0), 0.063, 1e-12);  // on the lid, body frame
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(labeler.layout(1 + i).name, "arm" + std::to_string(i) + "_base");
    EXPECT_EQ(labeler.layout(1 + i).points.cols(), 3);
    EXPECT_TRUE(estimator.status().bases[i].has_markers);
    EXPECT_FALSE(estimator.status().bases[i].seen);
  }
  // nothing seen yet: not ready, the bases at the model's poses, the object at qpos0
  PlannerState s;
  s.Allocate(model.m.get());
  EXPECT_FALSE(estimator.Estimate(0.0, &s));
  EXPECT_EQ(estimator.status().object.age, std::numeric_limits<double>::infinity());
  for (int i = 0; i < 4; ++i) {
    const Truth nominal = Nominal(model.m.get());
    EXPECT_LT((Eigen::Vector3d(s.mocap_pos.data() + 3 * model.BaseMocap(i)) - nominal.base_pos[i]).norm(), 1e-12);
  }
  EXPECT_DOUBLE_EQ(ObjectPos(model, s).z(), model.m->qpos0[model.object_qpos + 2]);
}

TEST(StateEstimator, ModelErrorsNameTheProblem) {
  const Model model;
  // an object without markers, and one with two (a pose needs three); an object whose joint is
  // not free, or markers on another body, the platform refuses (core/platform_test.cc)
  const EditedModel unmarked(Edits{{"\"object_marker", "\"lid_marker"}});
  std::string e = InputErrorOf([&] { StateEstimator estimator(unmarked.m.get(), unmarked.platform); });
  EXPECT_NE(e.find(unmarked.path + ": <site name=\"object_marker0\">: not found: the object has no markers"),
            std::string::npos)
      << e;
  const EditedModel two_markers(Edits{{"\"object_marker2\"", "\"lid_marker2\""}, {"\"object_marker3\"", "\"lid_marker3\""}});
  e = InputErrorOf([&] { StateEstimator estimator(two_markers.m.get(), two_markers.platform); });
  EXPECT_NE(e.find("<site name=\"object_marker0\">: object has 2 markers; a pose needs 3"), std::string::npos) << e;
  // a model without the object (the body and its joint named "lid"), or without arms
  const EditedModel no_object(Edits{{"name=\"object\"", "name=\"lid\""}});
  ASSERT_EQ(no_object.platform.object(), nullptr);
  e = InputErrorOf([&] { StateEstimator estimator(no_object.m.get(), no_object.platform); });
  EXPECT_NE(e.find("<joint name=\"object\">: not found: the state estimator needs the object"), std::string::npos) << e;
  e = InputErrorOf([&] { StateEstimator estimator(model.m.get(), Platform()); });
  EXPECT_NE(e.find("<joint name=\"arm0_yaw\">: not found: the state estimator needs arms"), std::string::npos) << e;
  const std::string cartpole_path = std::string(DEXMPC_SOURCE_DIR) + "/models/cartpole/task.xml";
  const ModelPtr cartpole = LoadModel(cartpole_path);
  e = InputErrorOf([&] { StateEstimator estimator(cartpole.get(), Platform(cartpole.get(), cartpole_path)); });
  EXPECT_NE(e.find(cartpole_path + ": <joint name=\"arm0_yaw\">: not found"), std::string::npos) << e;
  StateEstimatorSettings s;
  s.calibration.resize(2);
  EXPECT_THROW(StateEstimator(model.m.get(), model.platform, s), std::invalid_argument);  // 2 calibrations, 4 arms
  s = {};
  s.noise_time_constant = NAN;
  EXPECT_THROW(StateEstimator(model.m.get(), model.platform, s), std::invalid_argument);
  s = {};
  s.max_marker_noise = 0;
  EXPECT_THROW(StateEstimator(model.m.get(), model.platform, s), std::invalid_argument);
  s = {};
  s.base_max_tilt = NAN;
  EXPECT_THROW(StateEstimator(model.m.get(), model.platform, s), std::invalid_argument);
  s = {};
  s.labeling.marker_noise = 0.005;  // above max_marker_noise: the noise assumed is still this
  EXPECT_DOUBLE_EQ(StateEstimator(model.m.get(), model.platform, s).status().marker_noise, 0.005);
  StateEstimator estimator(model.m.get(), model.platform);
  EXPECT_THROW(estimator.AddEncoders(4, EncoderSample{}), std::out_of_range);
  EXPECT_THROW(estimator.AddArmTorques(4, 0.0, JointArray{}), std::out_of_range);
  EXPECT_EQ(estimator.AddArmTorques(0, 0.0, JointArray{0, NAN, 0}), InputStatus::kNonFinite);
  EXPECT_EQ(estimator.AddArmTorques(0, NAN, JointArray{}), InputStatus::kNonFinite);
  EXPECT_EQ(estimator.AddArmTorques(0, 0.0, JointArray{0.1, 0, 0}), InputStatus::kAccepted);
  PlannerState wrong;
  EXPECT_THROW(estimator.Estimate(0.0, &wrong), std::invalid_argument);
}

TEST(StateEstimator, TracksTheLiftAndCircle) {
  const Model model;
  const Script script = testing_support::LiftAndCircle(model.m.get());
  SyntheticMocap mocap(model.m.get(), SyntheticMocapSettings{});
  StateEstimator estimator(model.m.get(), model.platform);
  Errors errors, circle;
  Simulate(model, &estimator, &mocap, script, 6.0, [&](double t, const Truth& truth, const PlannerState& s) {
    if (t < 0.3) return;  // the filter's start
    Accumulate(model, script, t, truth, s, &errors);
    if (t >= 2.0) Accumulate(model, script, t, truth, s, &circle);
    EXPECT_TRUE(estimator.status().ready);
  });
  std::printf("object position rms %.3f mm (max %.3f), orientation rms %.3f deg (max %.3f), velocity rms %.1f mm/s, "
              "arms max %.2f counts; circle only: %.3f mm, %.3f deg\n",
              1e3 * errors.position_rms(), 1e3 * errors.max_position, errors.angle_rms() / kDegree,
              errors.max_angle / kDegree, 1e3 * errors.velocity_rms(), errors.max_counts, 1e3 * circle.position_rms(),
              circle.angle_rms() / kDegree);
  std::printf("object poses rejected by the gate: %d\n", estimator.status().object.num_rejected);
  // the lid's spread markers observe tilt about every axis: 0.40 mm, 0.24 deg RMS measured
  EXPECT_LT(errors.position_rms(), 0.0005);
  EXPECT_LT(errors.max_position, 0.0015);
  EXPECT_LT(errors.angle_rms(), 0.3 * kDegree);
  EXPECT_LT(errors.velocity_rms(), 0.02);
  EXPECT_LE(errors.max_counts, 2.0);
  EXPECT_GT(estimator.status().frames_accepted, 1400);
  EXPECT_EQ(estimator.status().frames_rejected, 0);
  EXPECT_LE(estimator.status().object.num_rejected, 2);  // the gate passes true poses
  for (int i = 0; i < 4; ++i) {
    // still bases: averaged to well below the per-frame noise
    const Truth nominal = Nominal(model.m.get());
    EXPECT_LT((estimator.base(i).position() - nominal.base_pos[i]).norm(), 0.0002);
    EXPECT_LT(AngleBetween(estimator.base(i).orientation(), nominal.base_quat[i]), 0.2 * kDegree);
    EXPECT_EQ(estimator.status().bases[i].num_moves, 0);
  }
}

// The estimate's object position error at three times of MoveTheTipsAround.
struct Estimate {
  Eigen::Vector3d before, just_after, long_after;
  FusionStatus fusion_just_after;  // the estimator's report at 1.01 s
};

// The fingertips' centroid of the planning model's kinematics at the given arm angles.
Eigen::Vector3d TipCentroid(const Model& model, const Truth& truth) {
  const DataPtr d = MakeData(model.m.get());
  for (int arm = 0; arm < testing_support::kArms; ++arm) {
    for (int j = 0; j < 3; ++j) d->qpos[model.ArmQpos(arm, j)] = truth.arms[arm][j];
  }
  mj_kinematics(model.m.get(), d.get());
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int arm = 0; arm < testing_support::kArms; ++arm) {
    c += Eigen::Vector3d(d->site_xpos + 3 * mj_name2id(model.m.get(), mjOBJ_SITE, ("arm" + std::to_string(arm) + "_tip").c_str()));
  }
  return c / testing_support::kArms;
}

// A still object; at 1 s every arm's thigh steps by 0.05 rad, moving the fingertips' centroid.
Estimate MoveTheTipsAround(const Model& model, const StateEstimatorSettings& settings, Eigen::Vector3d* tip_step) {
  const Truth rest = testing_support::Nominal(model.m.get());
  Truth moved = rest;
  for (auto& arm : moved.arms) arm[1] += 0.05;
  *tip_step = TipCentroid(model, moved) - TipCentroid(model, rest);
  const testing_support::Script script = [&](double t) { return t < 1.0 ? rest : moved; };
  SyntheticMocap mocap(model.m.get(), SyntheticMocapSettings{});
  StateEstimator estimator(model.m.get(), model.platform, settings);
  Estimate out;
  Simulate(model, &estimator, &mocap, script, 5.0, [&](double t, const Truth& truth, const PlannerState& s) {
    if (std::abs(t - 0.99) < 1e-9) out.before = ObjectPos(model, s) - truth.object_pos;
    if (std::abs(t - 1.01) < 1e-9) {
      out.just_after = ObjectPos(model, s) - truth.object_pos;
      out.fusion_just_after = estimator.status().fusion;
    }
    if (std::abs(t - 5.0) < 1e-9) out.long_after = ObjectPos(model, s) - truth.object_pos;
  });
  return out;
}

// Settings under which every fingertip counts as touching (home puts them 3 cm off the surface).
StateEstimatorSettings EveryTipTouching() {
  StateEstimatorSettings settings;
  settings.fusion.contact_min_radius = 0;
  settings.fusion.contact_radius = 1.0;
  return settings;
}

TEST(StateEstimator, FingertipsGiveTheHeldObjectsFastMotion) {
  // Any jump is believed. The object stays still and the fingertips move: the estimate moves with
  // them at once, and the cameras pull it back within seconds (a 2 Hz offset filter).
  const Model model;
  StateEstimatorSettings settings = EveryTipTouching();
  settings.fusion.max_jump = 1.0;
  Eigen::Vector3d step;
  const Estimate e = MoveTheTipsAround(model, settings, &step);
  ASSERT_GT(step.norm(), 0.005);
  EXPECT_LT(e.before.norm(), 0.001);
  // 10 ms after the step, the 2 Hz offset filter has given back about a fifth of it
  const Eigen::Vector3d along = step.normalized();
  EXPECT_GT(e.just_after.dot(along), 0.6 * step.norm()) << e.just_after.transpose() << " vs " << step.transpose();
  EXPECT_LT((e.just_after - e.just_after.dot(along) * along).norm(), 0.1 * step.norm());
  EXPECT_LT(e.long_after.norm(), 0.001);
  EXPECT_TRUE(e.fusion_just_after.enabled && e.fusion_just_after.tips_on_object && e.fusion_just_after.active);
}

TEST(StateEstimator, FingertipsThatJumpAgainstTheObjectAreIgnored) {
  // the same with the default 3 mm guard: an 8 mm jump of the fingertips is a slide, not the
  // object's motion
  const Model model;
  Eigen::Vector3d step;
  const Estimate e = MoveTheTipsAround(model, EveryTipTouching(), &step);
  ASSERT_GT(step.norm(), 0.005);
  EXPECT_LT(e.just_after.norm(), 0.001);
}

TEST(StateEstimator, FingertipsAwayFromTheObjectAreIgnored) {
  // the default radius: home's fingertips are off the object, the estimate is the cameras' alone
  const Model model;
  Eigen::Vector3d step;
  const Estimate e = MoveTheTipsAround(model, StateEstimatorSettings{}, &step);
  EXPECT_LT(e.just_after.norm(), 0.001);
  EXPECT_TRUE(e.fusion_just_after.enabled);
  EXPECT_FALSE(e.fusion_just_after.tips_on_object || e.fusion_just_after.active);
}

TEST(StateEstimator, LatencyCompensationMatters) {
  // the same run (noise-free), estimated as if frames were not delayed: the estimate lags the
  // moving object by the 11 ms.
  const Model model;
  const Script script = testing_support::LiftAndCircle(model.m.get());
  const auto run = [&](double assumed_latency) {
    SyntheticMocapSettings clean;  // no noise: the lag alone
    clean.noise = 0;
    clean.occlusion_probability = 0;
    StateEstimatorSettings settings;
    settings.assumed_latency = assumed_latency;
    Errors circle;
    SimulateWith(model, script, clean, settings, 5.0,
                 [&](double t, const Truth& truth, const PlannerState& s, const StateEstimator&) {
                   if (t >= 2.0) Accumulate(model, script, t, truth, s, &circle);
                 });
    return circle.position_rms();
  };
  const double compensated = run(0.011), uncompensated = run(0.0);
  std::printf("circle position rms: %.3f mm compensated, %.3f mm assuming no delay\n", 1e3 * compensated,
              1e3 * uncompensated);
  EXPECT_LT(compensated, 0.5 * uncompensated);
}

// Cameras noisier (0.8 mm) than the 0.3 mm the estimator assumes: it learns their noise from the
// object's fits within 2 s and keeps finding the object (measured: every frame, 0.73 mm RMS);
// learning nothing, its residual bound refuses a sixth of the frames and its position error
// triples (2.1 mm RMS).
TEST(StateEstimator, LearnsTheCamerasNoise) {
  const Model model;
  const Script script = testing_support::LiftAndCircle(model.m.get());
  struct Run {
    double found = 0, frames = 0, noise_at_2s = 0;
    Errors errors;
  };
  const auto run = [&](double noise_time_constant) {
    SyntheticMocapSettings noisy;
    noisy.noise = 0.0008;
    StateEstimatorSettings settings;
    settings.noise_time_constant = noise_time_constant;
    Run r;
    SimulateWith(model, script, noisy, settings, 6.0,
                 [&](double t, const Truth& truth, const PlannerState& s, const StateEstimator& estimator) {
                   if (std::abs(t - 2.0) < 1e-9) r.noise_at_2s = estimator.status().marker_noise;
                   if (t < 2.0) return;
                   r.found += estimator.status().object.found_in_last_frame;
                   ++r.frames;
                   Accumulate(model, script, t, truth, s, &r.errors);
                 });
    std::printf("time constant %.2f s: noise at 2 s %.3f mm, object found in %.1f%% of frames after, %.3f mm RMS\n",
                noise_time_constant, 1e3 * r.noise_at_2s, 100 * r.found / r.frames, 1e3 * r.errors.position_rms());
    return r;
  };
  const Run learnt = run(StateEstimatorSettings{}.noise_time_constant);
  const Run fixed = run(0.0);
  EXPECT_NEAR(learnt.noise_at_2s, 0.0008, 0.0001);
  EXPECT_DOUBLE_EQ(fixed.noise_at_2s, 0.0003);
  EXPECT_GT(learnt.found / learnt.frames, 0.97);
  EXPECT_LT(fixed.found / fixed.frames, 0.9);
  EXPECT_LT(learnt.errors.position_rms(), 0.001);
  EXPECT_LT(learnt.errors.position_rms(), 0.5 * fixed.errors.position_rms());
}

// At 1 mm of camera noise, before the noise is learnt (the gates set for 0.3 mm), a base's three
// markers, flat and nearly equilateral, could be taken turned over: the base 4 cm too high, for
// good. Its upright constraint (base_max_tilt) refuses that; without it some of these seeds
// show it.
TEST(StateEstimator, BasesAreNeverTakenTurnedOver) {
  const Model model;
  const Script script = testing_support::LiftAndCircle(model.m.get());
  const Truth nominal = script(0.0);
  const auto runs_with_a_base_off = [&](double base_max_tilt) {
    int runs = 0;
    for (uint32_t seed = 1; seed <= 12; ++seed) {
      SyntheticMocapSettings noisy;
      noisy.noise = 0.001;
      noisy.seed = seed;
      StateEstimatorSettings settings;
      settings.base_max_tilt = base_max_tilt;
      double worst = 0;
      SimulateWith(model, script, noisy, settings, 1.0,
                   [&](double, const Truth&, const PlannerState& s, const StateEstimator&) {
                     for (int i = 0; i < 4; ++i) {
                       const Eigen::Vector3d p(s.mocap_pos.data() + 3 * model.BaseMocap(i));
                       worst = std::max(worst, (p - nominal.base_pos[i]).norm());
                     }
                   });
      runs += worst > 0.01;
    }
    return runs;
  };
  const int unconstrained = runs_with_a_base_off(std::numeric_limits<double>::infinity());
  const int upright = runs_with_a_base_off(StateEstimatorSettings{}.base_max_tilt);
  std::printf("runs with a base more than 1 cm off: %d of 12 unconstrained, %d upright\n", unconstrained, upright);
  EXPECT_GT(unconstrained, 0);
  EXPECT_EQ(upright, 0);
}

TEST(StateEstimator, HoldsThroughA50msOcclusion) {
  const Model model;
  const Script script = testing_support::LiftAndCircle(model.m.get());
  SyntheticMocap mocap(model.m.get(), SyntheticMocapSettings{});
  mocap.Hide(3.0, 3.05, "object_marker");
  StateEstimator estimator(model.m.get(), model.platform);
  double worst = 0, oldest = 0;
  bool reacquired = false;
  Simulate(model, &estimator, &mocap, script, 3.5, [&](double t, const Truth& truth, const PlannerState& s) {
    if (t < 3.0) return;
    const ObjectEstimatorStatus& object = estimator.status().object;
    if (t <= 3.08) {
      worst = std::max(worst, (ObjectPos(model, s) - truth.object_pos).norm());
      oldest = std::max(oldest, object.age);
    }
    if (t >= 3.1) {
      reacquired = reacquired || (object.found_in_last_frame && object.age < 0.02);
      EXPECT_LT((ObjectPos(model, s) - truth.object_pos).norm(), 0.003) << t;
    }
  });
  std::printf("50 ms occlusion: largest error %.3f mm, oldest pose %.1f ms\n", 1e3 * worst, 1e3 * oldest);
  EXPECT_LT(worst, 0.003);
  EXPECT_GT(oldest, 0.05);  // the occlusion was noticed: the pose aged
  EXPECT_TRUE(reacquired);
}

TEST(StateEstimator, ReacquiresAMovedBase) {
  // at 2 s the base of arm 1 is moved by 2 cm and turned by 10 degrees (and its arm with it).
  const Model model;
  const Script circle = testing_support::LiftAndCircle(model.m.get());
  const Truth nominal = Nominal(model.m.get());
  const Eigen::Vector3d moved_pos = nominal.base_pos[1] + Eigen::Vector3d(0.012, -0.016, 0.0);
  const Eigen::Quaterniond moved_quat = Eigen::AngleAxisd(10 * kDegree, Eigen::Vector3d::UnitZ()) * nominal.base_quat[1];
  const Script script = [&](double t) {
    Truth truth = circle(t);
    if (t >= 2.0) {
      truth.base_pos[1] = moved_pos;
      truth.base_quat[1] = moved_quat;
    }
    return truth;
  };
  SyntheticMocap mocap(model.m.get(), SyntheticMocapSettings{});
  StateEstimator estimator(model.m.get(), model.platform);
  double settled_at = -1, worst_after = 0, worst_other = 0;
  Simulate(model, &estimator, &mocap, script, 3.0, [&](double t, const Truth&, const PlannerState& s) {
    const int mocap_id = model.BaseMocap(1);
    const Eigen::Vector3d pos(s.mocap_pos.data() + 3 * mocap_id);
    const Eigen::Quaterniond quat = QuatFromMj(s.mocap_quat.data() + 4 * mocap_id);
    const bool good = (pos - moved_pos).norm() < 0.0005 && AngleBetween(quat, moved_quat) < 0.5 * kDegree;
    if (t >= 2.0 && settled_at < 0 && good) settled_at = t;
    if (t >= 2.5) worst_after = std::max(worst_after, (pos - moved_pos).norm());
    for (const int other : {0, 2, 3}) {
      const Eigen::Vector3d p(s.mocap_pos.data() + 3 * model.BaseMocap(other));
      worst_other = std::max(worst_other, (p - nominal.base_pos[other]).norm());
    }
  });
  std::printf("moved base re-estimated %.0f ms after the move\n", 1e3 * (settled_at - 2.0));
  ASSERT_GT(settled_at, 0.0) << "the moved base was never re-estimated";
  EXPECT_LT(settled_at - 2.0, 0.5);
  EXPECT_LT(worst_after, 0.0005);
  EXPECT_LT(worst_other, 0.001);  // the other bases stayed where they are
  EXPECT_EQ(estimator.status().bases[1].num_moves, 1);
  EXPECT_TRUE(estimator.status().bases[1].found_in_last_frame);
  EXPECT_LT(AngleBetween(estimator.base(1).orientation(), moved_quat), 0.3 * kDegree);
}

TEST(StateEstimator, FindsBasesAwayFromTheirModelPoses) {
  // the bases stand 3-5 cm and up to 15 degrees from where the model puts them (beyond the
  // labeling's prior gate): they are found by the search around their poses.
  const Model model;
  const Script circle = testing_support::LiftAndCircle(model.m.get());
  const Script script = [&](double t) {
    Truth truth = circle(t);
    for (int i = 0; i < kArms; ++i) {
      truth.base_pos[i] += Eigen::Vector3d(0.03 * std::cos(i), 0.03 * std::sin(i), 0.0) * (1 + 0.2 * i);
      truth.base_quat[i] = Eigen::AngleAxisd((5 + 3 * i) * kDegree, Eigen::Vector3d::UnitZ()) * truth.base_quat[i];
    }
    return truth;
  };
  SyntheticMocap mocap(model.m.get(), SyntheticMocapSettings{});
  StateEstimator estimator(model.m.get(), model.platform);
  Simulate(model, &estimator, &mocap, script, 0.5, [](double, const Truth&, const PlannerState&) {});
  const Truth truth = script(0.5);
  for (int i = 0; i < kArms; ++i) {
    EXPECT_TRUE(estimator.status().bases[i].seen) << i;
    EXPECT_LT((estimator.base(i).position() - truth.base_pos[i]).norm(), 0.0005) << i;
    EXPECT_LT(AngleBetween(estimator.base(i).orientation(), truth.base_quat[i]), 0.5 * kDegree) << i;
  }
}

TEST(StateEstimator, ReacquiresAnObjectThatJumped) {
  // the object is knocked 4 cm sideways between two frames: the filter gates the poses out at
  // first (max_rejections), then restarts from them.
  const Model model;
  const Script rest = testing_support::LiftAndCircle(model.m.get());
  const Script script = [&](double t) {
    Truth truth = rest(std::min(t, 0.4));
    if (t >= 1.0) truth.object_pos += Eigen::Vector3d(0.04, 0.0, 0.0);
    return truth;
  };
  SyntheticMocap mocap(model.m.get(), SyntheticMocapSettings{});
  StateEstimator estimator(model.m.get(), model.platform);
  double within_3mm = -1, within_1mm = -1;
  Simulate(model, &estimator, &mocap, script, 1.5, [&](double t, const Truth& truth, const PlannerState& s) {
    const double error = (ObjectPos(model, s) - truth.object_pos).norm();
    if (t >= 1.0 && within_3mm < 0 && error < 0.003) within_3mm = t;
    if (t >= 1.0 && within_1mm < 0 && error < 0.001) within_1mm = t;
    if (within_1mm > 0 && t > within_1mm + 0.1) {
      EXPECT_LT(error, 0.0025) << t;  // and stays there
    }
  });
  std::printf("object jump: within 3 mm after %.0f ms, within 1 mm after %.0f ms\n", 1e3 * (within_3mm - 1.0),
              1e3 * (within_1mm - 1.0));
  ASSERT_GT(within_3mm, 0.0);
  ASSERT_GT(within_1mm, 0.0);
  // 11 ms delay, 9 frames gated out (38 ms), then a restart from single poses
  EXPECT_LT(within_3mm - 1.0, 0.08);
  EXPECT_LT(within_1mm - 1.0, 0.3);
  EXPECT_GT(estimator.status().object.num_rejected, 0);
}

TEST(StateEstimator, UsesTheCaptureClockWhenConfigured) {
  // the tracker stamps frames on its own clock, 50 s ahead; configured with that offset the
  // estimator tracks as well as from arrival times.
  const Model model;
  const Script script = testing_support::LiftAndCircle(model.m.get());
  SyntheticMocapSettings mocap_settings;
  mocap_settings.latency = 0.02;
  SyntheticMocap mocap(model.m.get(), mocap_settings);
  StateEstimatorSettings settings;
  settings.mocap_timing = MocapTiming::kCaptureTime;
  settings.capture_clock_offset = 50.0;
  settings.assumed_latency = 0.0;  // not used in this mode
  StateEstimator estimator(model.m.get(), model.platform, settings);
  Errors errors;
  PlannerState estimate;
  estimate.Allocate(model.m.get());
  MocapFrame frame;
  for (int k = 0; k <= 4000; ++k) {
    const double t = 0.001 * k;
    const Truth truth = script(t);
    for (int arm = 0; arm < kArms; ++arm) estimator.AddEncoders(arm, Encoders(truth, arm, t));
    mocap.Capture(t, script);
    while (mocap.Poll(t, &frame)) {
      frame.capture_time += 50.0;  // stamped on the tracker's clock
      ASSERT_EQ(estimator.AddMocapFrame(frame), InputStatus::kAccepted);
      EXPECT_NEAR(estimator.status().last_frame_time, frame.capture_time - 50.0, 1e-9);
    }
    if (k % 10 == 0 && t >= 2.0) {
      estimator.Estimate(t, &estimate);
      Accumulate(model, script, t, truth, estimate, &errors);
    }
  }
  std::printf("capture-clock timing, 20 ms delay: position rms %.3f mm\n", 1e3 * errors.position_rms());
  EXPECT_LT(errors.position_rms(), 0.001);
}

TEST(StateEstimator, RejectsNonFiniteInput) {
  const Model model;
  const Script script = testing_support::LiftAndCircle(model.m.get());
  SyntheticMocap mocap(model.m.get(), SyntheticMocapSettings{});
  StateEstimator estimator(model.m.get(), model.platform);
  Simulate(model, &estimator, &mocap, script, 0.5, [](double, const Truth&, const PlannerState&) {});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  MocapFrame frame;
  mocap.Capture(0.6, script);
  ASSERT_TRUE(mocap.Poll(0.6, &frame));
  ASSERT_EQ(estimator.AddMocapFrame(frame), InputStatus::kAccepted);
  PlannerState before, after;
  before.Allocate(model.m.get());
  after.Allocate(model.m.get());
  ASSERT_TRUE(estimator.Estimate(0.6, &before));
  const int accepted = estimator.status().frames_accepted;

  MocapFrame bad = frame;
  bad.points[0].y() = nan;
  bad.frame_number += 1;
  bad.arrival_time += 0.004;
  EXPECT_EQ(estimator.AddMocapFrame(bad), InputStatus::kNonFinite);
  bad = frame;
  bad.arrival_time = nan;
  EXPECT_EQ(estimator.AddMocapFrame(bad), InputStatus::kNonFinite);
  bad = frame;
  bad.capture_time = inf;
  EXPECT_EQ(estimator.AddMocapFrame(bad), InputStatus::kNonFinite);
  bad = frame;
  bad.arrival_time = 0.1;  // before frames already taken
  EXPECT_EQ(estimator.AddMocapFrame(bad), InputStatus::kOutOfOrder);
  EXPECT_EQ(estimator.AddMocapFrame(frame), InputStatus::kDuplicate);  // the same frame again
  EXPECT_EQ(estimator.status().frames_rejected, 5);
  EXPECT_EQ(estimator.status().last_frame_input, InputStatus::kDuplicate);
  EXPECT_EQ(estimator.status().frames_accepted, accepted);

  EncoderSample sample = Encoders(script(0.5), 0, nan);
  EXPECT_EQ(estimator.AddEncoders(0, sample), InputStatus::kNonFinite);
  sample.time = inf;
  EXPECT_EQ(estimator.AddEncoders(0, sample), InputStatus::kNonFinite);
  sample.time = 0.2;
  EXPECT_EQ(estimator.AddEncoders(0, sample), InputStatus::kOutOfOrder);
  sample.time = 0.5;
  EXPECT_EQ(estimator.AddEncoders(0, sample), InputStatus::kDuplicate);
  EXPECT_EQ(estimator.status().arms[0].last_input, InputStatus::kDuplicate);

  // nothing of it reached the state
  ASSERT_TRUE(estimator.Estimate(0.6, &after));
  EXPECT_EQ(before.state, after.state);
  EXPECT_EQ(before.mocap_pos, after.mocap_pos);
  EXPECT_TRUE(IsFinite(after.state.data(), static_cast<int>(after.state.size())));
  // a non-finite time leaves the output alone
  PlannerState untouched = after;
  EXPECT_FALSE(estimator.Estimate(nan, &untouched));
  EXPECT_EQ(untouched.state, after.state);
  EXPECT_EQ(untouched.time, after.time);
}

TEST(StateEstimator, LeavesOtherMocapBodiesAndJointsAlone) {
  const Model model;
  const Script script = testing_support::LiftAndCircle(model.m.get());
  SyntheticMocap mocap(model.m.get(), SyntheticMocapSettings{});
  StateEstimator estimator(model.m.get(), model.platform);
  Simulate(model, &estimator, &mocap, script, 0.3, [](double, const Truth&, const PlannerState&) {});
  PlannerState s;
  s.Allocate(model.m.get());
  const int target = model.m->body_mocapid[mj_name2id(model.m.get(), mjOBJ_BODY, "target")];
  ASSERT_GE(target, 0);
  s.mocap_pos[3 * target + 2] = 0.123;
  s.mocap_quat[4 * target] = 0.5;
  ASSERT_TRUE(estimator.Estimate(0.3, &s));
  EXPECT_EQ(s.mocap_pos[3 * target + 2], 0.123);
  EXPECT_EQ(s.mocap_quat[4 * target], 0.5);
  EXPECT_DOUBLE_EQ(s.time, 0.3);
  // the arms from the encoders, the object from the mocap
  const Truth truth = script(0.3);
  EXPECT_NEAR(s.state[model.ArmQpos(2, 1)], truth.arms[2][1], 0.001);
  EXPECT_LT((ObjectPos(model, s) - truth.object_pos).norm(), 0.002);
}

}  // namespace
}  // namespace dexmpc
