#include "dexmpc/estimation/marker_labeling.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <numeric>
#include <optional>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "../common/random_geometry.h"

namespace dexmpc {
namespace {

constexpr double kNoise = 0.0003;  // 0.3 mm per coordinate

// The lid of the object: 4 markers within a 35 mm disk at z = 0, all six
// pairwise distances at least 6.9 mm apart, every triangle at least 22 mm high.
MarkerLayout LidLayout() {
  MarkerLayout layout{"lid", Eigen::Matrix3Xd(3, 4)};
  layout.points << 0.016, -0.009, 0.013, -0.019,  //
      0.028, 0.033, -0.032, -0.012,               //
      0.0, 0.0, 0.0, 0.0;
  return layout;
}

// A 3-marker layout with the given side lengths |01|, |02|, |12| in the z = 0 plane.
MarkerLayout TriangleLayout(const std::string& name, double d01, double d02, double d12) {
  const double x = (d01 * d01 + d02 * d02 - d12 * d12) / (2.0 * d01);
  MarkerLayout layout{name, Eigen::Matrix3Xd(3, 3)};
  layout.points.col(0) = Eigen::Vector3d::Zero();
  layout.points.col(1) = Eigen::Vector3d(d01, 0.0, 0.0);
  layout.points.col(2) = Eigen::Vector3d(x, std::sqrt(d02 * d02 - x * x), 0.0);
  // centre the markers on the body origin.
  layout.points = layout.points.colwise() - layout.points.rowwise().mean();
  return layout;
}

// The four arm bases: 3 markers each, distinct distances within and across bases.
std::vector<MarkerLayout> BaseLayouts() {
  return {
      TriangleLayout("base0", 0.040, 0.055, 0.075), TriangleLayout("base1", 0.045, 0.065, 0.090),
      TriangleLayout("base2", 0.050, 0.080, 0.100), TriangleLayout("base3", 0.060, 0.085, 0.110)};
}

std::vector<MarkerLayout> AllLayouts() {
  std::vector<MarkerLayout> layouts = {LidLayout()};
  for (MarkerLayout& base : BaseLayouts()) layouts.push_back(std::move(base));
  return layouts;
}

using testing::RandomRotation;
using testing::UniformVector;

// One synthetic frame: the measured points and, for each body and marker, the
// column that holds it (kMissingMarker if it was removed).
struct Frame {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<int, kMaxLayoutMarkers>> truth;
  std::vector<RigidPose> poses;
  // true positions of every marker, removed ones included.
  std::vector<Eigen::Vector3d> true_markers;

