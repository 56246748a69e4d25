#include "dexmpc/estimation/state_estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"
#include "dexmpc/core/state.h"
#include "dexmpc/estimation/rotation.h"
#include "dexmpc/robot/phantom_kinematics.h"

namespace dexmpc {
namespace {

constexpr char kModel[] = "planning model";
constexpr double kInfinity = std::numeric_limits<double>::infinity();

std::string SiteElement(const std::string& name) { return "<site name=\"" + name + "\">"; }

// The markers prefix0, prefix1, ... on body `body`, as a layout (body-frame positions). An empty
// layout when there is no prefix0.
MarkerLayout FindLayout(const mjModel* m, const std::string& name, const std::string& prefix, int body) {
  MarkerLayout layout;
  layout.name = name;
  std::vector<Eigen::Vector3d> points;
  for (int k = 0;; ++k) {
    const std::string site_name = prefix + std::to_string(k);
    const int site = mj_name2id(m, mjOBJ_SITE, site_name.c_str());
    if (site < 0) break;
    if (m->site_bodyid[site] != body) {
      const char* body_name = mj_id2name(m, mjOBJ_BODY, body);
      throw InputError(kModel, SiteElement(site_name),
                       std::string("must be on body '") + (body_name ? body_name : "?") + "'");
    }
    points.emplace_back(m->site_pos[3 * site], m->site_pos[3 * site + 1], m->site_pos[3 * site + 2]);
  }
  const int n = static_cast<int>(points.size());
  if (n > 0 && (n < 3 || n > kMaxLayoutMarkers)) {
    throw InputError(kModel, SiteElement(prefix + "0"),
                     name + " has " + std::to_string(n) + " markers; a pose needs 3 to " +
                         std::to_string(kMaxLayoutMarkers));
  }
  layout.points.resize(3, n);
  for (int i = 0; i < n; ++i) layout.points.col(i) = points[i];
  return layout;
}

void CheckSettings(const StateEstimatorSettings& s) {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("StateEstimatorSettings: " + what);
  };
  if (!std::isfinite(s.assumed_latency)) fail("assumed_latency must be finite");
  if (!std::isfinite(s.capture_clock_offset)) fail("capture_clock_offset must be finite");
  if (!std::isfinite(s.object_prior_max_age) || s.object_prior_max_age < 0) {
    fail("object_prior_max_age must be >= 0");
  }
  if (!std::isfinite(s.base_search_radius) || s.base_search_radius < 0) {
    fail("base_search_radius must be >= 0");
  }
  if (s.max_points < 1) fail("max_points must be positive");
}

}  // namespace

struct StateEstimator::Setup {
  std::vector<ModelArm> model_arms;  // the registry's
  std::vector<Arm> arms;
  std::vector<Base> bases;
  std::vector<MarkerLayout> layouts;
  int object_qpos = -1, object_dof = -1;
  Eigen::Vector3d object_reference = Eigen::Vector3d::Zero();
};

StateEstimator::Setup StateEstimator::Inspect(const mjModel* m, const StateEstimatorSettings& s) {
  if (!m) throw std::invalid_argument("StateEstimator: the model is null");
  CheckSettings(s);
  Setup setup;
  // arms and their bases
  setup.model_arms = FindArms(m, kModel);
  const std::vector<ModelArm>& arms = setup.model_arms;
  if (!s.calibration.empty() && s.calibration.size() != arms.size()) {
    throw std::invalid_argument("StateEstimatorSettings: calibration has " + std::to_string(s.calibration.size()) +
                                " arms, the model " + std::to_string(arms.size()));
  }
  for (const ModelArm& elements : arms) {
    const ArmCalibration calibration =
        s.calibration.empty() ? NominalCalibration(elements.phantom) : s.calibration[elements.index];
    setup.arms.push_back(Arm{elements.qpos_adr, elements.dof_adr, elements.tip_site, ArmStateFilter(calibration, s.arm)});

    const int body = elements.base_body;
    Base base{elements.base_mocap, -1,
              BaseFilter(Eigen::Vector3d(m->body_pos + 3 * body), QuatFromMj(m->body_quat + 4 * body), s.base)};
    MarkerLayout layout = FindLayout(m, elements.name + "_base", elements.name + "_base_marker", body);
    if (layout.points.cols() > 0) {
      base.body_index = static_cast<int>(setup.layouts.size()) + 1;  // after the object
      setup.layouts.push_back(std::move(layout));
    }
    setup.bases.push_back(base);
  }

  // the object
  const int joint = RequireId(m, mjOBJ_JOINT, s.object_joint, kModel);
  if (m->jnt_type[joint] != mjJNT_FREE) {
    throw InputError(kModel, "<joint name=\"" + s.object_joint + "\">", "must be a free joint");
  }
  setup.object_qpos = m->jnt_qposadr[joint];
  setup.object_dof = m->jnt_dofadr[joint];
  const int object_body = m->jnt_bodyid[joint];
  MarkerLayout object = FindLayout(m, "object", s.object_marker_prefix, object_body);
  if (object.points.cols() == 0) {
    throw InputError(kModel, SiteElement(s.object_marker_prefix + "0"), "not found: the object has no markers");
  }
  setup.object_reference = object.points.rowwise().mean();
  setup.layouts.insert(setup.layouts.begin(), std::move(object));
  return setup;
}

