#include "dexmpc/calibration/kinematic_fit.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <utility>

#include <ceres/ceres.h>

#include "dexmpc/calibration/arm_gravity_fit.h"
#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"
#include "dexmpc/estimation/procrustes.h"
#include "dexmpc/robot/arm_chain.h"

namespace dexmpc {
namespace {

constexpr const char* kJointNames[kArmJoints] = {"yaw", "thigh", "shin"};
constexpr double kMaxSampleGap = 0.005;  // s: encoders are not interpolated across a longer gap
constexpr double kMinSweep = 10;         // s of sweep the fit needs

double Scalar(double v) { return v; }
template <int N>
double Scalar(const ceres::Jet<double, N>& v) { return v.a; }

// An arm's encoder readings (nominal decoding, Phantom joints) over time.
struct ArmSeries {
  std::vector<double> time;
  std::vector<JointArray> read;
};

// The sizes of one arm's parameter blocks (Ceres's) and of a residual.
constexpr int kOffsetSize = 2;          // yaw, thigh (rad); the shin's is held at 0
constexpr int kScaleSize = kArmJoints;  // each joint's ratio scale
constexpr int kMarkerSize = 3;          // the fingertip marker, shin frame (m)
constexpr int kBaseSize = 5;            // offset (m, 3), tilt x, tilt y (rad)
constexpr int kLatencySize = 1;         // the mocap's delay (s), shared by the arms
constexpr int kResidualSize = 3;        // predicted - seen marker, world (m)

// The parameters of one arm, as Ceres's blocks.
struct ArmParameters {
  double offset[kOffsetSize] = {0, 0};
  double scale[kScaleSize] = {1, 1, 1};
  double marker[kMarkerSize] = {0, 0, 0};
  double base[kBaseSize] = {0, 0, 0, 0, 0};
};

struct ArmContext {
  ArmChain chain;
  ArmSeries series;
  JointArray jig{};
};

// The marker's world position at arrival - latency, the encoders interpolated linearly (and
// extrapolated from the first or last two samples outside their span, so that the fit's function
// is defined for any latency); false when that time is outside the span or spans a gap, for
// labeling.
template <typename T>
bool PredictMarker(const ArmContext& arm, double arrival, const T* offset, const T* scale, const T* marker,
                   const T* base, const T* latency, Vector3<T>* out) {
  const T time = T(arrival) - latency[0];
  const std::vector<double>& times = arm.series.time;
  const auto it = std::upper_bound(times.begin(), times.end(), Scalar(time));
  const bool inside = it != times.begin() && it != times.end();
  const size_t k = std::clamp<size_t>(static_cast<size_t>(it - times.begin()), 1, times.size() - 1) - 1;
  const bool continuous = times[k + 1] - times[k] <= kMaxSampleGap;
  const T w = (time - times[k]) / (times[k + 1] - times[k]);
  T p[kArmJoints];
  for (int j = 0; j < kArmJoints; ++j) {
    const T read = arm.series.read[k][j] + w * (arm.series.read[k + 1][j] - arm.series.read[k][j]);
    const T o = j < kOffsetSize ? offset[j] : T(0);
    p[j] = arm.jig[j] + o + (read - arm.jig[j]) / scale[j];
  }
  const T theta[kArmJoints] = {p[0], p[1], p[2] + p[1]};  // model joints (phantom_kinematics.h)
  BaseCorrection<T> correction;
  correction.offset = Vector3<T>(base[0], base[1], base[2]);
  correction.tilt_x = base[3];
  correction.tilt_y = base[4];
  *out = ShinPointInWorld<T>(arm.chain, correction, theta, Vector3<T>(marker[0], marker[1], marker[2]));
  return inside && continuous;
}

struct MarkerResidual {
  const ArmContext* arm;
  double arrival;
  Eigen::Vector3d seen;

