#include "dexmpc/estimation/marker_labeling.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>

namespace dexmpc {
namespace {

// columns gathered for a fit; a fixed capacity keeps fits off the heap.
using MarkerColumns =
    Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::ColMajor, 3, kMaxLayoutMarkers>;

constexpr int EdgeIndex(int i, int j) { return i * kMaxLayoutMarkers + j; }

// Whether hypothesis a beats b: more markers, then a smaller residual.
template <typename T>
bool Better(const T& a, const T& b) {
  if (a.num_matched != b.num_matched) return a.num_matched > b.num_matched;
  return a.fit.rms_residual < b.fit.rms_residual;
}

void CheckSettings(const LabelingSettings& s) {
  const auto positive = [](double value) { return std::isfinite(value) && value > 0.0; };
  if (!positive(s.distance_tolerance) || !positive(s.association_gate) ||
      !positive(s.outlier_sigmas) || !positive(s.max_residual_sigmas) || !positive(s.prior_gate) ||
      !positive(s.marker_noise)) {
    throw std::invalid_argument("LabelingSettings: tolerances, gates and noise must be positive");
  }
  if (!std::isfinite(s.ambiguity_ratio) || s.ambiguity_ratio < 1.0) {
    throw std::invalid_argument("LabelingSettings: ambiguity_ratio must be at least 1");
  }
  if (s.min_markers < 3 || s.min_markers > kMaxLayoutMarkers) {
    throw std::invalid_argument("LabelingSettings: min_markers must be in [3, " +
                                std::to_string(kMaxLayoutMarkers) + "]");
  }
  if (s.max_hypotheses < 1) {
    throw std::invalid_argument("LabelingSettings: max_hypotheses must be at least 1");
  }
}

}  // namespace

std::string_view LabelStatusName(LabelStatus status) {
  switch (status) {
    case LabelStatus::kFound:
      return "found";
    case LabelStatus::kTooFewMarkers:
      return "too few markers";
    case LabelStatus::kAmbiguous:
      return "ambiguous";
    case LabelStatus::kNotFound:
      return "not found";
  }
  return "unknown";
}

MarkerLabeler::MarkerLabeler(std::vector<MarkerLayout> layouts, const LabelingSettings& settings)
    : settings_(settings), edge_pairs_(kMaxLayoutMarkers * kMaxLayoutMarkers) {
  CheckSettings(settings_);
  bodies_.reserve(layouts.size());
  for (MarkerLayout& layout : layouts) {
    const int n = static_cast<int>(layout.points.cols());
    const std::string where = "marker layout '" + layout.name + "': ";
    if (n < 3 || n > kMaxLayoutMarkers) {
      throw std::invalid_argument(where + "has " + std::to_string(n) + " markers, needs 3 to " +
                                  std::to_string(kMaxLayoutMarkers));
    }
    if (!layout.points.allFinite()) throw std::invalid_argument(where + "non-finite marker");
    if (!FitRigidTransform(layout.points, layout.points).ok()) {
      throw std::invalid_argument(where + "markers are collinear");
    }
    Body body;
    body.num_markers = n;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        body.distance[i][j] = (layout.points.col(i) - layout.points.col(j)).norm();
        if (i < j && body.distance[i][j] <= 2.0 * settings_.association_gate) {
          throw std::invalid_argument(where + "markers " + std::to_string(i) + " and " +
                                      std::to_string(j) +
                                      " are closer than twice the association gate");
        }
      }
    }
    // triangles by their smallest altitude, so well-conditioned seeds come first.
    std::vector<std::pair<double, Triangle>> ranked;
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        for (int k = j + 1; k < n; ++k) {
          const Eigen::Vector3d a = layout.points.col(i);
          const Eigen::Vector3d b = layout.points.col(j);
          const Eigen::Vector3d c = layout.points.col(k);
          MarkerColumns corners(3, 3);
          corners << a, b, c;
          if (!FitRigidTransform(corners, corners).ok()) continue;
          const double twice_area = (b - a).cross(c - a).norm();
          const double longest =
              std::max({body.distance[i][j], body.distance[i][k], body.distance[j][k]});
          ranked.emplace_back(twice_area / longest, Triangle{i, j, k});
        }
      }
    }
    std::stable_sort(ranked.begin(), ranked.end(),
                     [](const auto& x, const auto& y) { return x.first > y.first; });
    for (const auto& [altitude, triangle] : ranked) body.triangles.push_back(triangle);
    body.layout = std::move(layout);
    bodies_.push_back(std::move(body));
  }
  constexpr int kTypicalPoints = 64;
  distances_.reserve(kTypicalPoints * kTypicalPoints);
  available_.reserve(kTypicalPoints);
  hypotheses_.reserve(64);
  for (auto& pairs : edge_pairs_) pairs.reserve(16);
}