StateEstimator::StateEstimator(const mjModel* m, const StateEstimatorSettings& settings)
    : StateEstimator(m, settings, Inspect(m, settings)) {}

StateEstimator::StateEstimator(const mjModel* m, const StateEstimatorSettings& settings, Setup setup)
    : m_(m),
      settings_(settings),
      arms_(std::move(setup.arms)),
      bases_(std::move(setup.bases)),
      object_qpos_(setup.object_qpos),
      object_dof_(setup.object_dof),
      labeler_(std::move(setup.layouts), settings.labeling),
      object_filter_(setup.object_reference, settings.object) {
  const int num_bodies = labeler_.num_bodies();
  labels_.resize(num_bodies);
  point_owner_.reserve(settings_.max_points);
  subset_.resize(3, std::max(settings_.max_points, kMaxLayoutMarkers));
  subset_index_.resize(std::max(settings_.max_points, kMaxLayoutMarkers));
  matched_.resize(3, kMaxLayoutMarkers);
  status_.arms.resize(arms_.size());
  status_.bases.resize(bases_.size());
  for (size_t i = 0; i < bases_.size(); ++i) status_.bases[i].has_markers = bases_[i].body_index >= 0;
  status_.object.age = kInfinity;
  for (auto& arm : status_.arms) arm.age = kInfinity;
  for (auto& base : status_.bases) base.age = kInfinity;
  if (settings_.fusion.cutoff_hz > 0) {
    std::vector<int> tip_sites;
    for (const Arm& arm : arms_) tip_sites.push_back(arm.tip_site);
    fusion_.emplace(m_, std::move(tip_sites), object_qpos_, settings_.fusion);
  }
  status_.fusion.enabled = fusion_.has_value();
  arm_torques_.assign(arms_.size(), JointArray{});
  has_torques_.assign(arms_.size(), false);
  if (settings_.identify_mass && fusion_) {
    held_mass_.emplace(m_, setup.model_arms, settings_.held_object);
  }
}

double StateEstimator::CaptureTime(const MocapFrame& frame) const {
  return settings_.mocap_timing == MocapTiming::kArrivalMinusLatency
             ? frame.arrival_time - settings_.assumed_latency
             : frame.capture_time - settings_.capture_clock_offset;
}

InputStatus StateEstimator::AddEncoders(int arm, const EncoderSample& sample) {
  if (arm < 0 || arm >= num_arms()) {
    throw std::out_of_range("StateEstimator::AddEncoders: arm " + std::to_string(arm) + " of " +
                            std::to_string(num_arms()));
  }
  const InputStatus result = arms_[arm].filter.Add(sample);
  status_.arms[arm].last_input = result;
  status_.arms[arm].has_sample = arms_[arm].filter.has_sample();
  return result;
}

InputStatus StateEstimator::AddArmTorques(int arm, double time, const JointArray& phantom_torques) {
  if (arm < 0 || arm >= num_arms()) {
    throw std::out_of_range("StateEstimator::AddArmTorques: arm " + std::to_string(arm) + " of " +
                            std::to_string(num_arms()));
  }
  if (!std::isfinite(time) || !std::all_of(phantom_torques.begin(), phantom_torques.end(), [](double v) { return std::isfinite(v); })) {
    return InputStatus::kNonFinite;
  }
  arm_torques_[arm] = ToModelTorques(phantom_torques);
  has_torques_[arm] = true;
  return InputStatus::kAccepted;
}

