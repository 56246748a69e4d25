// The simulated motion capture: 240 Hz frames of the world's marker sites, delivered after the
// latency, with noise, occlusion bursts and spurious points at the set rates, shuffled, and
// deterministic for a seed.
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dexmpc/core/error.h"
#include "dexmpc/world/simulated_mocap.h"
#include "dexmpc/world/simulated_world.h"

namespace dexmpc {
namespace {

const std::string kWorld = std::string(DEXMPC_SOURCE_DIR) + "/models/phantom_lift/world.xml";

std::string SiteName(const mjModel* m, int site) { return mj_id2name(m, mjOBJ_SITE, site); }

// A mocap without randomness other than what a test switches on.
SimulatedMocapSettings Quiet() {
  SimulatedMocapSettings s;
  s.marker_noise = 0;
  s.occlusion_probability = 0;
  s.spurious_rate = 0;
  return s;
}

struct Delivered {
  double poll_time;
  MocapFrame frame;
  MocapFrameTruth truth;
};

// Runs the world for `seconds` (1 ms steps), capturing every step and polling every step.
std::vector<Delivered> Record(SimulatedWorld* world, SimulatedMocap* mocap, double seconds, bool step = true) {
  std::vector<Delivered> out;
  MocapFrame frame;
  MocapFrameTruth truth;
  const int steps = static_cast<int>(std::lround(seconds / world->timestep()));
  double t = world->time();
  for (int k = 0; k <= steps; ++k) {
    mocap->Capture(t);
    while (mocap->PollWithTruth(t, &frame, &truth)) out.push_back({t, frame, truth});
    if (step) {
      world->Step();
      t = world->time();
    } else {
      t += world->timestep();  // the world stands still; only time passes
    }
  }
  return out;
}

TEST(SimulatedMocap, SeesTheMarkerSites) {
  SimulatedWorld world(kWorld);
  SimulatedMocap mocap(world.model(), world.data());
  // 4 lid markers and 3 on each of 4 bases; fingertip markers only on request
  EXPECT_EQ(mocap.num_sites(), 16);
  for (int i = 0; i < mocap.num_sites(); ++i) {
    const std::string name = SiteName(world.model(), mocap.site(i));
    EXPECT_NE(name.find("marker"), std::string::npos) << name;
    EXPECT_EQ(name.find("tip_marker"), std::string::npos) << name;
  }
  SimulatedMocapSettings s;
  s.extra_sites = {"arm0_tip_marker"};
  SimulatedMocap with_tip(world.model(), world.data(), s);
  EXPECT_EQ(with_tip.num_sites(), 17);
  EXPECT_EQ(SiteName(world.model(), with_tip.site(16)), "arm0_tip_marker");
  EXPECT_EQ(with_tip.max_points(), 17 + s.max_spurious);

  s.extra_sites = {"no_such_site"};
  try {
    SimulatedMocap bad(world.model(), world.data(), s);
    FAIL() << "an unknown site was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_site"), std::string::npos) << e.what();
  }
  SimulatedMocapSettings wrong;
  wrong.frame_rate = 0;
  EXPECT_THROW(SimulatedMocap(world.model(), world.data(), wrong), std::invalid_argument);
  wrong = {};
  wrong.occlusion_max_frames = 0;
  EXPECT_THROW(SimulatedMocap(world.model(), world.data(), wrong), std::invalid_argument);
}

