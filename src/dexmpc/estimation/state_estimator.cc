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

namespace dexmpc {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

std::string SiteElement(const std::string& name) { return "<site name=\"" + name + "\">"; }

// The marker sites on a body, as a layout (body-frame positions); `first` names the first site
// in errors. An empty layout for no sites.
MarkerLayout Layout(const mjModel* m, const std::string& name, const std::vector<int>& sites, const std::string& path) {
  MarkerLayout layout;
  layout.name = name;
  const int n = static_cast<int>(sites.size());
  if (n > 0 && (n < 3 || n > kMaxLayoutMarkers)) {
    throw InputError(path, SiteElement(mj_id2name(m, mjOBJ_SITE, sites[0])),
                     name + " has " + std::to_string(n) + " markers; a pose needs 3 to " + std::to_string(kMaxLayoutMarkers));
  }
  layout.points.resize(3, n);
  for (int i = 0; i < n; ++i) layout.points.col(i) = Eigen::Map<const Eigen::Vector3d>(m->site_pos + 3 * sites[i]);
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
  if (!(s.base_max_tilt >= 0)) fail("base_max_tilt must be >= 0 (infinite: no constraint)");
  if (!std::isfinite(s.base_search_radius) || s.base_search_radius < 0) {
    fail("base_search_radius must be >= 0");
  }
  if (s.max_points < 1) fail("max_points must be positive");
}

// The identification's settings: each part needs the fingertip fusion.
HeldObjectIdentificationSettings IdentificationSettings(const StateEstimatorSettings& s) {
  const bool fusion = s.fusion.cutoff_hz > 0;
  HeldObjectIdentificationSettings out;
  out.identify_mass = s.identify_mass && fusion;
  out.identify_radius = s.identify_radius && fusion;
  out.min_lift = s.held_min_lift;
  out.mass = s.held_object;
  out.radius = s.held_radius;
  return out;
}

}  // namespace

struct StateEstimator::Setup {
  std::vector<Arm> arms;
  std::vector<Base> bases;
  std::vector<MarkerLayout> layouts;
  int object_qpos = -1, object_dof = -1;
  Eigen::Vector3d object_reference = Eigen::Vector3d::Zero();
};

StateEstimator::Setup StateEstimator::Inspect(const mjModel* m, const Platform& platform, const StateEstimatorSettings& s) {
  if (!m) throw std::invalid_argument("StateEstimator: the model is null");
  CheckSettings(s);
  Setup setup;
  // arms and their bases
  const std::vector<ModelArm>& arms = platform.RequireArms("the state estimator");
  if (!s.calibration.empty() && s.calibration.size() != arms.size()) {
    throw std::invalid_argument("StateEstimatorSettings: calibration has " + std::to_string(s.calibration.size()) +
                                " arms, the model " + std::to_string(arms.size()));
  }
  for (const ModelArm& elements : arms) {
    const ArmCalibration calibration =
        s.calibration.empty() ? NominalCalibration(elements.phantom) : s.calibration[elements.index];
    setup.arms.push_back(Arm{elements.qpos_adr, elements.dof_adr, elements.tip_site, ArmStateFilter(calibration, s.arm)});

    const int body = elements.base_body;
    const Eigen::Quaterniond base_orientation = QuatFromMj(m->body_quat + 4 * body);
    Base base{elements.base_mocap, -1, BaseFilter(Eigen::Vector3d(m->body_pos + 3 * body), base_orientation, s.base),
              base_orientation * Eigen::Vector3d::UnitZ()};
    MarkerLayout layout = Layout(m, elements.name + "_base", elements.base_markers, platform.path());
    if (layout.points.cols() > 0) {
      base.body_index = static_cast<int>(setup.layouts.size()) + 1;  // after the object
      setup.layouts.push_back(std::move(layout));
    }
    setup.bases.push_back(base);
  }

  // the object
  const ModelObject& model_object = platform.RequireObject("the state estimator");
  setup.object_qpos = model_object.qpos_adr;
  setup.object_dof = model_object.dof_adr;
  MarkerLayout object = Layout(m, "object", model_object.markers, platform.path());
  if (object.points.cols() == 0) {
    throw InputError(platform.path(), SiteElement("object_marker0"), "not found: the object has no markers");
  }
  setup.object_reference = object.points.rowwise().mean();
  setup.layouts.insert(setup.layouts.begin(), std::move(object));
  return setup;
}

StateEstimator::StateEstimator(const mjModel* m, const Platform& platform, const StateEstimatorSettings& settings)
    : StateEstimator(m, platform, settings, Inspect(m, platform, settings)) {}