InputStatus StateEstimator::AddMocapFrame(const MocapFrame& frame) {
  const auto reject = [this](InputStatus why) {
    ++status_.frames_rejected;
    status_.last_frame_input = why;
    return why;
  };
  if (!IsFinite(frame)) return reject(InputStatus::kNonFinite);
  const double t = CaptureTime(frame);
  if (!std::isfinite(t)) return reject(InputStatus::kNonFinite);
  if (status_.frames_accepted > 0) {
    if (t < status_.last_frame_time) return reject(InputStatus::kOutOfOrder);
    if (t == status_.last_frame_time && frame.frame_number == last_frame_number_) {
      return reject(InputStatus::kDuplicate);
    }
  }
  ++status_.frames_accepted;
  status_.last_frame_input = InputStatus::kAccepted;
  status_.last_frame_time = t;
  last_frame_number_ = frame.frame_number;

  const Eigen::Map<const Eigen::Matrix3Xd> points = frame.PointMatrix();
  const int n = frame.num_points();

  point_owner_.assign(n, kUnlabeledPoint);
  const auto own = [this](const BodyLabels& labels, int owner) {
    for (const int point : labels.point_of_marker) {
      if (point != kMissingMarker) point_owner_[point] = owner;
    }
  };

  // the object first, seeded with its prediction while that is fresh.
  std::optional<RigidPose> prior;
  if (object_filter_.initialized() && t - object_filter_.time() <= settings_.object_prior_max_age) {
    const ObjectPoseEstimate predicted = object_filter_.Predict(t);
    prior = RigidPose{predicted.orientation.toRotationMatrix(), predicted.position};
  }
  labels_[0] = labeler_.LabelBody(0, points, prior);
  if (prior && settings_.complete_from_prediction) CompleteFromPrior(points, *prior, &labels_[0]);
  if (labels_[0].status == LabelStatus::kFound) own(labels_[0], kObjectPoint);

  // the bases have identical layouts, so each is looked for only among the free points near its
  // estimate; then the ones still missing anywhere among the points left (a base moved far).
  for (int i = 0; i < num_arms(); ++i) {
    const Base& base = bases_[i];
    if (base.body_index < 0) continue;
    labels_[base.body_index] = BodyLabels{};
    const RigidPose estimate{base.filter.orientation().toRotationMatrix(), base.filter.position()};
    if (LabelAmongFree(base.body_index, points, &base.filter.position(), settings_.base_search_radius, estimate,
                       &labels_[base.body_index])) {
      own(labels_[base.body_index], kFirstBasePoint + i);
    }
  }
  for (int i = 0; i < num_arms(); ++i) {
    const Base& base = bases_[i];
    if (base.body_index < 0 || labels_[base.body_index].status == LabelStatus::kFound) continue;
    BodyLabels labels;
    if (!LabelAmongFree(base.body_index, points, nullptr, kInfinity, std::nullopt, &labels)) continue;
    // a pose near another base's estimate is that base's (its markers were missed there)
    bool claimed = false;
    for (int other = 0; other < num_arms(); ++other) {
      claimed = claimed || (other != i && bases_[other].body_index >= 0 &&
                            (labels.fit.position - bases_[other].filter.position()).norm() <= settings_.base_search_radius);
    }
    if (claimed) continue;
    labels_[base.body_index] = labels;
    own(labels, kFirstBasePoint + i);
  }

  // the object
  ObjectEstimatorStatus& object = status_.object;
  const BodyLabels& object_labels = labels_[0];
  object.last_label = object_labels.status;
  object.found_in_last_frame = object_labels.status == LabelStatus::kFound;
  object.last_num_markers = object_labels.num_matched;
  if (object.found_in_last_frame) {
    const MarkerLayout& layout = labeler_.layout(0);
    int k = 0;
    for (int i = 0; i < layout.points.cols(); ++i) {
      if (object_labels.point_of_marker[i] != kMissingMarker) matched_.col(k++) = layout.points.col(i);
    }
    PoseMeasurement measurement;
    measurement.time = t;
    measurement.rotation = object_labels.fit.rotation;
    measurement.position = object_labels.fit.position;
    measurement.covariance = FitCovariance(matched_.leftCols(k), object_labels.fit.rotation,
                                           object_filter_.reference_point(), settings_.labeling.marker_noise);
    object.last_update = object_filter_.Add(measurement);
    if (object.last_update == ObjectFilter::Update::kRejected) ++object.num_rejected;
    object.initialized = object_filter_.initialized();
    if (object.last_update == ObjectFilter::Update::kStarted || object.last_update == ObjectFilter::Update::kUpdated) {
      object.last_pose_time = t;
    }
  }

  // the bases
  for (int i = 0; i < num_arms(); ++i) {
    Base& base = bases_[i];
    BaseEstimatorStatus& base_status = status_.bases[i];
    if (base.body_index < 0) continue;
    const BodyLabels& labels = labels_[base.body_index];
    base_status.found_in_last_frame = labels.status == LabelStatus::kFound;
    if (base_status.found_in_last_frame) {
      base.filter.Add(t, labels.fit.position, Eigen::Quaterniond(labels.fit.rotation));
    }
    base_status.seen = base.filter.seen();
    base_status.move_suspected = base.filter.move_suspected();
    base_status.num_moves = base.filter.num_moves();
  }
  return InputStatus::kAccepted;
}