  template <typename T>
  bool operator()(const T* offset, const T* scale, const T* marker, const T* base, const T* latency, T* r) const {
    Vector3<T> x;
    PredictMarker(*arm, arrival, offset, scale, marker, base, latency, &x);
    for (int k = 0; k < kResidualSize; ++k) r[k] = x[k] - seen[k];
    return true;
  }
};

Eigen::Vector3d Predict(const ArmContext& arm, const ArmParameters& p, double latency, double arrival, bool* ok) {
  Vector3<double> x;
  *ok = PredictMarker<double>(arm, arrival, p.offset, p.scale, p.marker, p.base, &latency, &x);
  return x;
}

struct Observation {
  int frame = 0;  // index into the log's frames
  Eigen::Vector3d point;
};

// Measures every arm's base from its markers (step 1); sets chain.base_pos/base_rot and adds the
// markers' measured positions to *base_markers.
void MeasureBases(const mjModel* m, const ExplorationLog& log, double gate, std::vector<ArmContext>* arms,
                  std::vector<Eigen::Vector3d>* base_markers) {
  for (ArmContext& arm : *arms) {
    const std::string prefix = arm.chain.arm.name + "_base_marker";
    const int base_body = arm.chain.arm.base_body;
    std::vector<Eigen::Vector3d> local, sum;
    std::vector<int> count;
    for (int s = 0; s < m->nsite; ++s) {
      const char* name = mj_id2name(m, mjOBJ_SITE, s);
      if (!name || std::string(name).rfind(prefix, 0) != 0 || m->site_bodyid[s] != base_body) continue;
      local.push_back(Eigen::Map<const Eigen::Vector3d>(m->site_pos + 3 * s));
      sum.push_back(Eigen::Vector3d::Zero());
      count.push_back(0);
    }
    if (local.size() < 3) continue;  // the model's base pose stays
    for (const MocapFrame& frame : log.frames) {
      for (size_t k = 0; k < local.size(); ++k) {
        const Eigen::Vector3d expected = arm.chain.base_pos + arm.chain.base_rot * local[k];
        double best = gate;
        int found = -1;
        for (int i = 0; i < frame.num_points(); ++i) {
          const double d = (frame.points[i] - expected).norm();
          if (d < best) best = d, found = i;
        }
        if (found >= 0) sum[k] += frame.points[found], ++count[k];
      }
    }
    Eigen::Matrix3Xd body(3, local.size()), seen(3, local.size());
    Eigen::VectorXd weight(local.size());
    for (size_t k = 0; k < local.size(); ++k) {
      body.col(k) = local[k];
      seen.col(k) = count[k] > 0 ? Eigen::Vector3d(sum[k] / count[k]) : Eigen::Vector3d::Zero();
      weight[k] = count[k];
      if (count[k] > 0) base_markers->push_back(seen.col(k));
    }
    const RigidFit fit = FitRigidTransform(body, seen, weight);
    if (fit.ok()) {
      arm.chain.base_rot = fit.rotation;
      arm.chain.base_pos = fit.position;
    }
  }
}

// Labels every arm's fingertip marker in every frame (step 2).
std::vector<std::vector<Observation>> Label(const ExplorationLog& log, const std::vector<ArmContext>& arms,
                                            const std::vector<ArmParameters>& params, double latency, double gate,
                                            const std::vector<Eigen::Vector3d>& base_markers,
                                            const KinematicFitSettings& s) {
  const int n = static_cast<int>(arms.size());
  std::vector<std::vector<Observation>> out(n);
  std::vector<Eigen::Vector3d> predicted(n);
  std::vector<bool> ok(n);
  std::vector<int> nearest(n);
  for (size_t f = 0; f < log.frames.size(); ++f) {
    const MocapFrame& frame = log.frames[f];
    for (int a = 0; a < n; ++a) {
      bool valid = false;
      predicted[a] = Predict(arms[a], params[a], latency, frame.arrival_time, &valid);
      ok[a] = valid;
    }
    for (int a = 0; a < n; ++a) {
      nearest[a] = -1;
      if (!ok[a]) continue;
      bool crowded = false;
      for (int b = 0; b < n; ++b) crowded |= b != a && ok[b] && (predicted[b] - predicted[a]).norm() < s.separation;
      if (crowded) continue;
      double best = gate;
      for (int i = 0; i < frame.num_points(); ++i) {
        const double d = (frame.points[i] - predicted[a]).norm();
        if (d >= best) continue;
        bool on_base = false;
        for (const Eigen::Vector3d& marker : base_markers) on_base |= (frame.points[i] - marker).norm() < s.base_marker_gate;
        if (!on_base) best = d, nearest[a] = i;
      }
    }
    for (int a = 0; a < n; ++a) {
      if (nearest[a] < 0) continue;
      bool shared = false;
      for (int b = 0; b < n; ++b) shared |= b != a && nearest[b] == nearest[a];
      if (!shared) out[a].push_back({static_cast<int>(f), frame.points[nearest[a]]});
    }
  }
  return out;
}

ceres::Solver::Options SolverOptions(const KinematicFitSettings& s) {
  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
    options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  } else {
    options.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  }
  options.max_num_iterations = s.max_iterations;
  options.function_tolerance = 1e-10;
  options.gradient_tolerance = 1e-12;
  options.parameter_tolerance = 1e-10;
  options.num_threads = s.threads;
  options.logging_type = ceres::SILENT;
  return options;
}

// Joint motion over the fitted part: the range of each joint's reading.
JointArray Motion(const ArmSeries& series, double end_time) {
  JointArray low, high;
  low.fill(INFINITY), high.fill(-INFINITY);
  for (size_t k = 0; k < series.time.size() && series.time[k] < end_time; ++k) {
    for (int j = 0; j < kArmJoints; ++j) low[j] = std::min(low[j], series.read[k][j]), high[j] = std::max(high[j], series.read[k][j]);
  }
  JointArray range;
  for (int j = 0; j < kArmJoints; ++j) range[j] = high[j] - low[j];
  return range;
}

std::string Degrees(double rad) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", rad * 180 / std::numbers::pi);
  return buffer;
}

