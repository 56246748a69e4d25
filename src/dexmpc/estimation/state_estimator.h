/// \file
/// The estimator hub: the planner's state from the sensors only (joint encoders and motion capture),
/// never from the world's true state.
///
/// ```
///   encoders (1 kHz) --AddEncoders--> ArmStateFilter per arm --------------------+
///   mocap frames (240 Hz) --AddMocapFrame--> labeling (object, then bases)        |
///        --> Procrustes poses --> ObjectFilter (object), BaseFilter (bases) -----+--> Estimate(now)
///                                                                                   PlannerState
/// ```
///
/// The planning model's platform (core/platform.h) tells the estimator what to look for:
///   - its arms: their qpos/qvel come from the encoders (nominal calibration unless
///     settings.calibration says otherwise), Phantom angles mapped by θ = T p;
///   - the object: its free joint and its marker sites object_marker0, 1, ... (their site_pos is
///     the marker layout in the body frame); its qpos/qvel come from the motion capture;
///   - bases: mocap bodies arm{i}_base with sites arm{i}_base_marker0, 1, ... on them; their
///     mocap_pos/mocap_quat in the PlannerState come from the motion capture (the model's pose
///     until first seen). Bases have identical layouts; each is told apart by its last pose.
///
/// Other joints keep qpos0 and zero velocity; other mocap bodies (e.g. the target) are untouched.
///
/// Labeling a frame (MarkerLabeler::LabelFrame; points go to at most one body):
///   1. the object among all points, its prior the filter's prediction while that is fresh;
///   2. each base among the points left within base_search_radius of its estimate, its prior
///      the estimate (the layouts are identical, so a base is told apart by where it was);
///   3. a base still missing among all points left (it was moved far), unless it turns up near
///      another base's estimate.
///
/// The object's pose goes to the ObjectFilter with the covariance of its markers' geometry
/// (FitCovariance); bases' poses to their BaseFilters. The object's fits also teach the labeling
/// the cameras' noise (MarkerNoiseLearner, marker_noise_learner.h); with the fingertip fusion on,
/// the held object's mass and radius are identified from the estimate (HeldObjectIdentification,
/// held_object_identification.h).
///
/// Timing. A frame's capture time on the controller's clock is taken as
/// arrival_time - assumed_latency (kArrivalMinusLatency: the tracker's clock is not trusted) or
/// capture_time - capture_clock_offset (kCaptureTime). Estimate(now) extrapolates the object from
/// that time to now (latency compensation); occluded, it is extrapolated for at most
/// object.max_prediction and then held. Calls are made from one thread; after construction no call
/// allocates (frames of at most settings.max_points points).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "dexmpc/core/input_status.h"
#include "dexmpc/core/model.h"
#include "dexmpc/core/planner_state.h"
#include "dexmpc/estimation/arm_state_filter.h"
#include "dexmpc/estimation/base_filter.h"
#include "dexmpc/estimation/fingertip_fusion.h"
#include "dexmpc/estimation/held_object_identification.h"
#include "dexmpc/estimation/held_object_mass.h"
#include "dexmpc/estimation/held_object_radius.h"
#include "dexmpc/estimation/marker_labeling.h"
#include "dexmpc/estimation/marker_noise_learner.h"
#include "dexmpc/estimation/object_filter.h"
#include "dexmpc/robot/encoder_model.h"
#include "dexmpc/robot/robot.h"
#include "dexmpc/sensors/motion_capture.h"