void MarkerLabeler::set_marker_noise(double noise) {
  if (!std::isfinite(noise) || noise <= 0) {
    throw std::invalid_argument("MarkerLabeler::set_marker_noise: the noise must be positive, not " + std::to_string(noise));
  }
  settings_.marker_noise = noise;
}

BodyLabels MarkerLabeler::LabelBody(int body, const Eigen::Ref<const Eigen::Matrix3Xd>& points,
                                    const std::optional<RigidPose>& prior) {
  const Body& model = bodies_.at(body);
  PrepareFrame(points);
  return Search(model, points, prior);
}

FrameLabels MarkerLabeler::LabelFrame(const Eigen::Ref<const Eigen::Matrix3Xd>& points,
                                      std::span<const BodyQuery> queries) {
  FrameLabels labels;
  LabelFrame(points, queries, &labels);
  return labels;
}

void MarkerLabeler::LabelFrame(const Eigen::Ref<const Eigen::Matrix3Xd>& points,
                               std::span<const BodyQuery> queries, FrameLabels* labels) {
  const int num_bodies = this->num_bodies();
  if (!queries.empty() && static_cast<int>(queries.size()) != num_bodies) {
    throw std::invalid_argument("MarkerLabeler::LabelFrame: " + std::to_string(queries.size()) +
                                " queries for " + std::to_string(num_bodies) + " bodies");
  }
  for (const BodyQuery& q : queries) {
    if (!std::isinf(q.max_tilt) && !(q.max_tilt >= 0 && q.up.allFinite() && q.up.norm() > 0)) {
      throw std::invalid_argument("MarkerLabeler::LabelFrame: a body query's max_tilt must be >= 0 and its up a finite, non-zero vector");
    }
  }
  static const BodyQuery kEverywhere;
  const auto query = [&queries](int b) -> const BodyQuery& { return queries.empty() ? kEverywhere : queries[b]; };
  const auto take = [labels](int b) {
    for (const int point : labels->bodies[b].point_of_marker) {
      if (point != kMissingMarker) labels->body_of_point[point] = b;
    }
  };
  PrepareFrame(points);
  labels->bodies.resize(num_bodies);
  labels->body_of_point.assign(num_points_, kNoBody);

  // each body in its region, in order.
  for (int b = 0; b < num_bodies; ++b) {
    MarkFree(points, *labels, query(b).region_center, query(b).region_radius);
    labels->bodies[b] = Search(bodies_[b], points, query(b).prior, query(b).up, query(b).max_tilt);
    if (labels->bodies[b].status == LabelStatus::kFound) take(b);
  }

  // a body missing from its region (moved far) anywhere among the points left, unless it lies in
  // another body's region.
  for (int b = 0; b < num_bodies; ++b) {
    if (std::isinf(query(b).region_radius) || labels->bodies[b].status == LabelStatus::kFound) continue;
    MarkFree(points, *labels, Eigen::Vector3d::Zero(), std::numeric_limits<double>::infinity());
    const BodyLabels found = Search(bodies_[b], points, std::nullopt, query(b).up, query(b).max_tilt);
    if (found.status != LabelStatus::kFound) continue;
    bool in_other_region = false;
    for (int other = 0; other < num_bodies; ++other) {
      const BodyQuery& region = query(other);
      in_other_region = in_other_region || (other != b && !std::isinf(region.region_radius) &&
                                            (found.fit.position - region.region_center).norm() <= region.region_radius);
    }
    if (in_other_region) continue;
    labels->bodies[b] = found;
    take(b);
  }
}

