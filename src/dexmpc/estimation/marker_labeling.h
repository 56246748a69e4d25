/// \file
/// Labeling of unlabeled motion-capture markers: which measured point is which
/// marker of which rigid body, and the pose of each body that was found.
///
/// Each body has a known layout of 3 to 8 markers in its own frame. Pairwise
/// distances do not depend on the pose, so triangles of measured points whose
/// side lengths match a layout triangle (within a tolerance) seed pose
/// hypotheses. Each hypothesis is fitted by Procrustes, extended to the other
/// markers it predicts, refitted, rid of points the other markers do not predict
/// within noise, and kept only if its residual is at noise level. The hypothesis
/// with the most markers (then the smallest residual) wins; a different one with
/// as many markers that is nearly as likely makes the body ambiguous. A prior pose
/// (the body's prediction) is one more seed: tried first, it ends the search when
/// it finds every marker, and it breaks ties. The search is over at most 56 layout
/// triangles and the measured pairs at their side lengths, and is cut off after
/// max_hypotheses seeds.
///
/// A frame of several bodies (LabelFrame) is labeled body by body in the caller's
/// order, each among the points the ones before left, and each within its region
/// (where it is expected). A body not found in its region is looked for again among
/// all points left; the regions tell bodies with identical layouts apart.
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "dexmpc/estimation/procrustes.h"

namespace dexmpc {

/// The largest number of markers a layout may have.
inline constexpr int kMaxLayoutMarkers = 8;
/// The label of a layout marker that was not seen in the frame.
inline constexpr int kMissingMarker = -1;

/// The markers of one rigid body: column i is marker i in the body frame (metres).
struct MarkerLayout {
  std::string name;
  Eigen::Matrix3Xd points;
};

/// Tolerances of the search. Lengths are in metres; the defaults suit markers
/// measured with about 0.3 mm noise per coordinate.
struct LabelingSettings {
  /// Standard deviation of the measurement noise per coordinate.
  double marker_noise = 0.0003;
  /// Largest difference between a measured and a layout distance for a triangle
  /// of measured points to seed a hypothesis.
  double distance_tolerance = 0.003;
  /// Largest distance from a marker predicted by a hypothesis to the measured
  /// point taken for it.
  double association_gate = 0.003;
  /// While a hypothesis has at least 4 markers, a matched point is dropped if it
  /// lies more than this many marker_noise sigmas from where the pose fitted to
  /// the other markers puts it (a Mahalanobis distance that also counts the
  /// uncertainty of that pose). At 5 sigmas a true marker fails in about 1.5 of
  /// 10^5 checks.
  double outlier_sigmas = 5.0;
  /// Largest RMS residual of an accepted hypothesis, in marker_noise (1 mm at 0.3 mm noise; a
  /// true 4-marker fit exceeds it about once in 10^7).
  double max_residual_sigmas = 10.0 / 3.0;
  /// Fewest matched markers for a body to count as found (at least 3).
  int min_markers = 3;
  /// Two different hypotheses with the same number of markers are ambiguous
  /// unless, under Gaussian noise of std marker_noise, the better one is more
  /// likely by at least this factor, i.e. unless their sums of squared residuals
  /// differ by more than 2 marker_noise^2 ln(ambiguity_ratio). With the default,
  /// two true 3-marker fits (as of two identical bodies) are told apart, by
  /// chance, in only about 0.24% of frames.
  double ambiguity_ratio = 1000.0;
  /// Largest distance from a marker predicted by the prior pose to a measured
  /// point for that point to be consistent with the prior.
  double prior_gate = 0.01;
  /// Bound on the seed triangles verified for one body in one frame, which
  /// bounds the time of a frame full of clutter; once reached, the body is
  /// decided among the hypotheses verified so far.
  int max_hypotheses = 512;
};

/// The outcome for one body in one frame.
enum class LabelStatus {
  kFound,          ///< a unique hypothesis with at least min_markers markers
  kTooFewMarkers,  ///< no pose: some points match part of the layout, too few for a pose
  kAmbiguous,      ///< several different hypotheses fit equally well
  kNotFound,       ///< no points consistent with the layout
};

/// A short lowercase name for the status, such as "too few markers".
std::string_view LabelStatusName(LabelStatus status);

/// A body pose: a point b in the body frame is at rotation * b + position.
struct RigidPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

/// The labels of one body in one frame. Labels and pose are set only when status
/// is kFound; otherwise every label is kMissingMarker and fit is not ok.
struct BodyLabels {
  LabelStatus status = LabelStatus::kNotFound;
  /// point_of_marker[i] is the column of the frame holding layout marker i, or
  /// kMissingMarker; entries from the layout size on are kMissingMarker.
  std::array<int, kMaxLayoutMarkers> point_of_marker = MissingLabels();
  /// How many layout markers were matched to points.
  int num_matched = 0;
  /// How many distinct hypotheses passed verification (a diagnostic).
  int num_hypotheses = 0;
  /// The Procrustes fit of the matched markers: the pose of the body.
  RigidFit fit;