TEST(SimulatedMocap, FramesAt240HzArriveAfterTheLatency) {
  SimulatedWorld world(kWorld);
  SimulatedMocap mocap(world.model(), world.data());
  const std::vector<Delivered> frames = Record(&world, &mocap, 2.0);
  // frames captured at 0, 1/240, ..., 2 s; those captured after 2 s - 11 ms have not arrived yet
  ASSERT_EQ(static_cast<int>(mocap.frames_captured()), 481);
  EXPECT_EQ(static_cast<int>(frames.size()) + mocap.frames_pending(), 481);
  EXPECT_EQ(mocap.frames_pending(), 3);  // 11 ms = 2.64 frames
  for (size_t k = 0; k < frames.size(); ++k) {
    const MocapFrame& f = frames[k].frame;
    EXPECT_EQ(f.frame_number, static_cast<int>(k));
    EXPECT_NEAR(f.capture_time, k / 240.0, 1e-9);
    EXPECT_NEAR(f.arrival_time - f.capture_time, 0.011, 1e-12);
    // delivered at the first poll after it arrived (polls every 1 ms)
    EXPECT_LE(f.arrival_time, frames[k].poll_time + 1e-12);
    EXPECT_GT(f.arrival_time, frames[k].poll_time - 0.001 - 1e-9);
  }
  EXPECT_EQ(mocap.frames_dropped(), 0);
}

TEST(SimulatedMocap, PositionsAreThoseAtTheCaptureTime) {
  // noise-free frames at capture times that fall on world steps (every 6th frame: 25 ms) show
  // the kinematics of that step's state, not the stale site_xpos that mj_step leaves behind.
  SimulatedWorld world(kWorld);
  world.SetArmTorques(0, {0.3, 0.3, 0.3});  // arm 0 moves: its tip marker moves fast
  SimulatedMocapSettings s = Quiet();
  s.extra_sites = {"arm0_tip_marker"};
  s.shuffle = false;
  s.latency = 0;
  SimulatedMocap mocap(world.model(), world.data(), s);
  const mjModel* m = world.model();
  DataPtr scratch = MakeData(m);
  MocapFrame frame;
  MocapFrameTruth truth;
  int checked = 0;
  double largest_error = 0, largest_stale = 0;
  for (int k = 0; k <= 300; ++k) {
    const double t = world.time();
    mocap.Capture(t);
    mju_copy(scratch->qpos, world.data()->qpos, m->nq);
    mju_copy(scratch->mocap_pos, world.data()->mocap_pos, 3 * m->nmocap);
    mju_copy(scratch->mocap_quat, world.data()->mocap_quat, 4 * m->nmocap);
    mj_kinematics(m, scratch.get());
    while (mocap.PollWithTruth(t, &frame, &truth)) {
      if (std::abs(truth.capture_time - t) > 1e-9) continue;
      ++checked;
      ASSERT_EQ(frame.num_points(), mocap.num_sites());
      for (int i = 0; i < frame.num_points(); ++i) {
        const Eigen::Vector3d exact(scratch->site_xpos + 3 * truth.point_site[i]);
        const Eigen::Vector3d stale(world.data()->site_xpos + 3 * truth.point_site[i]);
        largest_error = std::max(largest_error, (frame.points[i] - exact).norm());
        largest_stale = std::max(largest_stale, (stale - exact).norm());
      }
    }
    world.Step();
  }
  EXPECT_GE(checked, 12);
  EXPECT_LT(largest_error, 1e-9);
  EXPECT_GT(largest_stale, 1e-5);  // the test would notice positions one step late
}