void MarkerLabeler::PrepareFrame(const Eigen::Ref<const Eigen::Matrix3Xd>& points) {
  num_points_ = static_cast<int>(points.cols());
  distances_.resize(static_cast<size_t>(num_points_) * num_points_);
  available_.assign(num_points_, 0);
  for (int a = 0; a < num_points_; ++a) {
    // a non-finite point can match nothing.
    available_[a] = points.col(a).allFinite() ? 1 : 0;
    for (int b = 0; b < num_points_; ++b) {
      distances_[static_cast<size_t>(a) * num_points_ + b] = (points.col(a) - points.col(b)).norm();
    }
  }
}

void MarkerLabeler::MarkFree(const Eigen::Ref<const Eigen::Matrix3Xd>& points, const FrameLabels& labels,
                             const Eigen::Vector3d& center, double radius) {
  for (int a = 0; a < num_points_; ++a) {
    available_[a] = points.col(a).allFinite() && labels.body_of_point[a] == kNoBody &&
                    (std::isinf(radius) || (points.col(a) - center).norm() <= radius);
  }
}

MarkerLabeler::TiltLimit::TiltLimit(const Eigen::Vector3d& up, double max_tilt)
    : up(up),
      // the body's z axis against up: cos(tilt) |up| at least this (any, without a constraint)
      min_up_dot(std::isinf(max_tilt) ? -2.0 * up.norm() : std::cos(std::min(max_tilt, std::numbers::pi)) * up.norm()) {}

bool MarkerLabeler::TiltLimit::Admits(const Hypothesis& h) const { return h.fit.rotation.col(2).dot(up) >= min_up_dot; }

BodyLabels MarkerLabeler::Search(const Body& body, const Eigen::Ref<const Eigen::Matrix3Xd>& points,
                                 const std::optional<RigidPose>& prior, const Eigen::Vector3d& up,
                                 double max_tilt) {
  const TiltLimit tilt(up, max_tilt);
  // a complete body near its prior pose needs no search; a partial one competes with the
  // searched hypotheses.
  Hypothesis from_prior;
  const bool has_from_prior = prior.has_value() &&
                              Refine(body, points, prior->rotation, prior->position, settings_.prior_gate, &from_prior) &&
                              tilt.Admits(from_prior);
  if (has_from_prior && from_prior.num_matched == body.num_markers) {
    BodyLabels result = Found(from_prior);
    result.num_hypotheses = 1;
    return result;
  }
  const bool any_edge = MatchEdges(body);
  CollectHypotheses(body, points, tilt);
  if (has_from_prior && std::none_of(hypotheses_.begin(), hypotheses_.end(), [&](const auto& h) {
        return h.point_of_marker == from_prior.point_of_marker;
      })) {
    hypotheses_.push_back(from_prior);
  }
  BodyLabels result = Choose(body, points, prior);
  if (hypotheses_.empty()) result.status = any_edge ? LabelStatus::kTooFewMarkers : LabelStatus::kNotFound;
  return result;
}

BodyLabels MarkerLabeler::Found(const Hypothesis& h) {
  BodyLabels result;
  result.status = LabelStatus::kFound;
  result.point_of_marker = h.point_of_marker;
  result.num_matched = h.num_matched;
  result.fit = h.fit;
  return result;
}