  static constexpr std::array<int, kMaxLayoutMarkers> MissingLabels() {
    std::array<int, kMaxLayoutMarkers> labels{};
    labels.fill(kMissingMarker);
    return labels;
  }
};

/// What the caller knows of one body before a frame is labeled (LabelFrame).
struct BodyQuery {
  /// The body's predicted pose (say, its filter's), as for LabelBody.
  std::optional<RigidPose> prior;
  /// The body is first looked for among the points within region_radius of region_center. One not
  /// found there (it was moved far) is looked for among all points left, without its prior, and
  /// refused if its pose lies in another body's (finite) region (those are that body's markers, missed
  /// there). The default radius (infinite): everywhere, once.
  Eigen::Vector3d region_center = Eigen::Vector3d::Zero();
  double region_radius = std::numeric_limits<double>::infinity();
  /// A body that stands upright (an arm's base on the table): an assignment whose pose turns the
  /// body's z axis more than max_tilt (rad) away from `up` (world frame) is refused, with or
  /// without the prior. A flat, nearly symmetric layout (a base's three markers) fits almost as
  /// well turned over as it does upright; this tells the two apart. Infinite: no constraint.
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double max_tilt = std::numeric_limits<double>::infinity();
};

/// The owner of a point no body took (FrameLabels::body_of_point).
inline constexpr int kNoBody = -1;

/// The labels of every body in one frame.
struct FrameLabels {
  std::vector<BodyLabels> bodies;  ///< per body, in the labeler's order
  std::vector<int> body_of_point;  ///< per column of the frame: the body that took it, or kNoBody
};

/// Labels the markers of a fixed set of bodies. Keeps scratch buffers between
/// frames, so one labeler must not be used by two threads at once.
class MarkerLabeler {
 public:
  /// Throws std::invalid_argument when a layout has fewer than 3 or more than
  /// kMaxLayoutMarkers markers, non-finite or collinear markers, or two markers
  /// closer than twice the association gate; or when the settings are invalid.
  explicit MarkerLabeler(std::vector<MarkerLayout> layouts, const LabelingSettings& settings = {});

  int num_bodies() const { return static_cast<int>(bodies_.size()); }
  const MarkerLayout& layout(int body) const { return bodies_.at(body).layout; }
  const LabelingSettings& settings() const { return settings_; }
  /// Sets settings().marker_noise (the outlier test, the residual bound and the ambiguity margin
  /// follow it). Throws std::invalid_argument unless it is positive and finite.
  void set_marker_noise(double noise);

  /// Labels one body in a frame whose columns are the measured points (in any
  /// order, possibly with other bodies' markers and spurious points; non-finite
  /// columns are ignored), ignoring the other bodies. A std::vector<Vector3d> v
  /// can be passed as `Eigen::Map<const Eigen::Matrix3Xd>(v[0].data(), 3, v.size())`. A prior pose
  /// (say, the previous frame's) lets a complete body be found without the full search, is a
  /// hypothesis of its own for a partial one (markers within prior_gate of it), and breaks ties
  /// between hypotheses; without it the full search runs. Throws std::out_of_range unless 0 <=
  /// body < num_bodies().
  BodyLabels LabelBody(int body, const Eigen::Ref<const Eigen::Matrix3Xd>& points,
                       const std::optional<RigidPose>& prior = std::nullopt);

  /// Labels every body in one frame (columns as for LabelBody); each point goes to at most one
  /// body. Bodies are labeled in order, each among the points the ones before it left: put the
  /// most distinctive (or best predicted) first. queries is empty (nothing known: every body
  /// everywhere, without a prior) or holds one per body (else std::invalid_argument).
  FrameLabels LabelFrame(const Eigen::Ref<const Eigen::Matrix3Xd>& points,
                         std::span<const BodyQuery> queries = {});

  /// As above, writing into labels to reuse its storage: nothing allocates once it has held a
  /// frame as large.
  void LabelFrame(const Eigen::Ref<const Eigen::Matrix3Xd>& points, std::span<const BodyQuery> queries,
                  FrameLabels* labels);

 private:
  struct Triangle {
    int i, j, k;
  };
  struct Body {
    MarkerLayout layout;
    int num_markers = 0;
    // layout distances, distance[i][j].
    std::array<std::array<double, kMaxLayoutMarkers>, kMaxLayoutMarkers> distance{};
    // non-degenerate marker triangles, best conditioned first.
    std::vector<Triangle> triangles;
  };
  struct Hypothesis {
    std::array<int, kMaxLayoutMarkers> point_of_marker;
    int num_matched = 0;
    RigidFit fit;
  };