  Eigen::Matrix3Xd Matrix() const {
    Eigen::Matrix3Xd m(3, points.size());
    for (size_t i = 0; i < points.size(); ++i) m.col(i) = points[i];
    return m;
  }
};

void AddBody(std::mt19937& rng, const MarkerLayout& layout, const RigidPose& pose, int removed,
             Frame* frame) {
  std::normal_distribution<double> noise(0.0, kNoise);
  std::array<int, kMaxLayoutMarkers> truth;
  truth.fill(kMissingMarker);
  for (int i = 0; i < layout.points.cols(); ++i) {
    const Eigen::Vector3d exact = pose.rotation * layout.points.col(i) + pose.position;
    frame->true_markers.push_back(exact);
    if (i == removed) continue;
    truth[i] = static_cast<int>(frame->points.size());
    frame->points.push_back(exact + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  frame->truth.push_back(truth);
  frame->poses.push_back(pose);
}

// A spurious point near centre, at least 5 mm from every true marker (real
// reflections do not sit on a marker: the cameras would merge the blobs).
void AddSpurious(std::mt19937& rng, const Eigen::Vector3d& centre, double half_width,
                 Frame* frame) {
  while (true) {
    const Eigen::Vector3d point = centre + UniformVector(rng, half_width);
    const bool clear =
        std::all_of(frame->true_markers.begin(), frame->true_markers.end(),
                    [&](const auto& marker) { return (marker - point).norm() > 0.005; });
    if (clear) {
      frame->points.push_back(point);
      return;
    }
  }
}

// Shuffles the columns, renumbering the truth to match.
void Shuffle(std::mt19937& rng, Frame* frame) {
  std::vector<int> order(frame->points.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<int> new_index(order.size());
  std::vector<Eigen::Vector3d> points(order.size());
  for (size_t i = 0; i < order.size(); ++i) {
    points[i] = frame->points[order[i]];
    new_index[order[i]] = static_cast<int>(i);
  }
  frame->points = points;
  for (auto& truth : frame->truth) {
    for (int& point : truth) {
      if (point != kMissingMarker) point = new_index[point];
    }
  }
}

RigidPose RandomObjectPose(std::mt19937& rng) {
  return {RandomRotation(rng), Eigen::Vector3d(0.0, 0.0, 0.15) + UniformVector(rng, 0.1)};
}

// Bases sit around the object, 0.3 m out, in random orientations.
RigidPose RandomBasePose(std::mt19937& rng, int base) {
  const double angle = std::numbers::pi / 2.0 * base + std::numbers::pi / 4.0;
  return {RandomRotation(rng), Eigen::Vector3d(0.3 * std::cos(angle), 0.3 * std::sin(angle), 0.0) +
                                   UniformVector(rng, 0.04)};
}

double AngleBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

// Counts mislabels of one body (a wrong point, or a point for a removed marker)
// and checks the pose. Returns the number of wrong labels.
int CountMislabels(const BodyLabels& labels, const std::array<int, kMaxLayoutMarkers>& truth,
                   const RigidPose& pose) {
  int wrong = 0;
  for (int i = 0; i < kMaxLayoutMarkers; ++i) wrong += labels.point_of_marker[i] != truth[i];
  if (labels.status == LabelStatus::kFound) {
    EXPECT_LT((labels.fit.position - pose.position).norm(), 0.002);
    EXPECT_LT(AngleBetween(labels.fit.rotation, pose.rotation), 0.1);
  }
  return wrong;
}

// The counts of a loop of labeling trials: wrong labels of the bodies found, bodies not found,
// and frames found ambiguous (where a test allows them).
struct LabelingTally {
  int mislabels = 0;
  int not_found = 0;
  int ambiguous = 0;

  // One body's labels at a trial: counted as ambiguous if that is allowed and so, else as found
  // (its wrong labels) or not found; each wrong or lost body is a failure of its own.
  void Add(int trial, const BodyLabels& labels, const std::array<int, kMaxLayoutMarkers>& truth,
           const RigidPose& pose, bool ambiguity_allowed = false) {
    if (ambiguity_allowed && labels.status == LabelStatus::kAmbiguous) {
      ++ambiguous;
    } else if (labels.status != LabelStatus::kFound) {
      ++not_found;
      ADD_FAILURE() << "trial " << trial << ": " << LabelStatusName(labels.status);
    } else {
      const int wrong = CountMislabels(labels, truth, pose);
      if (wrong > 0) ADD_FAILURE() << "trial " << trial << ": " << wrong << " mislabels";
      mislabels += wrong;
    }
  }

  void ExpectNoneWrongOrLost() const {
    EXPECT_EQ(mislabels, 0);
    EXPECT_EQ(not_found, 0);
  }
};

// The test layouts are what the search relies on: no two triangles (of the same
// or of different bodies) have side lengths within 2 tolerances of each other.
TEST(MarkerLabelingTest, TestLayoutsHaveNoCongruentTriangles) {
  const double separation = 2.0 * LabelingSettings().distance_tolerance;
  std::vector<std::array<double, 3>> triangles;
  for (const MarkerLayout& layout : AllLayouts()) {
    const Eigen::Matrix3Xd& p = layout.points;
    for (int i = 0; i < p.cols(); ++i) {
      for (int j = i + 1; j < p.cols(); ++j) {
        for (int k = j + 1; k < p.cols(); ++k) {
          std::array<double, 3> sides = {(p.col(i) - p.col(j)).norm(), (p.col(i) - p.col(k)).norm(),
                                         (p.col(j) - p.col(k)).norm()};
          std::sort(sides.begin(), sides.end());
          triangles.push_back(sides);
        }
      }
    }
  }
  for (size_t a = 0; a < triangles.size(); ++a) {
    for (size_t b = a + 1; b < triangles.size(); ++b) {
      double difference = 0.0;
      for (int s = 0; s < 3; ++s) {
        difference = std::max(difference, std::abs(triangles[a][s] - triangles[b][s]));
      }
      EXPECT_GT(difference, separation) << "triangles " << a << " and " << b;
    }
  }
  // the lid's six distances differ pairwise by more than 5 mm.
  const Eigen::Matrix3Xd& lid = LidLayout().points;
  std::vector<double> distances;
  for (int i = 0; i < 4; ++i) {
    for (int j = i + 1; j < 4; ++j) distances.push_back((lid.col(i) - lid.col(j)).norm());
  }
  for (size_t a = 0; a < distances.size(); ++a) {
    for (size_t b = a + 1; b < distances.size(); ++b) {
      EXPECT_GT(std::abs(distances[a] - distances[b]), 0.005);
    }
  }
  for (int i = 0; i < 4; ++i) EXPECT_LE(lid.col(i).norm(), 0.035);
}

const Eigen::Vector3d kWorkspaceCentre(0.0, 0.0, 0.15);

TEST(MarkerLabelingTest, ObjectWithMissingAndSpuriousMarkerIsLabeled) {
  std::mt19937 rng(21);
  MarkerLabeler labeler({LidLayout()});
  std::uniform_int_distribution<int> marker(0, 3);
  LabelingTally tally;
  for (int trial = 0; trial < 1000; ++trial) {
    Frame frame;
    const RigidPose pose = RandomObjectPose(rng);
    AddBody(rng, labeler.layout(0), pose, marker(rng), &frame);
    AddSpurious(rng, kWorkspaceCentre, 0.3, &frame);
    Shuffle(rng, &frame);

    const BodyLabels labels = labeler.LabelBody(0, frame.Matrix());
    tally.Add(trial, labels, frame.truth[0], pose);
    if (labels.status == LabelStatus::kFound) {
      EXPECT_EQ(labels.num_matched, 3);
    }
  }
  tally.ExpectNoneWrongOrLost();
}

// A spurious point within 5 cm of the object lies, in about 1% of frames, where
// it makes a triangle with two true markers that is congruent (within noise) to
// the triangle they make with the third: two 3-marker fits that only their
// residuals tell apart. Those frames must come out ambiguous, never mislabeled;
// a prior pose, as from tracking, settles them.
TEST(MarkerLabelingTest, SpuriousPointNextToTheObjectIsNeverMislabeled) {
  std::mt19937 rng(29);
  MarkerLabeler labeler({LidLayout()});
  std::uniform_int_distribution<int> marker(0, 3);
  LabelingTally tally;
  for (int trial = 0; trial < 1000; ++trial) {
    Frame frame;
    const RigidPose pose = RandomObjectPose(rng);
    AddBody(rng, labeler.layout(0), pose, marker(rng), &frame);
    AddSpurious(rng, pose.position, 0.05, &frame);
    Shuffle(rng, &frame);

    // without a prior: found right, or ambiguous
    const BodyLabels blind = labeler.LabelBody(0, frame.Matrix());
    if (blind.status == LabelStatus::kFound || blind.status == LabelStatus::kAmbiguous) {
      tally.Add(trial, blind, frame.truth[0], pose, /*ambiguity_allowed=*/true);
    }

    // the previous frame's pose: 3 mm and 0.03 rad away.
    RigidPose prior = pose;
    prior.position += Eigen::Vector3d(0.002, -0.002, 0.001);
    prior.rotation = prior.rotation * Eigen::AngleAxisd(0.03, Eigen::Vector3d::UnitX()).matrix();
    tally.Add(trial, labeler.LabelBody(0, frame.Matrix(), prior), frame.truth[0], pose);
  }
  tally.ExpectNoneWrongOrLost();
  EXPECT_LE(tally.ambiguous, 40);  // about 2% expected
  std::printf("ambiguous without a prior: %d of 1000 frames\n", tally.ambiguous);
}

// A spurious point 5 mm (17 noise sigmas) from where the missing marker should
// be can fall inside the association gate of a seed pose; it must not be taken
// for the marker. (Much closer, it cannot always be told from the marker: at
// 4 mm the pose fitted to the other three predicts the far marker of the lid
// only to about 0.8 mm, and a few ghosts pass for it.) Moved about along the
// circle that keeps its distances to two true markers, it makes a triangle with
// them congruent to theirs with the third: such frames are ambiguous.
TEST(MarkerLabelingTest, SpuriousPointNearTheMissingMarkerIsNotTakenForIt) {
  std::mt19937 rng(30);
  MarkerLabeler labeler({LidLayout()});
  std::uniform_int_distribution<int> marker(0, 3);
  std::normal_distribution<double> normal(0.0, 1.0);
  LabelingTally tally;
  for (int trial = 0; trial < 1000; ++trial) {
    Frame frame;
    const RigidPose pose = RandomObjectPose(rng);
    const int removed = marker(rng);
    AddBody(rng, labeler.layout(0), pose, removed, &frame);
    const Eigen::Vector3d direction =
        Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    frame.points.push_back(frame.true_markers[removed] + 0.005 * direction);
    Shuffle(rng, &frame);

    tally.Add(trial, labeler.LabelBody(0, frame.Matrix()), frame.truth[0], pose, /*ambiguity_allowed=*/true);
  }
  tally.ExpectNoneWrongOrLost();
  EXPECT_LE(tally.ambiguous, 150);  // about 10% expected
  std::printf("ambiguous: %d of 1000 frames\n", tally.ambiguous);
}

TEST(MarkerLabelingTest, ObjectAndBasesInOneFrameAreAllLabeled) {
  std::mt19937 rng(22);
  MarkerLabeler labeler(AllLayouts());
  std::uniform_int_distribution<int> marker(0, 3);
  LabelingTally tally;
  for (int trial = 0; trial < 1000; ++trial) {
    Frame frame;
    const RigidPose object_pose = RandomObjectPose(rng);
    AddBody(rng, labeler.layout(0), object_pose, marker(rng), &frame);
    for (int base = 0; base < 4; ++base) {
      AddBody(rng, labeler.layout(1 + base), RandomBasePose(rng, base), kMissingMarker, &frame);
    }
    AddSpurious(rng, kWorkspaceCentre, 0.35, &frame);
    AddSpurious(rng, kWorkspaceCentre, 0.35, &frame);
    Shuffle(rng, &frame);

    const std::vector<BodyLabels> labels = labeler.LabelFrame(frame.Matrix()).bodies;
    ASSERT_EQ(labels.size(), 5u);
    std::set<int> used;
    for (int body = 0; body < 5; ++body) {
      SCOPED_TRACE("body " + std::to_string(body));
      tally.Add(trial, labels[body], frame.truth[body], frame.poses[body]);
      if (labels[body].status != LabelStatus::kFound) continue;
      for (const int point : labels[body].point_of_marker) {
        if (point == kMissingMarker) continue;
        EXPECT_TRUE(used.insert(point).second) << "point " << point << " reused";
      }
    }
  }
  tally.ExpectNoneWrongOrLost();
}

// Two bodies whose layouts put a marker at the same place: the point there goes
// to one of them only, and the other is found without it.
TEST(MarkerLabelingTest, SharedPointGoesToOneBody) {
  const MarkerLayout lid = LidLayout();
  MarkerLayout neighbour{"neighbour", Eigen::Matrix3Xd(3, 4)};
  neighbour.points.col(0) = lid.points.col(0);
  neighbour.points.col(1) = Eigen::Vector3d(0.090, 0.050, 0.020);
  neighbour.points.col(2) = Eigen::Vector3d(0.070, -0.040, 0.010);
  neighbour.points.col(3) = Eigen::Vector3d(0.125, 0.0, -0.015);
  MarkerLabeler labeler({lid, neighbour});
  std::mt19937 rng(31);
  for (int trial = 0; trial < 50; ++trial) {
    Frame frame;
    const RigidPose pose = RandomObjectPose(rng);
    AddBody(rng, lid, pose, kMissingMarker, &frame);
    // the neighbour's first marker is the lid's.
    std::array<int, kMaxLayoutMarkers> truth = frame.truth[0];
    for (int i = 1; i < 4; ++i) {
      truth[i] = static_cast<int>(frame.points.size());
      frame.points.push_back(pose.rotation * neighbour.points.col(i) + pose.position);
    }
    const std::vector<BodyLabels> labels = labeler.LabelFrame(frame.Matrix()).bodies;
    ASSERT_EQ(labels[0].status, LabelStatus::kFound) << "trial " << trial;
    ASSERT_EQ(labels[1].status, LabelStatus::kFound) << "trial " << trial;
    EXPECT_EQ(labels[0].num_matched + labels[1].num_matched, 7);
    const bool lid_has_it = labels[0].point_of_marker[0] == frame.truth[0][0];
    const bool neighbour_has_it = labels[1].point_of_marker[0] == frame.truth[0][0];
    EXPECT_NE(lid_has_it, neighbour_has_it) << "trial " << trial;
    for (int i = 1; i < 4; ++i) {
      EXPECT_EQ(labels[0].point_of_marker[i], frame.truth[0][i]);
      EXPECT_EQ(labels[1].point_of_marker[i], truth[i]);
    }
  }
}

TEST(MarkerLabelingTest, CompleteObjectAmongClutterIsLabeled) {
  std::mt19937 rng(23);
  MarkerLabeler labeler({LidLayout()});
  int mislabels = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Frame frame;
    const RigidPose pose = RandomObjectPose(rng);
    AddBody(rng, labeler.layout(0), pose, kMissingMarker, &frame);
    // 16 other points around the object: about 20 in the frame.
    for (int i = 0; i < 16; ++i) AddSpurious(rng, pose.position, 0.15, &frame);
    Shuffle(rng, &frame);
    const BodyLabels labels = labeler.LabelBody(0, frame.Matrix());
    ASSERT_EQ(labels.status, LabelStatus::kFound) << "trial " << trial;
    EXPECT_EQ(labels.num_matched, 4);
    mislabels += CountMislabels(labels, frame.truth[0], pose);
  }
  EXPECT_EQ(mislabels, 0);
}

TEST(MarkerLabelingTest, TwoMarkersAreTooFewAndAnEmptyFrameIsNotFound) {
  std::mt19937 rng(24);
  MarkerLabeler labeler({LidLayout()});
  Frame frame;
  const RigidPose pose = RandomObjectPose(rng);
  AddBody(rng, labeler.layout(0), pose, kMissingMarker, &frame);
  const Eigen::Matrix3Xd all = frame.Matrix();

  const BodyLabels two = labeler.LabelBody(0, all.leftCols(2));
  EXPECT_EQ(two.status, LabelStatus::kTooFewMarkers);
  EXPECT_EQ(two.point_of_marker, BodyLabels::MissingLabels());
  EXPECT_FALSE(two.fit.ok());

  const BodyLabels empty = labeler.LabelBody(0, Eigen::Matrix3Xd(3, 0));
  EXPECT_EQ(empty.status, LabelStatus::kNotFound);
  EXPECT_EQ(empty.point_of_marker, BodyLabels::MissingLabels());

  EXPECT_EQ(labeler.LabelBody(0, all.leftCols(1)).status, LabelStatus::kNotFound);
  EXPECT_EQ(labeler.LabelBody(0, all.leftCols(3)).status, LabelStatus::kFound);
  EXPECT_EQ(labeler.LabelFrame(Eigen::Matrix3Xd(3, 0)).bodies[0].status, LabelStatus::kNotFound);

  // with four markers required, three are too few.
  LabelingSettings strict;
  strict.min_markers = 4;
  MarkerLabeler strict_labeler({LidLayout()}, strict);
  EXPECT_EQ(strict_labeler.LabelBody(0, all.leftCols(3)).status, LabelStatus::kTooFewMarkers);
  EXPECT_EQ(strict_labeler.LabelBody(0, all).status, LabelStatus::kFound);
}

// Three points whose distances match the layout within the seed tolerance but
// whose shape does not match it at noise level are not the body.
TEST(MarkerLabelingTest, DistortedTriangleIsRejected) {
  const MarkerLayout lid = LidLayout();
  MarkerLabeler labeler({lid});
  Eigen::Matrix3Xd points = lid.points.leftCols(3);
  const Eigen::Vector3d centroid = points.rowwise().mean();
  const BodyLabels exact = labeler.LabelBody(0, points);
  ASSERT_EQ(exact.status, LabelStatus::kFound);
  // marker 0 moved 2.5 mm away from the centroid: distances change by < 2.5 mm.
  points.col(0) += 0.0025 * (points.col(0) - centroid).normalized();
  const BodyLabels distorted = labeler.LabelBody(0, points);
  EXPECT_EQ(distorted.status, LabelStatus::kTooFewMarkers);
  EXPECT_FALSE(distorted.fit.ok());
}

TEST(MarkerLabelingTest, SymmetricLayoutIsAmbiguous) {
  // a square: every rotation by 90 degrees fits as well.
  MarkerLayout square{"square", Eigen::Matrix3Xd(3, 4)};
  square.points << 0.02, -0.02, -0.02, 0.02,  //
      0.02, 0.02, -0.02, -0.02,               //
      0.0, 0.0, 0.0, 0.0;
  std::mt19937 rng(25);
  Frame frame;
  const RigidPose pose = RandomObjectPose(rng);
  AddBody(rng, square, pose, kMissingMarker, &frame);
  const BodyLabels labels = LabelMarkers(square, frame.Matrix());
  EXPECT_EQ(labels.status, LabelStatus::kAmbiguous);
  EXPECT_GE(labels.num_hypotheses, 4);
  EXPECT_EQ(labels.point_of_marker, BodyLabels::MissingLabels());

  // the previous pose settles it.
  const BodyLabels with_prior = LabelMarkers(square, frame.Matrix(), {}, pose);
  ASSERT_EQ(with_prior.status, LabelStatus::kFound);
  EXPECT_EQ(with_prior.point_of_marker, frame.truth[0]);
}

// A flat, mirror-symmetric layout (an isosceles triangle, as a base's three markers nearly are)
// fits exactly turned over about its axis of symmetry; an upright body's query tells the two apart.
TEST(MarkerLabelingTest, AnUprightQueryRefusesTheLayoutTurnedOver) {
  const MarkerLayout triangle = TriangleLayout("isosceles", 0.05, 0.05, 0.06);
  MarkerLabeler labeler({triangle});
  std::mt19937 rng(31);
  Frame frame;
  // upright, yawed by 0.7 rad
  const RigidPose pose{Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).matrix(), Eigen::Vector3d(0.2, 0.1, 0.0)};
  AddBody(rng, triangle, pose, kMissingMarker, &frame);

  const FrameLabels anywhere = labeler.LabelFrame(frame.Matrix());
  EXPECT_EQ(anywhere.bodies[0].status, LabelStatus::kAmbiguous);

  std::vector<BodyQuery> upright(1);
  upright[0].up = Eigen::Vector3d::UnitZ();
  upright[0].max_tilt = 0.5;
  const FrameLabels labels = labeler.LabelFrame(frame.Matrix(), upright);
  ASSERT_EQ(labels.bodies[0].status, LabelStatus::kFound);
  EXPECT_EQ(labels.bodies[0].point_of_marker, frame.truth[0]);
  EXPECT_LT(AngleBetween(labels.bodies[0].fit.rotation, pose.rotation), 0.05);  // turned over: pi

  // the constraint holds for the search beyond a body's region too
  upright[0].region_center = Eigen::Vector3d(-1, -1, 0);
  upright[0].region_radius = 0.1;
  const FrameLabels moved = labeler.LabelFrame(frame.Matrix(), upright);
  ASSERT_EQ(moved.bodies[0].status, LabelStatus::kFound);
  EXPECT_EQ(moved.bodies[0].point_of_marker, frame.truth[0]);

  upright[0].max_tilt = -0.1;
  EXPECT_THROW(labeler.LabelFrame(frame.Matrix(), upright), std::invalid_argument);
  upright[0].max_tilt = 0.5;
  upright[0].up = Eigen::Vector3d::Zero();
  EXPECT_THROW(labeler.LabelFrame(frame.Matrix(), upright), std::invalid_argument);
}

// Queries as a tracker has them: each body's pose 5 mm and a few degrees off, as its prior and
// the centre of its region (8 cm).
std::vector<BodyQuery> TrackedQueries(const std::vector<RigidPose>& poses) {
  std::vector<BodyQuery> queries;
  for (const RigidPose& pose : poses) {
    RigidPose prior = pose;
    prior.position += Eigen::Vector3d(0.003, -0.003, 0.002);
    prior.rotation = prior.rotation * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()).matrix();
    queries.push_back(BodyQuery{prior, prior.position, 0.08});
  }
  return queries;
}

TEST(MarkerLabelingTest, IdenticalBodiesNeedPriors) {
  const MarkerLayout base = BaseLayouts()[0];
  MarkerLabeler labeler({base, base});
  std::mt19937 rng(26);
  Frame frame;
  AddBody(rng, base, RandomBasePose(rng, 0), kMissingMarker, &frame);
  AddBody(rng, base, RandomBasePose(rng, 1), kMissingMarker, &frame);
  Shuffle(rng, &frame);

  const FrameLabels blind = labeler.LabelFrame(frame.Matrix());
  EXPECT_EQ(blind.bodies[0].status, LabelStatus::kAmbiguous);
  EXPECT_EQ(blind.bodies[1].status, LabelStatus::kAmbiguous);
  EXPECT_EQ(std::count(blind.body_of_point.begin(), blind.body_of_point.end(), kNoBody), 6);

  std::vector<BodyQuery> queries = TrackedQueries(frame.poses);
  const FrameLabels tracked = labeler.LabelFrame(frame.Matrix(), queries);
  for (int body = 0; body < 2; ++body) {
    ASSERT_EQ(tracked.bodies[body].status, LabelStatus::kFound) << body;
    EXPECT_EQ(tracked.bodies[body].point_of_marker, frame.truth[body]);
    for (const int point : frame.truth[body]) {
      if (point != kMissingMarker) {
        EXPECT_EQ(tracked.body_of_point[point], body);
      }
    }
  }

  // priors without regions: the first body takes its markers, the second gets the rest, with or
  // without a prior of its own.
  for (BodyQuery& query : queries) query.region_radius = std::numeric_limits<double>::infinity();
  queries[1].prior.reset();
  const FrameLabels half = labeler.LabelFrame(frame.Matrix(), queries);
  for (int body = 0; body < 2; ++body) {
    ASSERT_EQ(half.bodies[body].status, LabelStatus::kFound) << body;
    EXPECT_EQ(half.bodies[body].point_of_marker, frame.truth[body]);
  }
}

// A body moved out of its region is found anywhere among the points left; a body missing from
// its region does not take another's markers that lie in that other's region.
TEST(MarkerLabelingTest, RegionsTellIdenticalBodiesApart) {
  const MarkerLayout base = BaseLayouts()[0];
  MarkerLabeler labeler({base, base});
  std::mt19937 rng(29);
  for (int trial = 0; trial < 20; ++trial) {
    Frame frame;
    AddBody(rng, base, RandomBasePose(rng, 0), kMissingMarker, &frame);
    AddBody(rng, base, RandomBasePose(rng, 1), kMissingMarker, &frame);
    for (int i = 0; i < 4; ++i) AddSpurious(rng, kWorkspaceCentre, 0.35, &frame);
    Shuffle(rng, &frame);

    // body 1 was moved 30 cm since its estimate: found outside its region, without its prior.
    std::vector<BodyQuery> queries = TrackedQueries(frame.poses);
    queries[1].prior->position += Eigen::Vector3d(0.0, 0.3, 0.0);
    queries[1].region_center = queries[1].prior->position;
    const FrameLabels moved = labeler.LabelFrame(frame.Matrix(), queries);
    for (int body = 0; body < 2; ++body) {
      ASSERT_EQ(moved.bodies[body].status, LabelStatus::kFound) << "trial " << trial << " body " << body;
      EXPECT_EQ(moved.bodies[body].point_of_marker, frame.truth[body]) << "trial " << trial;
    }

    // body 0's estimate is far from every marker; body 1's region holds only its origin, not its
    // markers (too few in it). Body 0, searched anywhere first, finds body 1's markers but refuses
    // them (they lie in body 1's region); body 1 then finds them outside its region.
    queries = TrackedQueries(frame.poses);
    queries[0].prior->position += Eigen::Vector3d(0.0, 0.0, 1.0);
    queries[0].region_center = queries[0].prior->position;
    queries[1].region_center = frame.poses[1].position;
    queries[1].region_radius = 0.005;
    Frame without_body0;
    for (int i = 0; i < static_cast<int>(frame.points.size()); ++i) {
      if (std::find(frame.truth[0].begin(), frame.truth[0].end(), i) == frame.truth[0].end()) {
        without_body0.points.push_back(frame.points[i]);
      }
    }
    const FrameLabels refused = labeler.LabelFrame(without_body0.Matrix(), queries);
    EXPECT_NE(refused.bodies[0].status, LabelStatus::kFound) << "trial " << trial;
    ASSERT_EQ(refused.bodies[1].status, LabelStatus::kFound) << "trial " << trial;
    EXPECT_EQ(refused.bodies[1].num_matched, 3);
  }
}

// A body with a marker hidden whose measured triangle matches no layout triangle (here: a
// distance tolerance far below the noise) is found from its prior alone.
TEST(MarkerLabelingTest, PartialBodyNearItsPriorIsFoundWithoutASeed) {
  LabelingSettings strict;
  strict.distance_tolerance = 0.00002;
  MarkerLabeler labeler({LidLayout()}, strict);
  std::mt19937 rng(30);
  int found_without_prior = 0;
  for (int trial = 0; trial < 50; ++trial) {
    Frame frame;
    const RigidPose pose = RandomObjectPose(rng);
    AddBody(rng, labeler.layout(0), pose, trial % 4, &frame);
    for (int i = 0; i < 6; ++i) AddSpurious(rng, pose.position, 0.15, &frame);
    Shuffle(rng, &frame);
    found_without_prior += labeler.LabelBody(0, frame.Matrix()).status == LabelStatus::kFound;
    RigidPose prior = pose;
    prior.position += Eigen::Vector3d(0.004, 0.0, -0.002);
    const BodyLabels tracked = labeler.LabelBody(0, frame.Matrix(), prior);
    ASSERT_EQ(tracked.status, LabelStatus::kFound) << "trial " << trial;
    EXPECT_EQ(tracked.point_of_marker, frame.truth[0]) << "trial " << trial;
  }
  EXPECT_LE(found_without_prior, 5);
}

TEST(MarkerLabelingTest, PriorPoseSkipsTheSearch) {
  std::mt19937 rng(27);
  MarkerLabeler labeler({LidLayout()});
  Frame frame;
  const RigidPose pose = RandomObjectPose(rng);
  AddBody(rng, labeler.layout(0), pose, kMissingMarker, &frame);
  for (int i = 0; i < 10; ++i) AddSpurious(rng, pose.position, 0.15, &frame);
  Shuffle(rng, &frame);

  RigidPose prior = pose;
  prior.position += Eigen::Vector3d(0.004, 0.0, -0.002);  // moved 4.5 mm since
  const BodyLabels tracked = labeler.LabelBody(0, frame.Matrix(), prior);
  ASSERT_EQ(tracked.status, LabelStatus::kFound);
  EXPECT_EQ(tracked.num_hypotheses, 1);  // the fast path
  EXPECT_EQ(tracked.point_of_marker, frame.truth[0]);

  // a prior far off does no harm: the full search still runs.
  prior.position += Eigen::Vector3d(0.2, 0.0, 0.0);
  const BodyLabels searched = labeler.LabelBody(0, frame.Matrix(), prior);
  ASSERT_EQ(searched.status, LabelStatus::kFound);
  EXPECT_EQ(searched.point_of_marker, frame.truth[0]);
}

TEST(MarkerLabelingTest, NonFinitePointsAreIgnored) {
  std::mt19937 rng(28);
  MarkerLabeler labeler({LidLayout()});
  Frame frame;
  const RigidPose pose = RandomObjectPose(rng);
  AddBody(rng, labeler.layout(0), pose, kMissingMarker, &frame);
  Eigen::Matrix3Xd points(3, 5);
  points << frame.Matrix(), Eigen::Vector3d::Constant(std::nan(""));
  const BodyLabels labels = labeler.LabelBody(0, points);
  ASSERT_EQ(labels.status, LabelStatus::kFound);
  EXPECT_EQ(labels.point_of_marker, frame.truth[0]);
}

TEST(MarkerLabelingTest, InvalidLayoutsAndSettingsThrow) {
  MarkerLayout two{"two", Eigen::Matrix3Xd::Random(3, 2)};
  EXPECT_THROW(MarkerLabeler({two}), std::invalid_argument);
  MarkerLayout nine{"nine", Eigen::Matrix3Xd::Random(3, 9)};
  EXPECT_THROW(MarkerLabeler({nine}), std::invalid_argument);
  MarkerLayout collinear{"collinear", Eigen::Matrix3Xd(3, 3)};
  collinear.points << 0.0, 0.02, 0.05, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  EXPECT_THROW(MarkerLabeler({collinear}), std::invalid_argument);
  MarkerLayout crowded = LidLayout();
  crowded.points.col(3) = crowded.points.col(0) + Eigen::Vector3d(0.004, 0.0, 0.0);
  EXPECT_THROW(MarkerLabeler({crowded}), std::invalid_argument);

  LabelingSettings settings;
  settings.min_markers = 2;
  EXPECT_THROW(MarkerLabeler({LidLayout()}, settings), std::invalid_argument);
  settings = LabelingSettings();
  settings.distance_tolerance = -1.0;
  EXPECT_THROW(MarkerLabeler({LidLayout()}, settings), std::invalid_argument);

  MarkerLabeler labeler({LidLayout()});
  const std::vector<BodyQuery> queries(2);
  EXPECT_THROW(labeler.LabelFrame(Eigen::Matrix3Xd(3, 0), queries), std::invalid_argument);
}

TEST(MarkerLabelingTest, StatusNamesAreDistinct) {
  std::set<std::string> names;
  for (const LabelStatus status : {LabelStatus::kFound, LabelStatus::kTooFewMarkers,
                                   LabelStatus::kAmbiguous, LabelStatus::kNotFound}) {
    names.insert(std::string(LabelStatusName(status)));
  }
  EXPECT_EQ(names.size(), 4u);
  EXPECT_EQ(LabelStatusName(LabelStatus::kTooFewMarkers), "too few markers");
}

}  // namespace
}  // namespace dexmpc