TEST(SimulatedMocap, InterpolatesBetweenSteps) {
  // a frame between two world steps lies on the segment between the two steps' positions.
  SimulatedWorld world(kWorld);
  world.SetArmTorques(0, {0.3, 0.3, 0.3});
  SimulatedMocapSettings s = Quiet();
  s.sites = {"arm0_tip_marker"};
  s.latency = 0;
  SimulatedMocap mocap(world.model(), world.data(), s);
  const int site = mocap.site(0);
  const mjModel* m = world.model();
  DataPtr scratch = MakeData(m);
  const auto tip = [&] {
    mju_copy(scratch->qpos, world.data()->qpos, m->nq);
    mj_kinematics(m, scratch.get());
    return Eigen::Vector3d(scratch->site_xpos + 3 * site);
  };
  for (int k = 0; k < 100; ++k) world.Step();
  mocap.Capture(world.time());
  MocapFrame frame;
  while (mocap.Poll(world.time(), &frame)) {}
  int checked = 0;
  for (int k = 0; k < 50; ++k) {
    const double t0 = world.time();
    const Eigen::Vector3d p0 = tip();
    world.Step();
    const double t1 = world.time();
    const Eigen::Vector3d p1 = tip();
    mocap.Capture(t1);
    while (mocap.Poll(t1, &frame)) {
      ASSERT_EQ(frame.num_points(), 1);
      const double w = (frame.capture_time - t0) / (t1 - t0);
      ASSERT_GT(w, 0.0);
      ASSERT_LE(w, 1.0 + 1e-9);
      EXPECT_LT((frame.points[0] - ((1 - w) * p0 + w * p1)).norm(), 1e-12);
      ++checked;
    }
  }
  EXPECT_GE(checked, 10);
}

TEST(SimulatedMocap, NoiseHasTheSetStd) {
  SimulatedWorld world(kWorld);
  SimulatedMocapSettings s = Quiet();
  s.marker_noise = 0.0003;
  s.seed = 7;
  SimulatedMocap mocap(world.model(), world.data(), s);
  const std::vector<Delivered> frames = Record(&world, &mocap, 10.0, /*step=*/false);
  double sum = 0, sum2 = 0;
  long n = 0;
  for (const Delivered& d : frames) {
    ASSERT_EQ(d.frame.num_points(), 16);
    for (int i = 0; i < d.frame.num_points(); ++i) {
      const Eigen::Vector3d exact(world.data()->site_xpos + 3 * d.truth.point_site[i]);
      const Eigen::Vector3d e = d.frame.points[i] - exact;
      sum += e.sum();
      sum2 += e.squaredNorm();
      n += 3;
    }
  }
  ASSERT_GT(n, 100000);
  const double mean = sum / n;
  const double std = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.00001);
  EXPECT_NEAR(std, 0.0003, 0.0003 * 0.02);  // 2%: ~7 standard errors at n = 115000
}

TEST(SimulatedMocap, OcclusionsAndSpuriousPointsHappenAtTheSetRates) {
  SimulatedWorld world(kWorld);
  SimulatedMocapSettings s = Quiet();
  s.occlusion_probability = 0.01;
  s.occlusion_min_frames = 1;
  s.occlusion_max_frames = 9;  // mean 5 frames
  s.spurious_rate = 0.2;
  s.seed = 3;
  SimulatedMocap mocap(world.model(), world.data(), s);
  const std::vector<Delivered> frames = Record(&world, &mocap, 60.0, /*step=*/false);
  const int num_sites = mocap.num_sites();
  ASSERT_GT(frames.size(), 14000u);

  // per site: visible (1) or not (0) in each frame
  std::map<int, std::vector<char>> seen;
  for (int i = 0; i < num_sites; ++i) seen[mocap.site(i)].assign(frames.size(), 0);
  long spurious = 0;
  int most_spurious = 0;
  for (size_t k = 0; k < frames.size(); ++k) {
    int frame_spurious = 0;
    for (int i = 0; i < frames[k].frame.num_points(); ++i) {
      const int site = frames[k].truth.point_site[i];
      if (site < 0) {
        ++frame_spurious;
        const Eigen::Vector3d& p = frames[k].frame.points[i];
        EXPECT_TRUE((p.array() >= s.spurious_min.array()).all() && (p.array() <= s.spurious_max.array()).all());
      } else {
        seen[site][k] = 1;
      }
    }
    spurious += frame_spurious;
    most_spurious = std::max(most_spurious, frame_spurious);
  }
  long hidden = 0, bursts = 0, visible = 0, longest = 0;
  for (const auto& [site, v] : seen) {
    long run = 0;
    for (size_t k = 0; k < v.size(); ++k) {
      if (!v[k]) {
        ++hidden;
        ++run;
        if (k == 0 || v[k - 1]) ++bursts;
      } else {
        ++visible;
        longest = std::max(longest, run);
        run = 0;
      }
    }
  }
  const double total = static_cast<double>(hidden + visible);
  // a visible marker starts a burst with p = 0.01 per frame; bursts last 5 frames on average:
  // hidden fraction 5 / (5 + 0.99 / 0.01) = 0.048
  EXPECT_NEAR(hidden / total, 0.048, 0.006);
  EXPECT_NEAR(static_cast<double>(bursts) / visible, 0.01, 0.0012);
  EXPECT_NEAR(static_cast<double>(hidden) / bursts, 5.0, 0.4);
  EXPECT_LE(longest, 18);  // at most two bursts back to back
  EXPECT_NEAR(static_cast<double>(spurious) / frames.size(), 0.2, 0.02);
  EXPECT_LE(most_spurious, s.max_spurious);
}