namespace dexmpc {

/// Which time of a mocap frame the estimator uses as its capture time.
enum class MocapTiming {
  kArrivalMinusLatency,  ///< arrival_time - assumed_latency (default: the tracker's clock unknown)
  kCaptureTime,          ///< capture_time - capture_clock_offset (the tracker's clock is known)
};

struct StateEstimatorSettings {
  MocapTiming mocap_timing = MocapTiming::kArrivalMinusLatency;
  double assumed_latency = 0.011;    ///< capture to arrival (s), e.g. from CalibrateLatency
  double capture_clock_offset = 0;   ///< tracker clock minus controller clock (s), kCaptureTime
  LabelingSettings labeling;         ///< marker labeling; labeling.marker_noise (the least noise
                                     ///< assumed) also sets the measurement covariance of the poses
  /// The cameras' noise is learnt from the object's fits (squared residuals over their degrees of
  /// freedom, averaged over noise_time_constant s), and the labeling's gates and the poses'
  /// covariance follow the larger of it and labeling.marker_noise; what is learnt counts up to
  /// max_marker_noise (m).
  /// noise_time_constant <= 0: labeling.marker_noise throughout.
  double noise_time_constant = 0.25;
  double max_marker_noise = 0.0015;
  ObjectFilterSettings object;       ///< the object's Kalman filter
  BaseFilterSettings base;           ///< the bases' averaging and move detection
  ArmStateFilterSettings arm;        ///< encoder decoding and velocity filtering
  std::vector<ArmCalibration> calibration;  ///< per arm; empty: PlatformCalibration(arm)
  /// The object's predicted pose seeds the labeling while its last pose is younger than this (s).
  double object_prior_max_age = 0.1;
  /// Bases (identical layouts) are labeled among the free points within this distance of their
  /// estimates (m); one not found there is searched for among all points left, and accepted
  /// unless it lies this close to another base's estimate. Must be well below the bases' spacing.
  double base_search_radius = 0.08;
  /// A base stands on the table: a fit that tilts its z axis more than this (rad) from the model's
  /// is refused (BodyQuery::max_tilt). Its three markers lie flat in a near-equilateral triangle,
  /// which fits almost as well turned over (4 cm too high) when the cameras' noise is not yet learnt.
  double base_max_tilt = 0.5;
  int max_points = 64;               ///< frame size for which nothing allocates
  /// The held object's position from the fingertips (fingertip_fusion.h; the arms' sites
  /// arm{i}_tip). cutoff_hz <= 0: off.
  FingertipFusionSettings fusion;
  /// Identification of the held object's mass (held_object_mass.h) from the arms' torques
  /// (AddArmTorques), while every fingertip lies on the object's side (as the fusion judges it) and
  /// the object is at least held_min_lift above where it was first seen. Needs the fusion. Off:
  /// identified_object().mass stays NaN (the model's mass).
  bool identify_mass = true;
  double held_min_lift = 0.01;  ///< m
  HeldObjectMassSettings held_object;
  /// Identification of the held object's radius (held_object_radius.h) from the fingertips'
  /// distance to its axis, while held as above (torques not needed). Needs the fusion. Off:
  /// identified_object().radius_change stays NaN (the model's radius), as it does for an object
  /// without a cylinder (core/object_radius.h).
  /// Read only while every base with markers is settled: seen, and at least radius_base_settle
  /// seconds since its estimate last restarted on a move (a fingertip on a base estimated a
  /// millimetre off reads the object a millimetre off). A merely suspected move is not waited for:
  /// under camera noise bases are suspected most of the time (docs/estimation.md).
  bool identify_radius = true;
  double radius_base_settle = 1.0;  ///< s
  HeldObjectRadiusSettings held_radius;
};

struct ObjectEstimatorStatus {
  bool initialized = false;     ///< a pose has been accepted at least once
  bool found_in_last_frame = false;
  LabelStatus last_label = LabelStatus::kNotFound;   ///< of the last frame
  ObjectFilter::Update last_update = ObjectFilter::Update::kStarted;  ///< of the last found pose
  int last_num_markers = 0;     ///< markers matched in the last frame
  double last_pose_time = 0;    ///< capture time of the last accepted pose (controller clock)
  double age = 0;               ///< now - last_pose_time at the last Estimate (+inf if none)
  bool holding = false;         ///< the last Estimate held the pose (older than max_prediction)
  int num_rejected = 0;         ///< poses rejected by the filter's gate, in total
};

struct BaseEstimatorStatus {
  bool has_markers = false;     ///< the model gives this base markers (else: always nominal)
  bool seen = false;
  bool found_in_last_frame = false;
  double age = 0;               ///< since the last pose averaged in, at the last Estimate (+inf if none)
  bool move_suspected = false;
  int num_moves = 0;
};

struct ArmEstimatorStatus {
  bool has_sample = false;
  double age = 0;               ///< now - sample time at the last Estimate (+inf if none)
  InputStatus last_input = InputStatus::kAccepted;
};

struct FusionStatus {
  bool enabled = false;         ///< the settings turn the fingertip fusion on
  bool tips_on_object = false;  ///< at the last Estimate, every fingertip on the object's side
  bool active = false;          ///< the last Estimate's object position is the fusion's
};

struct EstimatorStatus {
  double time = 0;              ///< of the last Estimate
  bool ready = false;           ///< every arm has encoders and the object has been seen
  double marker_noise = 0;      ///< the noise the labeling assumes now (learnt, or the setting's)
  FusionStatus fusion;
  ObjectEstimatorStatus object;
  std::vector<BaseEstimatorStatus> bases;  ///< per arm
  std::vector<ArmEstimatorStatus> arms;
  int frames_accepted = 0;
  int frames_rejected = 0;      ///< non-finite, out of order or duplicates
  InputStatus last_frame_input = InputStatus::kAccepted;
  double last_frame_time = 0;   ///< capture time of the last accepted frame (controller clock)
};

/// The owner of a point of the last frame (StateEstimator::point_owner()).
inline constexpr int kUnlabeledPoint = -1;
inline constexpr int kObjectPoint = 0;
/// Points of arm i's base have owner kFirstBasePoint + i.
inline constexpr int kFirstBasePoint = 1;

class StateEstimator {
 public:
  /// m: the planning model (must outlive the estimator), `platform` its arms, object and markers
  /// (core/platform.h). Throws InputError naming a missing or wrong element (no arms, no object,
  /// fewer than 3 or more than kMaxLayoutMarkers markers), std::invalid_argument naming a bad
  /// setting.
  StateEstimator(const mjModel* m, const Platform& platform, const StateEstimatorSettings& settings = {});