  // Fills distances_ for the frame and marks every finite point available.
  void PrepareFrame(const Eigen::Ref<const Eigen::Matrix3Xd>& points);
  // Marks available the finite points no body took, within radius of center.
  void MarkFree(const Eigen::Ref<const Eigen::Matrix3Xd>& points, const FrameLabels& labels,
                const Eigen::Vector3d& center, double radius);
  double Distance(int a, int b) const {
    return distances_[static_cast<size_t>(a) * num_points_ + b];
  }
  // The hypotheses a query admits: the body's z axis at most max_tilt from up (BodyQuery).
  struct TiltLimit {
    TiltLimit(const Eigen::Vector3d& up, double max_tilt);
    bool Admits(const Hypothesis& h) const;
    Eigen::Vector3d up;
    double min_up_dot;  // cos(max_tilt) |up|; below -|up| when any tilt goes
  };

  // Labels one body among the available points of the prepared frame; hypotheses that tilt the
  // body's z axis more than max_tilt from up are refused (BodyQuery). The steps: the prior's
  // hypothesis (enough alone when complete), MatchEdges, CollectHypotheses, Choose.
  BodyLabels Search(const Body& body, const Eigen::Ref<const Eigen::Matrix3Xd>& points,
                    const std::optional<RigidPose>& prior, const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ(),
                    double max_tilt = std::numeric_limits<double>::infinity());
  // Fills edge_pairs_: for each layout edge, the available point pairs whose distance matches it
  // within distance_tolerance. Returns whether any pair matched any edge.
  bool MatchEdges(const Body& body);
  // Fills hypotheses_ (distinct assignments, in the order found): each measured triangle
  // congruent to a layout triangle (body.triangles, best conditioned first) seeds a hypothesis;
  // stops after settings_.max_hypotheses seeds.
  void CollectHypotheses(const Body& body, const Eigen::Ref<const Eigen::Matrix3Xd>& points, const TiltLimit& tilt);
  // Whether points pa, pb, pc match triangle t's other two edges (pa-pb matched its first).
  bool Congruent(const Body& body, const Triangle& t, int pa, int pb, int pc) const;
  // Fits the layout's triangle t to the measured corners, refines the pose into a hypothesis and
  // adds it to hypotheses_ unless it fails, tilts too far or is already there.
  void AddSeeded(const Body& body, const Eigen::Ref<const Eigen::Matrix3Xd>& points, const Triangle& t,
                 const std::array<int, 3>& corners, const TiltLimit& tilt);
  // The labels hypotheses_ give: the best (more markers, then a smaller residual) unless it has
  // fewer than min_markers, or rivals nearly as likely remain that the prior does not tell apart
  // (kAmbiguous). With no hypothesis: kNotFound, for the caller to refine.
  BodyLabels Choose(const Body& body, const Eigen::Ref<const Eigen::Matrix3Xd>& points,
                    const std::optional<RigidPose>& prior) const;
  // A hypothesis as found labels (num_hypotheses left 0).
  static BodyLabels Found(const Hypothesis& h);
  // Grows a pose into a verified hypothesis: takes the available point nearest
  // each predicted marker (within first_gate, then association_gate), refits,
  // drops points the other markers do not predict well, and checks the RMS.
  // Returns false if the hypothesis is not acceptable.
  bool Refine(const Body& body, const Eigen::Ref<const Eigen::Matrix3Xd>& points,
              const Eigen::Matrix3d& rotation, const Eigen::Vector3d& position, double first_gate,
              Hypothesis* hypothesis) const;
  // Takes, for each predicted marker, the nearest available point within gate;
  // a point nearest to two markers goes to the closer one. Returns the count.
  int Associate(const Body& body, const Eigen::Ref<const Eigen::Matrix3Xd>& points,
                const Eigen::Matrix3d& rotation, const Eigen::Vector3d& position, double gate,
                std::array<int, kMaxLayoutMarkers>* point_of_marker) const;
  // Whether every matched point lies within prior_gate of the prior's prediction.
  bool ConsistentWithPrior(const Body& body, const Eigen::Ref<const Eigen::Matrix3Xd>& points,
                           const Hypothesis& hypothesis, const RigidPose& prior) const;

  std::vector<Body> bodies_;
  LabelingSettings settings_;

  // scratch, kept to avoid allocating every frame.
  int num_points_ = 0;
  std::vector<double> distances_;
  std::vector<char> available_;
  std::vector<std::vector<std::pair<int, int>>> edge_pairs_;
  std::vector<Hypothesis> hypotheses_;
};

/// Labels one body with a labeler of its own (convenient, but allocates).
BodyLabels LabelMarkers(const MarkerLayout& layout,
                        const Eigen::Ref<const Eigen::Matrix3Xd>& points,
                        const LabelingSettings& settings = {},
                        const std::optional<RigidPose>& prior = std::nullopt);

}  // namespace dexmpc