StateEstimator::StateEstimator(const mjModel* m, const Platform& platform, const StateEstimatorSettings& settings,
                               Setup setup)
    : m_(m),
      settings_(settings),
      arms_(std::move(setup.arms)),
      bases_(std::move(setup.bases)),
      object_qpos_(setup.object_qpos),
      object_dof_(setup.object_dof),
      labeler_(std::move(setup.layouts), settings.labeling),
      object_filter_(setup.object_reference, settings.object),
      noise_(settings.labeling.marker_noise, settings.noise_time_constant, settings.max_marker_noise),
      held_(m, platform, IdentificationSettings(settings)) {
  const int num_bodies = labeler_.num_bodies();
  queries_.resize(num_bodies);
  owner_of_body_.assign(num_bodies, kObjectPoint);
  for (size_t i = 0; i < bases_.size(); ++i) {
    if (bases_[i].body_index >= 0) owner_of_body_[bases_[i].body_index] = kFirstBasePoint + static_cast<int>(i);
  }
  labels_.bodies.resize(num_bodies);
  labels_.body_of_point.reserve(settings_.max_points);
  point_owner_.reserve(settings_.max_points);
  matched_.resize(3, kMaxLayoutMarkers);
  status_.arms.resize(arms_.size());
  status_.bases.resize(bases_.size());
  for (size_t i = 0; i < bases_.size(); ++i) status_.bases[i].has_markers = bases_[i].body_index >= 0;
  status_.marker_noise = noise_.noise();
  status_.object.age = kInfinity;
  for (auto& arm : status_.arms) arm.age = kInfinity;
  for (auto& base : status_.bases) base.age = kInfinity;
  if (settings_.fusion.cutoff_hz > 0) {
    std::vector<int> tip_sites;
    for (const Arm& arm : arms_) tip_sites.push_back(arm.tip_site);
    fusion_.emplace(m_, std::move(tip_sites), object_qpos_, settings_.fusion);
  }
  status_.fusion.enabled = fusion_.has_value();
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
  return held_.AddArmTorques(arm, time, phantom_torques);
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

  // the object, predicted while its last pose is fresh, everywhere; then each base among the
  // points near its estimate (their layouts are identical: a base is told apart by where it was).
  queries_[0].prior.reset();
  if (object_filter_.initialized() && t - object_filter_.time() <= settings_.object_prior_max_age) {
    const ObjectPoseEstimate predicted = object_filter_.Predict(t);
    queries_[0].prior = RigidPose{predicted.orientation.toRotationMatrix(), predicted.position};
  }
  for (const Base& base : bases_) {
    if (base.body_index < 0) continue;
    BodyQuery& query = queries_[base.body_index];
    query.prior = RigidPose{base.filter.orientation().toRotationMatrix(), base.filter.position()};
    query.region_center = base.filter.position();
    query.region_radius = settings_.base_search_radius;
    query.up = base.up;
    query.max_tilt = settings_.base_max_tilt;
  }
  labeler_.LabelFrame(points, queries_, &labels_);
  point_owner_.resize(n);
  for (int j = 0; j < n; ++j) {
    const int body = labels_.body_of_point[j];
    point_owner_[j] = body == kNoBody ? kUnlabeledPoint : owner_of_body_[body];
  }

  // the object
  ObjectEstimatorStatus& object = status_.object;
  const BodyLabels& object_labels = labels_.bodies[0];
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
                                           object_filter_.reference_point(), labeler_.settings().marker_noise);
    object.last_update = object_filter_.Add(measurement);
    if (object.last_update == ObjectFilter::Update::kRejected) ++object.num_rejected;
    object.initialized = object_filter_.initialized();
    if (object.last_update == ObjectFilter::Update::kStarted || object.last_update == ObjectFilter::Update::kUpdated) {
      object.last_pose_time = t;
      if (noise_.Add(t, object_labels.fit, object_labels.num_matched)) {
        labeler_.set_marker_noise(noise_.noise());
        status_.marker_noise = noise_.noise();
      }
    }
  }

  // the bases
  for (int i = 0; i < num_arms(); ++i) {
    Base& base = bases_[i];
    BaseEstimatorStatus& base_status = status_.bases[i];
    if (base.body_index < 0) continue;
    const BodyLabels& labels = labels_.bodies[base.body_index];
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
  if (ready && held_.enabled()) held_.Update(now, fusion_->tips_on_object(), BasesSettled(now), *out);
  status_.ready = ready;
  return ready;
}

bool StateEstimator::BasesSettled(double now) const {
  return std::all_of(bases_.begin(), bases_.end(), [&](const Base& base) {
    return base.body_index < 0 || (base.filter.seen() && now - base.filter.start_time() >= settings_.radius_base_settle);
  });
}

}  // namespace dexmpc