// The fingertip's centre from the fitted marker: the model's marker-to-fingertip offset, turned by
// the marker's turn about the shin's axis (most of which is the shin's jig error, held in the
// marker: the encoder_offset[shin] note).
Eigen::Vector3d Fingertip(const ArmChain& chain, const Eigen::Vector3d& marker) {
  const ArmChainLink& shin = chain.link[2];
  const auto planar = [&](const Eigen::Vector3d& v) {
    const Eigen::Vector3d r = v - shin.anchor;
    return Eigen::Vector3d(r - shin.axis * shin.axis.dot(r));
  };
  const Eigen::Vector3d from = planar(chain.tip_marker), to = planar(marker);
  const double turn = std::atan2(shin.axis.dot(from.cross(to)), from.dot(to));
  return marker - AxisRotation<double>(shin.axis, turn) * (chain.tip_marker - chain.tip);
}

// The arms' gravity (arm_gravity_fit.h) on the model with c's kinematics, when the log has the
// torques.
void FitGravityOnCalibratedModel(const mjModel* m, const Platform& platform, const ExplorationLog& log,
                                 const std::vector<ArmCalibration>& nominal, KinematicCalibration* c) {
  const bool torques = !log.torques.empty() && std::none_of(log.torques.begin(), log.torques.end(),
                                                            [](const auto& arm) { return arm.empty(); });
  if (!torques || log.still.empty()) {
    for (ArmKinematicCalibration& arm : c->arms) {
      arm.fixed.push_back(std::string("gravity_moment: the log has no ") + (torques ? "still poses" : "torques") +
                          "; held at 0 (the planning model's gravity)");
    }
    return;
  }
  ModelPtr calibrated = CopyModel(m);
  ApplyToModel(*c, calibrated.get(), platform, platform.path());
  const std::vector<ModelArm>& arms = platform.arms();
  std::vector<ArmCalibration> encoders;
  for (size_t a = 0; a < arms.size(); ++a) encoders.push_back(EncoderCalibrationFor(nominal[a], *c->arm(arms[a].name)));
  const std::vector<ArmGravityFit> fits = FitArmGravity(calibrated.get(), arms, log, encoders);
  for (size_t a = 0; a < arms.size(); ++a) {
    ArmKinematicCalibration& arm = c->arms[a];
    if (fits[a].poses < kMinStillPoses) {
      arm.warnings.push_back(arm.name + ": " + std::to_string(fits[a].poses) + " still poses away from the joints' range ends; " +
                             "gravity_moment needs " + std::to_string(kMinStillPoses) + " and is held at 0");
      continue;
    }
    arm.gravity_moment = fits[a].moments;
    arm.gravity_moment_std = fits[a].moments_std;
    arm.gravity_residual_rms = fits[a].residual_rms;
  }
}