TEST(SimulatedMocap, PointsAreShuffled) {
  SimulatedWorld world(kWorld);
  SimulatedMocapSettings s = Quiet();
  SimulatedMocap shuffled(world.model(), world.data(), s);
  s.shuffle = false;
  SimulatedMocap ordered(world.model(), world.data(), s);
  const auto in_site_order = [](const Delivered& d) {
    return std::is_sorted(d.truth.point_site.begin(), d.truth.point_site.end());
  };
  const std::vector<Delivered> a = Record(&world, &shuffled, 1.0, false);
  const std::vector<Delivered> b = Record(&world, &ordered, 1.0, false);
  ASSERT_GT(a.size(), 200u);
  EXPECT_EQ(std::count_if(a.begin(), a.end(), in_site_order), 0);
  EXPECT_EQ(std::count_if(b.begin(), b.end(), in_site_order), static_cast<long>(b.size()));
  // the first markers change from frame to frame
  int changes = 0;
  for (size_t k = 1; k < a.size(); ++k) changes += a[k].truth.point_site[0] != a[k - 1].truth.point_site[0];
  EXPECT_GT(changes, static_cast<int>(a.size()) / 2);
}

TEST(SimulatedMocap, SameSeedSameFrames) {
  SimulatedMocapSettings s;
  s.occlusion_probability = 0.02;
  s.spurious_rate = 0.5;
  const auto record = [&](uint32_t seed) {
    SimulatedWorld world(kWorld);
    s.seed = seed;
    SimulatedMocap mocap(world.model(), world.data(), s);
    return Record(&world, &mocap, 0.5);
  };
  const std::vector<Delivered> a = record(11), b = record(11), c = record(12);
  ASSERT_EQ(a.size(), b.size());
  bool all_same = true, any_differs = false;
  for (size_t k = 0; k < a.size(); ++k) {
    all_same = all_same && a[k].frame.points == b[k].frame.points && a[k].truth.point_site == b[k].truth.point_site &&
               a[k].frame.capture_time == b[k].frame.capture_time;
    any_differs = any_differs || k >= c.size() || a[k].frame.points != c[k].frame.points;
  }
  EXPECT_TRUE(all_same);
  EXPECT_TRUE(any_differs);
}

TEST(SimulatedMocap, TimestampOptions) {
  SimulatedWorld world(kWorld);
  SimulatedMocapSettings s = Quiet();
  s.timestamps = MocapTimestamps::kArrival;
  SimulatedMocap arrival(world.model(), world.data(), s);
  for (const Delivered& d : Record(&world, &arrival, 0.2, false)) {
    EXPECT_EQ(d.frame.capture_time, d.frame.arrival_time);
    EXPECT_NEAR(d.frame.arrival_time - d.truth.capture_time, 0.011, 1e-12);
  }
  s.timestamps = MocapTimestamps::kCapture;
  s.clock_offset = 100.0;  // the tracker's clock runs 100 s ahead
  s.latency = 0.02;
  s.latency_jitter = 0.002;
  SimulatedMocap offset(world.model(), world.data(), s);
  double previous_arrival = -1;
  for (const Delivered& d : Record(&world, &offset, 0.5, false)) {
    EXPECT_NEAR(d.frame.capture_time - d.truth.capture_time, 100.0, 1e-9);
    const double delay = d.frame.arrival_time - d.truth.capture_time;
    EXPECT_GE(delay, 0.02 - 1e-12);
    EXPECT_LE(delay, 0.022 + 1e-12);
    EXPECT_GE(d.frame.arrival_time, previous_arrival);
    previous_arrival = d.frame.arrival_time;
  }
}

