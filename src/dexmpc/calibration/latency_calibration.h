/// \file
/// Calibration of the motion-capture delay, as in the paper: a fingertip carries a marker; its
/// position predicted from the encoders by the planning model's kinematics (signal A) and the
/// same marker seen by the motion capture (signal B) are cross-correlated (EstimateLatency) to
/// find how long B lags A.
///
/// The log (one CSV file, docs/estimation.md):
/// ```
///   # dexmpc latency log v1; mocap_time=arrival          (or capture)
///   time,tip_x,tip_y,tip_z,marker_x,marker_y,marker_z
///   0.001,0.1234,...,nan,nan,nan                        encoder-derived tip marker (A)
///   0.0152,nan,nan,nan,0.1236,...                       a mocap point: a candidate for the tip
/// ```
/// A mocap frame gives one row per candidate point (points the estimator did not label as object
/// or base markers), all with the frame's time; CalibrateLatency takes in each frame the candidate
/// nearest the predicted tip.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "dexmpc/core/model.h"
#include "dexmpc/calibration/latency.h"
#include "dexmpc/core/arm_joints.h"
#include "dexmpc/robot/encoder_model.h"
#include "dexmpc/robot/robot.h"
#include "dexmpc/core/platform.h"
#include "dexmpc/sensors/motion_capture.h"

namespace dexmpc {

/// The world position of an arm's fingertip marker for given model joint angles and base pose,
/// by the planning model's kinematics (a scratch mjData of its own).
class TipMarkerPredictor {
 public:
  /// m: the planning model (must outlive this), `platform` its arms. site: the marker site, by
  /// default the arm's arm{arm}_tip_marker. Throws InputError naming a missing arm or site.
  TipMarkerPredictor(const mjModel* m, const Platform& platform, int arm, const std::string& site = "");

  /// The marker position with the arm at model joints q; the base at base_pos/base_quat, or at
  /// the model's pose (the overload without base).
  Eigen::Vector3d Predict(const JointArray& q, const Eigen::Vector3d& base_pos,
                          const Eigen::Quaterniond& base_quat);
  Eigen::Vector3d Predict(const JointArray& q);

  PhantomModel phantom() const { return phantom_; }  ///< the arm's

 private:
  const mjModel* m_;
  DataPtr d_;
  std::array<int, kArmJoints> qpos_adr_{};
  int base_mocap_ = -1;
  int site_ = -1;
  PhantomModel phantom_ = PhantomModel::kPremium10;
};

/// Which time of a frame the log's mocap rows carry.
enum class LatencyLogTime {
  kArrival,  ///< arrival_time: the delay found is what StateEstimatorSettings::assumed_latency takes
  kCapture,  ///< capture_time (the tracker's stamp): the delay found includes its clock offset
};

struct LatencyLog {
  LatencyLogTime time_kind = LatencyLogTime::kArrival;  ///< what the mocap times are
  std::vector<double> tip_time;              ///< strictly increasing (s)
  std::vector<Eigen::Vector3d> tip;          ///< encoder-derived tip marker positions (m)
  std::vector<double> mocap_time;            ///< non-decreasing; equal times: one frame (s)
  std::vector<Eigen::Vector3d> mocap_point;  ///< candidate points (m)
};

/// Writes the log as CSV. Throws InputError naming the file when it cannot be written.
void WriteLatencyLog(const std::string& path, const LatencyLog& log);
/// Reads a log written by WriteLatencyLog. Throws InputError naming the file, the line and the
/// problem (wrong header, wrong column count, a row with neither or both triples, times out of
/// order, a value that is not a number).
LatencyLog ReadLatencyLog(const std::string& path);

/// Records the log from the estimator's inputs: the encoder samples of one arm (decoded with a
/// calibration, normally the nominal one, and mapped through the planning model's kinematics) and
/// the mocap frames (optionally without the points the estimator labeled: pass
/// StateEstimator::point_owner() after it took the frame). Appends to an in-memory log.
class LatencyLogRecorder {
 public:
  /// m: the planning model (must outlive this); calibration: of the arm's encoders, by default
  /// the arm's NominalCalibration. Throws InputError like TipMarkerPredictor.
  LatencyLogRecorder(const mjModel* m, const Platform& platform, int arm, LatencyLogTime time_kind = LatencyLogTime::kArrival,
                     const std::optional<ArmCalibration>& calibration = std::nullopt);

  /// The base pose for the kinematics (e.g. StateEstimator::base(arm)); the model's until set.
  void SetBasePose(const Eigen::Vector3d& pos, const Eigen::Quaterniond& quat);
  /// Adds a tip row; samples with a non-finite or not increasing time are skipped (false).
  bool AddEncoders(const EncoderSample& sample);
  /// Adds the frame's candidate points: those whose point_owner is negative (all when empty).
  /// Non-finite frames are skipped (false).
  bool AddMocapFrame(const MocapFrame& frame, std::span<const int> point_owner = {});

  const LatencyLog& log() const { return log_; }
  /// Reserves room for a recording of `seconds` (1 kHz encoders, 240 Hz frames, few candidates).
  void Reserve(double seconds);

 private:
  TipMarkerPredictor predictor_;
  ArmCalibration calibration_;
  bool has_base_ = false;
  Eigen::Vector3d base_pos_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond base_quat_ = Eigen::Quaterniond::Identity();
  LatencyLog log_;
};

struct LatencyCalibrationSettings {
  /// The correlation (lags min_lag..max_lag, grid, detrending). Keep first differences: they
  /// remove the offset between the encoder-derived and the seen marker (encoder zero errors, base
  /// pose errors), which is not quite constant (it turns with the arm) and biases a correlation
  /// of positions (kRemoveMean) by a fraction of a millisecond.
  LatencySettings latency;
  /// A frame's tip is its candidate nearest the predicted tip (over the predictions at
  /// time - max_lag .. time - min_lag); frames whose nearest is farther than this are skipped (m).
  double match_gate = 0.02;
  /// Fewest frames with a tip for an estimate.
  int min_frames = 100;
  /// Both tracks are smoothed by a centered moving average over +-smoothing seconds before they
  /// are correlated (the same zero-phase filter on both: no shift), since first differences of
  /// the raw mocap track are dominated by marker noise. 0: no smoothing.
  double smoothing = 0.02;
};

struct LatencyCalibration {
  LatencyEstimate estimate;  ///< estimate.delay: how long the mocap lags the encoders (s)
  int num_frames = 0;        ///< frames in the log
  int num_matched = 0;       ///< frames whose tip marker was found
};

/// Estimates the mocap delay from a log. estimate.status is kInvalidInput with no frame matched
/// or fewer than min_frames, else that of EstimateLatency.
LatencyCalibration CalibrateLatency(const LatencyLog& log, const LatencyCalibrationSettings& settings = {});

}  // namespace dexmpc