bool MarkerLabeler::MatchEdges(const Body& body) {
  const int n = body.num_markers;
  const double tolerance = settings_.distance_tolerance;
  bool any_edge = false;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) edge_pairs_[EdgeIndex(i, j)].clear();
  }
  for (int a = 0; a < num_points_; ++a) {
    if (!available_[a]) continue;
    for (int b = a + 1; b < num_points_; ++b) {
      if (!available_[b]) continue;
      const double d = Distance(a, b);
      for (int i = 0; i < n; ++i) {
        for (int j = i + 1; j < n; ++j) {
          if (std::abs(d - body.distance[i][j]) <= tolerance) {
            edge_pairs_[EdgeIndex(i, j)].emplace_back(a, b);
            any_edge = true;
          }
        }
      }
    }
  }
  return any_edge;
}

void MarkerLabeler::CollectHypotheses(const Body& body, const Eigen::Ref<const Eigen::Matrix3Xd>& points,
                                      const TiltLimit& tilt) {
  hypotheses_.clear();
  int num_verified = 0;
  for (const Triangle& t : body.triangles) {
    for (const auto& [first, second] : edge_pairs_[EdgeIndex(t.i, t.j)]) {
      for (int flip = 0; flip < 2; ++flip) {
        const int pa = flip ? second : first;
        const int pb = flip ? first : second;
        for (int pc = 0; pc < num_points_; ++pc) {
          if (!available_[pc] || pc == pa || pc == pb || !Congruent(body, t, pa, pb, pc)) continue;
          const bool known = std::any_of(hypotheses_.begin(), hypotheses_.end(), [&](const auto& h) {
            return h.point_of_marker[t.i] == pa && h.point_of_marker[t.j] == pb && h.point_of_marker[t.k] == pc;
          });
          if (known) continue;
          if (num_verified++ >= settings_.max_hypotheses) return;
          AddSeeded(body, points, t, {pa, pb, pc}, tilt);
        }
      }
    }
  }
}

bool MarkerLabeler::Congruent(const Body& body, const Triangle& t, int pa, int pb, int pc) const {
  const double tolerance = settings_.distance_tolerance;
  return std::abs(Distance(pa, pc) - body.distance[t.i][t.k]) <= tolerance &&
         std::abs(Distance(pb, pc) - body.distance[t.j][t.k]) <= tolerance;
}

void MarkerLabeler::AddSeeded(const Body& body, const Eigen::Ref<const Eigen::Matrix3Xd>& points, const Triangle& t,
                              const std::array<int, 3>& corners, const TiltLimit& tilt) {
  MarkerColumns layout_corners(3, 3);
  MarkerColumns measured_corners(3, 3);
  layout_corners << body.layout.points.col(t.i), body.layout.points.col(t.j), body.layout.points.col(t.k);
  measured_corners << points.col(corners[0]), points.col(corners[1]), points.col(corners[2]);
  const RigidFit seed = FitRigidTransform(layout_corners, measured_corners);
  if (!seed.ok()) return;
  Hypothesis h;
  if (!Refine(body, points, seed.rotation, seed.position, settings_.association_gate, &h) || !tilt.Admits(h)) return;
  const bool duplicate = std::any_of(hypotheses_.begin(), hypotheses_.end(),
                                     [&](const auto& other) { return other.point_of_marker == h.point_of_marker; });
  if (!duplicate) hypotheses_.push_back(h);
}