  /// An arm's encoder sample (1 kHz). Throws std::out_of_range for an arm that does not exist.
  InputStatus AddEncoders(int arm, const EncoderSample& sample);
  /// The torques an arm's driver applied at `time` (Phantom joints and signs, as a driver reports
  /// them), for the held object's mass. A non-finite command is dropped (kNonFinite).
  InputStatus AddArmTorques(int arm, double time, const JointArray& phantom_torques);

  /// A motion-capture frame (240 Hz): labels it, fits the poses, updates the filters. A frame
  /// with any non-finite time or coordinate is dropped whole (kNonFinite), as is one whose
  /// capture time precedes the last frame's (kOutOfOrder), or the last frame again (same time and
  /// frame number: kDuplicate).
  InputStatus AddMocapFrame(const MocapFrame& frame);

  /// Fills out (sized by out->Allocate(m)) for time `now`: time, state (qpos, qvel, act) and
  /// the bases' mocap poses; other mocap entries are left as they are. It updates the held
  /// object's identification too (identified_object()). Returns
  /// status().ready. A non-finite `now` leaves out unchanged and returns false. Throws
  /// std::invalid_argument when out is not sized for the model.
  bool Estimate(double now, PlannerState* out);

  const EstimatorStatus& status() const { return status_; }
  const StateEstimatorSettings& settings() const { return settings_; }
  int num_arms() const { return static_cast<int>(arms_.size()); }

  /// The object's filtered pose extrapolated to `now` (identity before it is seen).
  ObjectPoseEstimate ObjectPose(double now) const { return object_filter_.Predict(now); }
  /// A base's estimated pose (nominal until seen).
  const BaseFilter& base(int arm) const { return bases_.at(arm).filter; }
  const ArmStateFilter& arm(int arm) const { return arms_.at(arm).filter; }
  /// The held object's mass identification (nullptr when off or without fingertip sites).
  const HeldObjectMass* held_object_mass() const { return held_.mass(); }
  /// The held object's mass and radius change as the last Estimate identified them (NaN until
  /// identified: the model's), for the planner (Planner::SetObjectParameters).
  const ObjectParameters& identified_object() const { return held_.identified(); }
  /// The held object's radius identification (nullptr when off or without fingertip sites).
  const HeldObjectRadius* held_object_radius() const { return held_.radius(); }

  /// The marker layouts the estimator looks for (object first, then bases with markers).
  const MarkerLabeler& labeler() const { return labeler_; }
  /// Per point of the last accepted frame: kUnlabeledPoint, kObjectPoint or kFirstBasePoint + arm.
  std::span<const int> point_owner() const { return point_owner_; }
  /// The capture time (controller clock) the estimator assigned to a frame.
  double CaptureTime(const MocapFrame& frame) const;

 private:
  struct Arm {
    std::array<int, kArmJoints> qpos_adr{};
    std::array<int, kArmJoints> dof_adr{};
    int tip_site = -1;
    ArmStateFilter filter;
  };
  struct Base {
    int mocap = -1;       // mocap id of arm{i}_base, or -1
    int body_index = -1;  // index in the labeler, or -1 (no markers)
    BaseFilter filter;
    Eigen::Vector3d up = Eigen::Vector3d::UnitZ();  // the model's z axis of the base, world frame
  };
  struct Setup;  // what the model gives: arms, bases, layouts
  static Setup Inspect(const mjModel* m, const Platform& platform, const StateEstimatorSettings& settings);
  StateEstimator(const mjModel* m, const Platform& platform, const StateEstimatorSettings& settings, Setup setup);
  // Whether every base with markers is settled for the radius: seen, and radius_base_settle
  // seconds since its estimate last restarted.
  bool BasesSettled(double now) const;

  const mjModel* m_;
  StateEstimatorSettings settings_;
  std::vector<Arm> arms_;
  std::vector<Base> bases_;
  int object_qpos_ = -1, object_dof_ = -1;
  MarkerLabeler labeler_;
  ObjectFilter object_filter_;
  EstimatorStatus status_;
  int last_frame_number_ = 0;
  std::optional<FingertipFusion> fusion_;  // with fusion.cutoff_hz > 0
  MarkerNoiseLearner noise_;               // the labeler's marker noise, from the object's fits
  HeldObjectIdentification held_;          // the held object's mass and radius (with the fusion)

  std::vector<int> owner_of_body_;  // the labeler's body b owns points as owner_of_body_[b]

  // per-frame scratch, sized at construction.
  std::vector<BodyQuery> queries_;
  FrameLabels labels_;
  std::vector<int> point_owner_;
  Eigen::Matrix3Xd matched_;
};

}  // namespace dexmpc