// The run up to the sweep's end, for the kinematics: the still poses after it are the gravity's
// (a log without them, sweep_end 0, ends with its sweep).
ExplorationLog SweepPart(const ExplorationLog& run) {
  ExplorationLog log = run;
  if (!(log.sweep_end > 0)) log.sweep_end = log.end_time;
  const auto after = std::find_if(log.frames.begin(), log.frames.end(),
                                  [&](const MocapFrame& f) { return f.arrival_time > log.sweep_end; });
  log.frames.erase(after, log.frames.end());
  return log;
}

// Throws InputError unless the log has the model's arms, frames and a long enough sweep.
void CheckRun(const ExplorationLog& log, int arms, const std::vector<ArmCalibration>& nominal, const std::string& model_path) {
  if (static_cast<int>(log.encoders.size()) != arms || static_cast<int>(nominal.size()) != arms) {
    throw InputError(model_path, "arm", "the log or the nominal calibrations have another number of arms than the model");
  }
  if (log.frames.empty()) throw InputError("", "mocap", "the log has no motion-capture frame");
  const double sweep = log.sweep_end - log.sweep_start;
  if (!(sweep >= kMinSweep)) {
    throw InputError("", "duration", "the run's sweep lasted " + std::to_string(sweep) + " s; the fit needs at least " +
                                         std::to_string(kMinSweep) + " s (about 60 s recommended)");
  }
}

// Each arm's chain and encoder readings (nominal decoding).
std::vector<ArmContext> ReadArms(const std::vector<ArmChain>& chains, const ExplorationLog& log,
                                 const std::vector<ArmCalibration>& nominal) {
  std::vector<ArmContext> arms(chains.size());
  for (size_t a = 0; a < chains.size(); ++a) {
    ArmContext& arm = arms[a];
    arm.chain = chains[a];
    arm.jig = PhantomJigPose();
    if (log.encoders[a].size() < 2) throw InputError("", arm.chain.arm.name, "the log has no encoder samples of this arm");
    for (const EncoderSample& sample : log.encoders[a]) {
      arm.series.time.push_back(sample.time);
      arm.series.read.push_back(CountsToAngles(sample.counts, nominal[a]));
    }
  }
  return arms;
}

// The parameters at the model's values: no offset, unit scales, the model's marker, the base as
// measured.
std::vector<ArmParameters> NominalParameters(const std::vector<ArmContext>& arms) {
  std::vector<ArmParameters> params(arms.size());
  for (size_t a = 0; a < arms.size(); ++a) Eigen::Map<Eigen::Vector3d>(params[a].marker) = arms[a].chain.tip_marker;
  return params;
}

// Per arm and joint: whether the joint moved too little over the fitted part for its ratio scale.
using HeldScales = std::vector<std::array<bool, kArmJoints>>;

// The result's arms, named, with what the fit holds fixed (`fixed`, and a warning per held ratio
// scale in *held).
KinematicCalibration StartResult(const std::string& model_path, const std::vector<ArmContext>& arms,
                                 double validation_start, const KinematicFitSettings& s, HeldScales* held) {
  KinematicCalibration result;
  result.model = model_path;
  result.latency_fitted = s.fit_latency;
  result.arms.resize(arms.size());
  held->assign(arms.size(), {});
  for (size_t a = 0; a < arms.size(); ++a) {
    ArmKinematicCalibration& out = result.arms[a];
    out.name = arms[a].chain.arm.name;
    out.jig = arms[a].jig;
    const JointArray motion = Motion(arms[a].series, validation_start);
    for (int j = 0; j < kArmJoints; ++j) {
      (*held)[a][j] = motion[j] < s.min_joint_motion;
      if ((*held)[a][j]) {
        out.warnings.push_back(out.name + " " + kJointNames[j] + ": moved " + Degrees(motion[j]) +
                               " degrees only; its ratio_scale is held at 1 (not identifiable from this run)");
      }
    }
    out.fixed = {
        "encoder_offset[shin]: the same motion as tip_marker turning about the shin's axis; held at 0, so "
        "tip_marker carries the shin's jig error",
        "base yaw: the same motion as encoder_offset[yaw]; the base's yaw is the base markers'",
        "fingertip orientation: one marker does not show it; fingertip = tip_marker - the model's "
        "marker-to-fingertip offset, turned by the marker's turn about the shin's axis",
    };
  }
  return result;
}