BodyLabels MarkerLabeler::Choose(const Body& body, const Eigen::Ref<const Eigen::Matrix3Xd>& points,
                                 const std::optional<RigidPose>& prior) const {
  BodyLabels result;
  result.num_hypotheses = static_cast<int>(hypotheses_.size());
  if (hypotheses_.empty()) return result;
  const auto best_it = std::min_element(hypotheses_.begin(), hypotheses_.end(),
                                        [](const auto& a, const auto& b) { return Better(a, b); });
  const Hypothesis& best = *best_it;
  if (best.num_matched < settings_.min_markers) {
    result.status = LabelStatus::kTooFewMarkers;
    return result;
  }

  // rivals: other assignments with as many markers that are nearly as likely.
  const auto squared_residuals = [](const Hypothesis& h) {
    return h.num_matched * h.fit.rms_residual * h.fit.rms_residual;
  };
  const double margin =
      2.0 * settings_.marker_noise * settings_.marker_noise * std::log(settings_.ambiguity_ratio);
  int num_rivals = 0;
  int num_consistent = 0;
  const Hypothesis* consistent = nullptr;
  for (const Hypothesis& h : hypotheses_) {
    const bool rival = &h == &best || (h.num_matched == best.num_matched &&
                                       squared_residuals(h) < squared_residuals(best) + margin);
    if (!rival) continue;
    ++num_rivals;
    if (prior.has_value() && ConsistentWithPrior(body, points, h, *prior)) {
      ++num_consistent;
      consistent = &h;
    }
  }
  const Hypothesis* chosen = num_rivals == 1 ? &best : num_consistent == 1 ? consistent : nullptr;
  if (!chosen) {
    result.status = LabelStatus::kAmbiguous;
    return result;
  }
  const int num_hypotheses = result.num_hypotheses;
  result = Found(*chosen);
  result.num_hypotheses = num_hypotheses;
  return result;
}

bool MarkerLabeler::Refine(const Body& body, const Eigen::Ref<const Eigen::Matrix3Xd>& points,
                           const Eigen::Matrix3d& rotation, const Eigen::Vector3d& position,
                           double first_gate, Hypothesis* hypothesis) const {
  const int n = body.num_markers;
  std::array<int, kMaxLayoutMarkers> point_of_marker;
  int count = Associate(body, points, rotation, position, first_gate, &point_of_marker);

  // the fit of the matched markers except skip (kMissingMarker: all of them).
  const auto fit_matched = [&](int skip = kMissingMarker) {
    MarkerColumns layout_points(3, count - (skip == kMissingMarker ? 0 : 1));
    MarkerColumns measured_points(3, layout_points.cols());
    int column = 0;
    for (int i = 0; i < n; ++i) {
      if (point_of_marker[i] == kMissingMarker || i == skip) continue;
      layout_points.col(column) = body.layout.points.col(i);
      measured_points.col(column) = points.col(point_of_marker[i]);
      ++column;
    }
    return FitRigidTransform(layout_points, measured_points);
  };

  // fit, gather the markers the fitted pose predicts, fit again.
  if (count < 3) return false;
  RigidFit fit = fit_matched();
  if (!fit.ok()) return false;
  count = Associate(body, points, fit.rotation, fit.position, settings_.association_gate,
                    &point_of_marker);
  if (count < 3) return false;
  fit = fit_matched();
  if (!fit.ok()) return false;

  // how far, in noise sigmas, the point of marker `skip` is from where the pose
  // fitted to the other markers puts it, counting that pose's own (linearized)
  // uncertainty: translation sigma^2 / k, rotation sigma^2 / inertia.
  const auto prediction_sigmas = [&](int skip, const RigidFit& others) {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    int k = 0;
    for (int j = 0; j < n; ++j) {
      if (point_of_marker[j] == kMissingMarker || j == skip) continue;
      centroid += body.layout.points.col(j);
      ++k;
    }
    centroid /= k;
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
    for (int j = 0; j < n; ++j) {
      if (point_of_marker[j] == kMissingMarker || j == skip) continue;
      const Eigen::Vector3d r = others.rotation * (body.layout.points.col(j) - centroid);
      inertia += r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose();
    }
    const Eigen::Vector3d arm = others.rotation * (body.layout.points.col(skip) - centroid);
    Eigen::Matrix3d cross;
    cross << 0.0, -arm.z(), arm.y(), arm.z(), 0.0, -arm.x(), -arm.y(), arm.x(), 0.0;
    const Eigen::Matrix3d covariance = (1.0 + 1.0 / k) * Eigen::Matrix3d::Identity() +
                                       cross * inertia.inverse() * cross.transpose();
    const Eigen::Vector3d error = others.rotation * body.layout.points.col(skip) + others.position -
                                  points.col(point_of_marker[skip]);
    return std::sqrt(error.dot(covariance.ldlt().solve(error))) / settings_.marker_noise;
  };

  // a wrong point drags the fit towards itself, hiding part of its error in the
  // others' residuals; the pose fitted without it shows all of it. so drop the
  // point the other markers predict worst while it is an outlier.
  while (count > 3) {
    int worst = kMissingMarker;
    double worst_sigmas = 0.0;
    for (int i = 0; i < n; ++i) {
      if (point_of_marker[i] == kMissingMarker) continue;
      const RigidFit others = fit_matched(i);
      if (!others.ok()) continue;
      const double sigmas = prediction_sigmas(i, others);
      if (sigmas > worst_sigmas) {
        worst_sigmas = sigmas;
        worst = i;
      }
    }
    if (worst_sigmas <= settings_.outlier_sigmas) break;
    point_of_marker[worst] = kMissingMarker;
    --count;
    fit = fit_matched();
    if (!fit.ok()) return false;
  }

  if (fit.rms_residual > settings_.max_residual_sigmas * settings_.marker_noise) return false;

  hypothesis->point_of_marker = point_of_marker;
  hypothesis->num_matched = count;
  hypothesis->fit = fit;
  return true;
}