void StateEstimator::CompleteFromPrior(const Eigen::Ref<const Eigen::Matrix3Xd>& points, const RigidPose& prior,
                                       BodyLabels* labels) {
  const MarkerLayout& layout = labeler_.layout(0);
  const int num_markers = static_cast<int>(layout.points.cols());
  if (labels->status == LabelStatus::kFound && labels->num_matched == num_markers) return;
  const int n = static_cast<int>(points.cols());
  // each marker takes the nearest point within the gate of where the prediction puts it.
  std::array<int, kMaxLayoutMarkers> point_of_marker = BodyLabels::MissingLabels();
  int count = 0;
  for (int i = 0; i < num_markers; ++i) {
    const Eigen::Vector3d predicted = prior.rotation * layout.points.col(i) + prior.position;
    double nearest = settings_.prediction_gate;
    for (int j = 0; j < n; ++j) {
      const double d = (points.col(j) - predicted).norm();
      if (d > nearest) continue;
      if (std::find(point_of_marker.begin(), point_of_marker.begin() + i, j) != point_of_marker.begin() + i) continue;
      nearest = d;
      point_of_marker[i] = j;
    }
    count += point_of_marker[i] != kMissingMarker;
  }
  const int matched_before = labels->status == LabelStatus::kFound ? labels->num_matched : 0;
  // fit; drop the worst point while it lies beyond outlier_sigmas noise sigmas of the fit.
  const double limit = settings_.labeling.outlier_sigmas * settings_.labeling.marker_noise;
  RigidFit fit;
  while (count >= std::max(3, matched_before + 1)) {
    int k = 0;
    for (int i = 0; i < num_markers; ++i) {
      if (point_of_marker[i] == kMissingMarker) continue;
      matched_.col(k) = layout.points.col(i);
      subset_.col(k) = points.col(point_of_marker[i]);
      ++k;
    }
    fit = FitRigidTransform(matched_.leftCols(k), subset_.leftCols(k));
    if (!fit.ok()) return;
    int worst = kMissingMarker;
    double worst_residual = limit;
    for (int i = 0; i < num_markers; ++i) {
      if (point_of_marker[i] == kMissingMarker) continue;
      const double r = (fit.rotation * layout.points.col(i) + fit.position - points.col(point_of_marker[i])).norm();
      if (r > worst_residual) {
        worst_residual = r;
        worst = i;
      }
    }
    if (worst == kMissingMarker) break;
    point_of_marker[worst] = kMissingMarker;
    --count;
  }
  if (count < std::max(3, matched_before + 1) || !fit.ok() ||
      fit.rms_residual > settings_.labeling.max_rms_residual) {
    return;
  }
  labels->status = LabelStatus::kFound;
  labels->point_of_marker = point_of_marker;
  labels->num_matched = count;
  labels->fit = fit;
}

bool StateEstimator::LabelAmongFree(int body, const Eigen::Ref<const Eigen::Matrix3Xd>& points,
                                    const Eigen::Vector3d* center, double radius,
                                    const std::optional<RigidPose>& prior, BodyLabels* out) {
  const int n = static_cast<int>(points.cols());
  if (subset_.cols() < n) {  // a frame larger than max_points: grow once
    subset_.resize(3, n);
    subset_index_.resize(n);
  }
  int k = 0;
  for (int j = 0; j < n; ++j) {
    if (point_owner_[j] != kUnlabeledPoint) continue;
    if (center && (points.col(j) - *center).norm() > radius) continue;
    subset_.col(k) = points.col(j);
    subset_index_[k] = j;
    ++k;
  }
  if (k < 3) return false;
  BodyLabels labels = labeler_.LabelBody(body, subset_.leftCols(k), prior);
  if (labels.status != LabelStatus::kFound) return false;
  for (int& point : labels.point_of_marker) {
    if (point != kMissingMarker) point = subset_index_[point];
  }
  *out = labels;
  return true;
}