// The fit through its steps. The Ceres problem points into params, latency and huber: the state
// stays where it was made.
struct FitState {
  FitState(std::vector<ArmParameters> initial, double initial_latency, double robust_scale)
      : params(std::move(initial)), latency(initial_latency), huber(robust_scale) {}
  FitState(const FitState&) = delete;
  FitState& operator=(const FitState&) = delete;

  std::vector<ArmParameters> params;
  double latency;
  std::vector<std::vector<Observation>> labels;  // the last pass's
  ceres::HuberLoss huber;
  std::unique_ptr<ceres::Problem> problem;  // the last pass's
};

// Adds arm a's labeled observations before validation_start to the problem; returns how many.
int AddArmResiduals(const ExplorationLog& log, const ArmContext& arm, double validation_start, bool robust,
                    ArmParameters* p, FitState* fit, const std::vector<Observation>& labels) {
  int fitted = 0;
  for (const Observation& o : labels) {
    const double arrival = log.frames[o.frame].arrival_time;
    if (arrival >= validation_start) continue;
    auto* cost = new ceres::AutoDiffCostFunction<MarkerResidual, kResidualSize, kOffsetSize, kScaleSize, kMarkerSize,
                                                 kBaseSize, kLatencySize>(new MarkerResidual{&arm, arrival, o.point});
    fit->problem->AddResidualBlock(cost, robust ? &fit->huber : nullptr, p->offset, p->scale, p->marker, p->base,
                                   &fit->latency);
    ++fitted;
  }
  return fitted;
}

// Holds the ratio scales of the joints that barely moved at 1.
void HoldScales(const std::array<bool, kArmJoints>& held, ArmParameters* p, ceres::Problem* problem) {
  std::vector<int> constant;
  for (int j = 0; j < kArmJoints; ++j) {
    if (held[j]) constant.push_back(j);
  }
  if (static_cast<int>(constant.size()) == kArmJoints) {
    problem->SetParameterBlockConstant(p->scale);
  } else if (!constant.empty()) {
    problem->SetManifold(p->scale, new ceres::SubsetManifold(kScaleSize, constant));
  }
}

// Steps 2-3, twice: labels from the nominal parameters, then from the first fit's.
void SolvePasses(const ExplorationLog& log, const std::vector<ArmContext>& arms,
                 const std::vector<Eigen::Vector3d>& base_markers, const HeldScales& held, double validation_start,
                 const KinematicFitSettings& s, FitState* fit, KinematicCalibration* result) {
  for (int pass = 0; pass < 2; ++pass) {
    fit->labels = Label(log, arms, fit->params, fit->latency, pass == 0 ? s.first_gate : s.final_gate, base_markers, s);
    ceres::Problem::Options options;
    options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    fit->problem = std::make_unique<ceres::Problem>(options);
    for (size_t a = 0; a < arms.size(); ++a) {
      // the first pass's residuals are millimetres, where a robust loss of the noise's scale
      // converges slowly (like least absolute values): plain least squares on its wide-gate labels
      const int fitted = AddArmResiduals(log, arms[a], validation_start, pass > 0, &fit->params[a], fit, fit->labels[a]);
      if (fitted < s.min_observations) {
        throw InputError("", arms[a].chain.arm.name + "_tip_marker",
                         "labeled in " + std::to_string(fitted) + " of " + std::to_string(log.frames.size()) +
                             " frames; the fit needs " + std::to_string(s.min_observations) +
                             ": was the marker occluded, or the arm not moving?");
      }
      result->arms[a].fit_observations = fitted;
      HoldScales(held[a], &fit->params[a], fit->problem.get());
    }
    if (!s.fit_latency) fit->problem->SetParameterBlockConstant(&fit->latency);
    ceres::Solver::Summary summary;
    ceres::Solve(SolverOptions(s), fit->problem.get(), &summary);
    result->iterations += static_cast<int>(summary.iterations.size()) - 1;
    if (!summary.IsSolutionUsable()) {
      throw InputError("", "fit", "the least-squares fit failed: " + summary.message);
    }
  }
}