int MarkerLabeler::Associate(const Body& body, const Eigen::Ref<const Eigen::Matrix3Xd>& points,
                             const Eigen::Matrix3d& rotation, const Eigen::Vector3d& position,
                             double gate,
                             std::array<int, kMaxLayoutMarkers>* point_of_marker) const {
  const int n = body.num_markers;
  std::array<double, kMaxLayoutMarkers> squared_distance{};
  point_of_marker->fill(kMissingMarker);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d predicted = rotation * body.layout.points.col(i) + position;
    double nearest = gate * gate;
    for (int c = 0; c < num_points_; ++c) {
      if (!available_[c]) continue;
      const double d2 = (points.col(c) - predicted).squaredNorm();
      if (d2 <= nearest) {
        nearest = d2;
        (*point_of_marker)[i] = c;
      }
    }
    squared_distance[i] = nearest;
  }
  // a point claimed by two markers stays with the closer one.
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const int point = (*point_of_marker)[i];
      if (point == kMissingMarker || point != (*point_of_marker)[j]) continue;
      if (squared_distance[j] < squared_distance[i]) {
        (*point_of_marker)[i] = kMissingMarker;
      } else {
        (*point_of_marker)[j] = kMissingMarker;
      }
    }
  }
  return static_cast<int>(std::count_if(point_of_marker->begin(), point_of_marker->begin() + n,
                                        [](int point) { return point != kMissingMarker; }));
}

bool MarkerLabeler::ConsistentWithPrior(const Body& body,
                                        const Eigen::Ref<const Eigen::Matrix3Xd>& points,
                                        const Hypothesis& hypothesis,
                                        const RigidPose& prior) const {
  for (int i = 0; i < body.num_markers; ++i) {
    const int point = hypothesis.point_of_marker[i];
    if (point == kMissingMarker) continue;
    const Eigen::Vector3d predicted = prior.rotation * body.layout.points.col(i) + prior.position;
    if ((points.col(point) - predicted).norm() > settings_.prior_gate) return false;
  }
  return true;
}

BodyLabels LabelMarkers(const MarkerLayout& layout,
                        const Eigen::Ref<const Eigen::Matrix3Xd>& points,
                        const LabelingSettings& settings, const std::optional<RigidPose>& prior) {
  MarkerLabeler labeler({layout}, settings);
  return labeler.LabelBody(0, points, prior);
}

}  // namespace dexmpc