bool StateEstimator::Estimate(double now, PlannerState* out) {
  if (!std::isfinite(now)) return false;
  const mjModel* m = m_;
  if (static_cast<int>(out->state.size()) != StateDim(m) ||
      static_cast<int>(out->mocap_pos.size()) != 3 * m->nmocap ||
      static_cast<int>(out->mocap_quat.size()) != 4 * m->nmocap) {
    throw std::invalid_argument("StateEstimator::Estimate: the PlannerState is not sized for the model (" +
                                std::to_string(out->state.size()) + " state values for " +
                                std::to_string(StateDim(m)) + "; call Allocate)");
  }
  status_.time = now;
  out->time = now;
  double* qpos = out->state.data();
  double* qvel = qpos + m->nq;
  mju_copy(qpos, m->qpos0, m->nq);
  mju_zero(qvel, m->nv + m->na);

  bool ready = true;
  for (int i = 0; i < num_arms(); ++i) {
    const Arm& arm = arms_[i];
    ArmEstimatorStatus& arm_status = status_.arms[i];
    if (!arm.filter.has_sample()) {
      arm_status.age = kInfinity;
      ready = false;
      continue;
    }
    arm_status.age = now - arm.filter.sample_time();
    Eigen::Vector3d q, v;
    arm.filter.Estimate(now, &q, &v);
    if (!q.allFinite() || !v.allFinite()) {  // cannot happen with finite inputs; never pass it on
      ready = false;
      continue;
    }
    for (int j = 0; j < kArmJoints; ++j) {
      qpos[arm.qpos_adr[j]] = q[j];
      qvel[arm.dof_adr[j]] = v[j];
    }
  }

  ObjectEstimatorStatus& object = status_.object;
  if (object_filter_.initialized()) {
    const ObjectPoseEstimate pose = object_filter_.Predict(now);
    object.age = now - object.last_pose_time;
    object.holding = pose.clamped;
    const Eigen::Vector3d local_angular = pose.orientation.conjugate() * pose.angular_velocity;
    if (pose.position.allFinite() && pose.orientation.coeffs().allFinite() && pose.linear_velocity.allFinite() &&
        local_angular.allFinite()) {
      Eigen::Map<Eigen::Vector3d>(qpos + object_qpos_) = pose.position;
      QuatToMj(pose.orientation, qpos + object_qpos_ + 3);
      // a free joint's velocity: linear of the body origin in the world frame, angular in the
      // body frame
      Eigen::Map<Eigen::Vector3d>(qvel + object_dof_) = pose.linear_velocity;
      Eigen::Map<Eigen::Vector3d>(qvel + object_dof_ + 3) = local_angular;
    } else {
      ready = false;
    }
  } else {
    object.age = kInfinity;
    object.holding = false;
    ready = false;
  }

  for (int i = 0; i < num_arms(); ++i) {
    const Base& base = bases_[i];
    BaseEstimatorStatus& base_status = status_.bases[i];
    base_status.age = base.filter.seen() ? now - base.filter.time() : kInfinity;
    if (base.mocap < 0) continue;
    Eigen::Map<Eigen::Vector3d>(out->mocap_pos.data() + 3 * base.mocap) = base.filter.position();
    QuatToMj(base.filter.orientation(), out->mocap_quat.data() + 4 * base.mocap);
  }
  if (ready && fusion_) fusion_->Fuse(now, out);
  status_.fusion.tips_on_object = ready && fusion_ && fusion_->tips_on_object();
  status_.fusion.active = ready && fusion_ && fusion_->active();
  out->object_mass = NAN;
  if (ready && held_mass_) IdentifyMass(now, out);
  status_.ready = ready;
  return ready;
}

void StateEstimator::IdentifyMass(double now, PlannerState* out) {
  const double height = out->state[object_qpos_ + 2];
  if (std::isnan(rest_height_)) rest_height_ = height;
  const bool all_torques = std::all_of(has_torques_.begin(), has_torques_.end(), [](bool b) { return b; });
  const bool held = all_torques && fusion_->tips_on_object() && height >= rest_height_ + settings_.held_min_lift;
  held_mass_->Update(now, out->state.data(), arm_torques_, held);
  out->object_mass = held_mass_->mass();
}

}  // namespace dexmpc