// Step 4's residuals: arm a's fit and validation figures into *out; returns the arm's residual
// variance per degree of freedom (the covariance's scale).
double AssessArm(const ExplorationLog& log, const ArmContext& arm, const ArmParameters& params,
                 const ArmParameters& nominal_params, double latency, const std::vector<Observation>& labels,
                 const std::array<bool, kArmJoints>& held, double validation_start, const KinematicFitSettings& s,
                 ArmKinematicCalibration* out) {
  double fit_sum = 0, val_sum = 0, val_max = 0, diff_sum = 0, nominal_sum = 0;
  int val_count = 0, diff_count = 0, outliers = 0;
  Eigen::Vector3d previous_residual = Eigen::Vector3d::Zero();
  int previous_frame = -2;
  for (const Observation& o : labels) {
    const MocapFrame& frame = log.frames[o.frame];
    bool ok = false;
    const Eigen::Vector3d r = Predict(arm, params, latency, frame.arrival_time, &ok) - o.point;
    if (!ok) continue;
    if (frame.arrival_time < validation_start) {
      fit_sum += r.squaredNorm();
      outliers += r.norm() > 3 * s.robust_scale;
      continue;
    }
    val_sum += r.squaredNorm();
    nominal_sum += (Predict(arm, nominal_params, s.initial_latency, frame.arrival_time, &ok) - o.point).squaredNorm();
    val_max = std::max(val_max, r.norm());
    ++val_count;
    // consecutive frames: the difference of their residuals is the markers' noise (twice its
    // variance), the kinematic error being smooth
    if (previous_frame >= 0 && frame.frame_number == log.frames[previous_frame].frame_number + 1) {
      diff_sum += (r - previous_residual).squaredNorm();
      ++diff_count;
    }
    previous_residual = r;
    previous_frame = o.frame;
  }
  const int free_scales = kScaleSize - static_cast<int>(std::count(held.begin(), held.end(), true));
  const int p = kOffsetSize + free_scales + kMarkerSize + kBaseSize;
  out->residual_rms = std::sqrt(fit_sum / std::max(1, out->fit_observations));
  out->outliers = outliers;
  out->validation_observations = val_count;
  out->validation_rms = val_count > 0 ? std::sqrt(val_sum / val_count) : 0;
  out->validation_max = val_max;
  out->nominal_validation_rms = val_count > 0 ? std::sqrt(nominal_sum / val_count) : 0;
  const double noise = diff_count > 0 ? std::sqrt(diff_sum / diff_count / 2) : 0;
  out->validation_noise = noise;
  out->validation_kinematic_rms = std::sqrt(std::max(0.0, out->validation_rms * out->validation_rms - noise * noise));
  if (val_count == 0) out->warnings.push_back(out->name + ": no fingertip marker in the validation part of the run");
  return fit_sum / std::max(1, kResidualSize * out->fit_observations - p);
}

