#include <cstdio>
#include <cstdlib>
#include <gtest/gtest.h>
#include "dexmpc/estimation/rotation.h"
#include "dexmpc/estimation/state_estimator.h"
#include "synthetic_platform.h"
namespace dexmpc {
using namespace testing_support;
double Env(const char* n, double d) { const char* v = std::getenv(n); return v ? std::atof(v) : d; }
TEST(Dbg, Errors) {
  ModelPtr m = LoadModel(kTask);
  const Script moving = LiftAndCircle(m.get(), Env("WEAK", 0) > 0 ? Eigen::Vector3d(-0.4637, -0.886, 0) : Eigen::Vector3d::UnitX());
  const bool still = Env("STILL", 0) > 0;
  const Script script = [&](double t) { return moving(still ? 1.6 : t); };
  SyntheticMocapSettings ms; ms.noise = Env("NOISE", 0.0003); ms.occlusion_probability = Env("OCC", 0.003); ms.spurious_rate = Env("SPUR", 0.05); ms.seed = (uint32_t)Env("SEED", 1);
  SyntheticMocap mocap(m.get(), ms);
  StateEstimatorSettings s;
  s.object.acceleration_noise = Env("QA", s.object.acceleration_noise);
  s.object.tilt_acceleration_noise = Env("QT", s.object.tilt_acceleration_noise);
  s.object.yaw_acceleration_noise = Env("QY", s.object.yaw_acceleration_noise);
  s.assumed_latency = Env("LAT", 0.011);
  StateEstimator est(m.get(), s);
  MocapFrame frame;
  int hist[5][9] = {}; int miss[5] = {};
  PlannerState ps; SizeState(m.get(), &ps);
  const int oq = m->jnt_qposadr[mj_name2id(m.get(), mjOBJ_JOINT, "object")];
  double p2 = 0, a2 = 0; int n = 0; Eigen::Vector3d ab2 = Eigen::Vector3d::Zero(), pe2 = Eigen::Vector3d::Zero();
  for (int k = 0; k <= 6000; ++k) {
    const double t = 0.001 * k;
    const Truth truth = script(t);
    for (int arm = 0; arm < 4; ++arm) est.AddEncoders(arm, Encoders(truth, arm, t));
    mocap.Capture(t, script);
    while (mocap.Poll(t, &frame)) {
      est.AddMocapFrame(frame);
      // visible object markers: points within 2 mm of a true object marker at capture time
      mocap.Pose(script(frame.arrival_time - 0.011));
      int visible = 0;
      for (int j = 0; j < 4; ++j) { const Eigen::Vector3d q = mocap.SitePos("object_marker" + std::to_string(j));
        for (const auto& pt : frame.points) if ((pt - q).norm() < 0.002) { ++visible; break; } }
      hist[visible][est.status().object.last_num_markers]++;
      if (visible == 4 && est.status().object.last_num_markers == 3) {
        int missing = -1; for (int j = 0; j < 4; ++j) { bool has = false; for (int o = 0; o < frame.num_points(); ++o) {} (void)has; }
        // find missing via labeler on the frame directly
        BodyLabels l = LabelMarkers(est.labeler().layout(0), frame.PointMatrix());
        for (int j = 0; j < 4; ++j) if (l.point_of_marker[j] < 0) missing = j;
        miss[missing + 1]++;
        if (Env("DUMP", 0) > 0 && miss[missing+1] < 3) std::printf("frame status %s n %d missing %d rms %.5f\n", std::string(LabelStatusName(l.status)).c_str(), l.num_matched, missing, l.fit.rms_residual);
      }
      if (visible == 4 && est.status().object.last_num_markers == 0) { BodyLabels l = LabelMarkers(est.labeler().layout(0), frame.PointMatrix()); std::printf("notfound: %s hyps %d\n", std::string(LabelStatusName(l.status)).c_str(), l.num_hypotheses); }
    }
    if (k % 10 == 0 && t >= Env("T0", 2.0)) {
      est.Estimate(t, &ps);
      Eigen::Vector3d p(ps.state.data() + oq);
      Eigen::Quaterniond q = QuatFromMj(ps.state.data() + oq + 3);
      Eigen::Vector3d e = p - truth.object_pos;
      Eigen::Vector3d r = LogMap(truth.object_quat.conjugate() * q);  // body frame error
      if (Env("TRACE", 0) > 0 && k % 50 == 0) std::printf("t %.2f err %.3f mm ang %.3f deg  markers %d age %.3f z %.4f\n", t, 1e3*e.norm(), r.norm()*57.3, est.status().object.last_num_markers, est.status().object.age, truth.object_pos.z());
      p2 += e.squaredNorm(); a2 += r.squaredNorm(); ab2 += r.cwiseAbs2(); pe2 += e.cwiseAbs2(); ++n;
    }
  }
  for (int v = 0; v < 5; ++v) { std::printf("visible %d:", v); for (int k = 0; k < 5; ++k) std::printf(" %d", hist[v][k]); std::printf("\n"); }
  std::printf("missing: none %d  %d %d %d %d\n", miss[0], miss[1], miss[2], miss[3], miss[4]);
  std::printf("pos rms %.3f mm (xyz %.3f %.3f %.3f)  ang rms %.3f deg (body xyz %.3f %.3f %.3f)\n", 1e3*std::sqrt(p2/n),
    1e3*std::sqrt(pe2.x()/n), 1e3*std::sqrt(pe2.y()/n), 1e3*std::sqrt(pe2.z()/n),
    std::sqrt(a2/n)*57.3, std::sqrt(ab2.x()/n)*57.3, std::sqrt(ab2.y()/n)*57.3, std::sqrt(ab2.z()/n)*57.3);
}
}