TEST(SimulatedMocap, OcclusionWindowsHideNamedSites) {
  SimulatedWorld world(kWorld);
  SimulatedMocap mocap(world.model(), world.data(), Quiet());
  // frames at 120/240 .. 131/240 s (away from the ends, whose times round either way)
  mocap.Occlude(0.499, 0.549, "object_marker");
  int hidden_frames = 0;
  for (const Delivered& d : Record(&world, &mocap, 1.0, false)) {
    const bool inside = d.truth.capture_time >= 0.499 && d.truth.capture_time < 0.549;
    int object_points = 0;
    for (const int site : d.truth.point_site) object_points += SiteName(world.model(), site).starts_with("object_marker");
    EXPECT_EQ(object_points, inside ? 0 : 4) << d.truth.capture_time;
    EXPECT_EQ(d.frame.num_points(), inside ? 12 : 16);
    hidden_frames += inside;
  }
  EXPECT_EQ(hidden_frames, 12);  // 50 ms at 240 Hz
}

TEST(SimulatedMocap, UnpolledFramesAreDroppedOldestFirst) {
  SimulatedWorld world(kWorld);
  SimulatedMocap mocap(world.model(), world.data(), Quiet());
  double t = 0;
  for (int k = 0; k < 1000; ++k, t += 0.001) mocap.Capture(t);  // 4 s of frames, nobody polls
  EXPECT_GT(mocap.frames_dropped(), 0);
  EXPECT_EQ(mocap.frames_dropped() + mocap.frames_pending(), mocap.frames_captured());
  MocapFrame frame;
  ASSERT_TRUE(mocap.Poll(t, &frame));
  EXPECT_EQ(frame.frame_number, static_cast<int>(mocap.frames_dropped()));
}

TEST(SimulatedMocap, ATimeBeforeThePreviousRestartsTheFrames) {
  SimulatedWorld world(kWorld);
  SimulatedMocap mocap(world.model(), world.data(), Quiet());
  for (int k = 0; k <= 100; ++k) mocap.Capture(1.0 + 0.001 * k);
  EXPECT_GT(mocap.frames_pending(), 0);
  mocap.Capture(0.0);  // the world was reset
  EXPECT_EQ(mocap.frames_pending(), 1);
  MocapFrame frame;
  EXPECT_FALSE(mocap.Poll(0.0105, &frame));
  ASSERT_TRUE(mocap.Poll(0.011, &frame));
  EXPECT_DOUBLE_EQ(frame.capture_time, 0.0);
}

TEST(SimulatedMocap, PollingDoesNotAllocate) {
  // frames are reused: after the first poll into a reserved frame nothing grows.
  SimulatedWorld world(kWorld);
  SimulatedMocap mocap(world.model(), world.data());
  MocapFrame frame;
  frame.Reserve(mocap.max_points());
  const Eigen::Vector3d* storage = nullptr;
  for (int k = 0; k < 500; ++k) {
    mocap.Capture(world.time());
    while (mocap.Poll(world.time(), &frame)) {
      if (!storage) storage = frame.points.data();
      EXPECT_EQ(frame.points.data(), storage);
    }
    world.Step();
  }
  EXPECT_NE(storage, nullptr);
}

}  // namespace
}  // namespace dexmpc