// Step 4's parameters: the fitted values into the result, with their standard deviations from
// ceres::Covariance scaled by each arm's variance (and the latency's by their mean).
void WriteParameters(const std::vector<ArmContext>& arms, const std::vector<double>& variance,
                     const KinematicFitSettings& s, FitState* fit, KinematicCalibration* result) {
  const int n = static_cast<int>(arms.size());
  ceres::Covariance::Options covariance_options;
  covariance_options.num_threads = s.threads;
  ceres::Covariance covariance(covariance_options);
  std::vector<std::pair<const double*, const double*>> blocks;
  for (int a = 0; a < n; ++a) {
    const ArmParameters& p = fit->params[a];
    for (const double* b : {p.offset, p.scale, p.marker, p.base}) blocks.emplace_back(b, b);
  }
  if (s.fit_latency) blocks.emplace_back(&fit->latency, &fit->latency);
  const bool have_covariance = covariance.Compute(blocks, fit->problem.get());
  for (int a = 0; a < n; ++a) {
    ArmKinematicCalibration& out = result->arms[a];
    const ArmParameters& p = fit->params[a];
    for (int j = 0; j < kArmJoints; ++j) {
      out.encoder_offset[j] = j < kOffsetSize ? p.offset[j] : 0.0;
      out.ratio_scale[j] = p.scale[j];
    }
    out.tip_marker = Eigen::Map<const Eigen::Vector3d>(p.marker);
    out.fingertip = Fingertip(arms[a].chain, out.tip_marker);
    out.base_offset = Eigen::Map<const Eigen::Vector3d>(p.base);
    out.base_tilt = Eigen::Vector2d(p.base[3], p.base[4]);
    if (!have_covariance) {
      out.warnings.push_back(out.name + ": the parameters' covariance could not be computed (some are not separable)");
      continue;
    }
    const auto stds = [&](const double* block, int size) {
      Eigen::MatrixXd c(size, size);
      covariance.GetCovarianceBlock(block, block, c.data());
      return Eigen::VectorXd((c.diagonal().array().max(0.0) * variance[a]).sqrt());
    };
    const Eigen::VectorXd offset_std = stds(p.offset, kOffsetSize), scale_std = stds(p.scale, kScaleSize),
                          marker_std = stds(p.marker, kMarkerSize), base_std = stds(p.base, kBaseSize);
    for (int j = 0; j < kArmJoints; ++j) {
      out.encoder_offset_std[j] = j < kOffsetSize ? offset_std[j] : 0.0;
      out.ratio_scale_std[j] = scale_std[j];
    }
    out.tip_marker_std = marker_std;
    out.base_offset_std = base_std.head<3>();
    out.base_tilt_std = base_std.tail<2>();
  }
  result->mocap_latency = fit->latency;
  if (s.fit_latency && have_covariance) {
    double c = 0;
    covariance.GetCovarianceBlock(&fit->latency, &fit->latency, &c);
    double mean_variance = 0;
    for (double v : variance) mean_variance += v / n;
    result->mocap_latency_std = std::sqrt(std::max(0.0, c) * mean_variance);
  }
}

}  // namespace

KinematicCalibration FitKinematics(const mjModel* m, const Platform& platform, const ExplorationLog& run,
                                   const std::vector<ArmCalibration>& nominal, const KinematicFitSettings& s) {
  const ExplorationLog log = SweepPart(run);
  const std::string& model_path = platform.path();
  const std::vector<ArmChain> chains = ReadArmChains(m, platform);
  CheckRun(log, static_cast<int>(chains.size()), nominal, model_path);
  const double validation_start = log.sweep_end - s.validation_fraction * (log.sweep_end - log.sweep_start);

  std::vector<ArmContext> arms = ReadArms(chains, log, nominal);
  std::vector<Eigen::Vector3d> base_markers;
  MeasureBases(m, log, s.base_marker_gate, &arms, &base_markers);  // step 1

  HeldScales held;
  KinematicCalibration result = StartResult(model_path, arms, validation_start, s, &held);
  FitState fit(NominalParameters(arms), s.initial_latency, s.robust_scale);
  SolvePasses(log, arms, base_markers, held, validation_start, s, &fit, &result);  // steps 2-3

  // step 4
  const std::vector<ArmParameters> nominal_params = NominalParameters(arms);
  std::vector<double> variance(arms.size());
  for (size_t a = 0; a < arms.size(); ++a) {
    variance[a] = AssessArm(log, arms[a], fit.params[a], nominal_params[a], fit.latency, fit.labels[a], held[a],
                            validation_start, s, &result.arms[a]);
  }
  WriteParameters(arms, variance, s, &fit, &result);
  FitGravityOnCalibratedModel(m, platform, run, nominal, &result);
  return result;
}

}  // namespace dexmpc
