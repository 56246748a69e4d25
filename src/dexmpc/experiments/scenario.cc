#include "dexmpc/experiments/scenario.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "dexmpc/core/error.h"
#include "dexmpc/core/model.h"
#include "dexmpc/experiments/metrics.h"
#include "dexmpc/robot/arm_registry.h"
#include "dexmpc/core/time_slack.h"

namespace dexmpc {
namespace {

// The figures of a run, key by key (a value that is not finite is written as null).
class Figures {
 public:
  explicit Figures(const char* experiment) : figures_({{"experiment", experiment}}) {}
  Figures& Number(const char* key, double value) {
    figures_[key] = std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
    return *this;
  }
  Figures& Bool(const char* key, bool value) {
    figures_[key] = value;
    return *this;
  }
  // The figures every experiment ends with (scenario.h); a real-time run adds how it kept up.
  ScenarioResult Finish(const ClosedLoop& loop, double error_rms, bool passed) {
    const RealTimeReport& rt = loop.real_time_report();
    if (rt.wall_seconds > 0) {
      Number("updates_per_second", rt.updates_per_second)
          .Number("mean_lag_ms", rt.mean_lag_ms)
          .Number("max_lag_ms", rt.max_lag_ms);
    }
    Number("error_rms_mm", error_rms * 1e3).Bool("passed", passed);
    return {figures_, passed};
  }

 private:
  nlohmann::json figures_;
};

// Adds the estimation figures (world truth against the estimator's view of the object) and
// whether they meet the motion-capture issue's target, position RMS under 1 mm; none when the
// planner saw the true state. They are not among the scenario's pass figures, which judge the
// control.
void EstimationFigures(const ClosedLoop& loop, double t0, double t1, Figures* json) {
  if (!loop.plant()->has_estimator()) return;
  const std::vector<RunSample>& samples = loop.samples();
  double rms, max, orms, omax;
  WindowStats(samples, t0, t1, EstimatePositionError, &rms, &max);
  WindowStats(samples, t0, t1, EstimateOrientationError, &orms, &omax);
  json->Number("estimate_position_rms_mm", rms * 1e3)
      .Number("estimate_orientation_rms_deg", orms * 180 / M_PI)
      .Bool("estimate_within_1mm", rms < 0.001);
  // the held object's identified mass at the end against the world's
  const SimulationAccess* sim = loop.plant()->simulation();
  const mjModel* world = sim ? sim->world_model() : nullptr;
  const int object = world ? mj_name2id(world, mjOBJ_BODY, "object") : -1;
  if (object >= 0 && !samples.empty()) {
    json->Number("object_mass_kg", world->body_mass[object]).Number("identified_mass_kg", samples.back().est_object_mass);
  }
}

// Scenarios share the lift: the task's target is the lifted pose; "down" is 5 cm below it.
class LiftScenarioBase : public Scenario {
 protected:
  void Remember(ClosedLoop& loop) {
    if (initialized_) return;
    mju_copy3(lifted_, loop.target());
    initialized_ = true;
  }
  void SetTargetOnce(ClosedLoop& loop, double t, double at, const double pos[3], const char* text) {
    if (t + kTimeSlack >= at && t < at + 0.5 * loop.plant()->control_period() + kTimeSlack) {
      loop.SetTarget(pos);
      loop.Event(text);
    }
  }
  bool initialized_ = false;
  double lifted_[3] = {0, 0, 0};
};

// Lift to +5 cm, hold, put it down, lift again (paper Fig. 5, 6).
class LiftDrop : public LiftScenarioBase {
 public:
  const char* name() const override { return "lift-drop"; }
  const char* description() const override {
    return "lift to +5 cm, hold 3 s, set down, lift again and hold 3 s";
  }
  // the script's times (s): up, down, up again; each hold is judged from kSettle after its lift
  static constexpr double kUp = 0.0, kDown = 5.0, kUpAgain = 7.0, kSettle = 2.0, kHoldAgain = 5.0;
  double duration() const override { return kUpAgain + kHoldAgain; }
  void Script(double t, ClosedLoop& loop) override {
    Remember(loop);
    const double down[3] = {lifted_[0], lifted_[1], lifted_[2] - 0.05};
    SetTargetOnce(loop, t, kUp, lifted_, "target up 5 cm");
    SetTargetOnce(loop, t, kDown, down, "target down 5 cm");
    SetTargetOnce(loop, t, kUpAgain, lifted_, "target up 5 cm");
  }
  ScenarioResult Summarize(const ClosedLoop& loop) const override {
    const auto& s = loop.samples();
    double rms1, max1, rms2, max2, tilt_rms, tilt_max;
    WindowStats(s, kUp + kSettle, kDown, HeightError, &rms1, &max1);
    WindowStats(s, kUpAgain + kSettle, duration(), HeightError, &rms2, &max2);
    WindowStats(s, kUp + kSettle, kDown, Tilt, &tilt_rms, &tilt_max);
    const double settle = SettleTime(s, kUp, 0.01, 1.0);
    const bool held = max1 < 0.02 && max2 < 0.02;
    Figures json(name());
    json.Number("settle_s", settle)
        .Number("hold1_rms_mm", rms1 * 1e3)
        .Number("hold1_max_mm", max1 * 1e3)
        .Number("hold2_rms_mm", rms2 * 1e3)
        .Number("hold2_max_mm", max2 * 1e3)
        .Number("hold1_tilt_max_deg", tilt_max * 180 / M_PI)
        .Bool("never_dropped", held);
    EstimationFigures(loop, 0.0, duration(), &json);
    return json.Finish(loop, std::max(rms1, rms2), held && rms1 < 0.005 && rms2 < 0.005);
  }
};

// Hold the height while the planar target moves on a 3 cm circle at 0.1 Hz (paper Fig. 7).
class Track : public LiftScenarioBase {
 public:
  static constexpr double kStart = 3.0, kRadius = 0.03, kFrequency = 0.1;
  const char* name() const override { return "track"; }
  const char* description() const override { return "lift, then follow a 3 cm circle at 0.1 Hz for 10 s"; }
  double duration() const override { return kStart + 1.0 / kFrequency; }
  void Script(double t, ClosedLoop& loop) override {
    Remember(loop);
    if (t < kStart) return;
    const double phase = 2 * M_PI * kFrequency * (t - kStart);
    // the circle starts at the lifted point and goes round it
    const double pos[3] = {lifted_[0] + kRadius * (std::cos(phase) - 1), lifted_[1] + kRadius * std::sin(phase),
                           lifted_[2]};
    loop.SetTarget(pos);
  }
  ScenarioResult Summarize(const ClosedLoop& loop) const override {
    const auto& s = loop.samples();
    double planar_rms, planar_max, height_rms, height_max;
    WindowStats(s, kStart, duration(), PlanarError, &planar_rms, &planar_max);
    WindowStats(s, kStart, duration(), HeightError, &height_rms, &height_max);
    Figures json(name());
    json.Number("track_planar_rms_mm", planar_rms * 1e3)
        .Number("track_planar_max_mm", planar_max * 1e3)
        .Number("track_height_rms_mm", height_rms * 1e3);
    EstimationFigures(loop, 0.0, duration(), &json);
    return json.Finish(loop, planar_rms, planar_rms < 0.01 && height_max < 0.03);
  }
};

// Error distance to the target in 3D.
double TargetError(const RunSample& s) { return std::hypot(PlanarError(s), HeightError(s)); }

// The first time in [from, until) from which the 3D target error stays below tol until `until`
// (NaN if it never does).
double RecoveryTime(const std::vector<RunSample>& s, double from, double tol, double until = INFINITY) {
  double since = NAN;
  for (const RunSample& x : s) {
    if (x.time < from || x.time >= until) continue;
    if (TargetError(x) < tol) {
      if (std::isnan(since)) since = x.time;
    } else {
      since = NAN;
    }
  }
  return since;
}

// Seconds from `end` (a disturbance's end) to `recovered` (RecoveryTime): 0 when the error never
// left the band, NaN when it never came back.
double SecondsToRecover(double recovered, double end) {
  return std::isnan(recovered) ? NAN : std::max(0.0, recovered - end);
}

// While holding, two bases slide 2 cm and turn 10 degrees over 1 s (paper Fig. 8).
class MoveBases : public LiftScenarioBase {
 public:
  static constexpr double kStart = 4.0, kDuration = 1.0;
  const char* name() const override { return "move-bases"; }
  const char* description() const override {
    return "hold, then arms 0 and 1 bases slide 2 cm and turn 10 degrees over 1 s";
  }
  double duration() const override { return 9.0; }
  void Script(double t, ClosedLoop& loop) override {
    Remember(loop);
    const mjModel* m = loop.simulation(name()).world_model();
    if (!bases_saved_) {
      const std::vector<ModelArm> arms = FindArms(m, "the world model");
      if (arms.size() < 2) throw InputError("the world model", name(), "moves the bases of arms 0 and 1: it needs two arms");
      for (int arm = 0; arm < 2; ++arm) {
        const int body = arms[arm].base_body;
        mju_copy3(base_pos_[arm], m->body_pos + 3 * body);
        mju_copy4(base_quat_[arm], m->body_quat + 4 * body);
      }
      bases_saved_ = true;
    }
    if (t < kStart || t > kStart + kDuration + 0.01) return;
    if (t < kStart + kTimeSlack + loop.plant()->control_period() * 0.5) loop.Event("bases start moving");
    const double f = std::min(1.0, (t - kStart) / kDuration);
    for (int arm = 0; arm < 2; ++arm) {
      // slide 2 cm sideways (tangentially) and turn 10 degrees about the vertical
      const double side = arm == 0 ? 1.0 : -1.0;
      double pos[3] = {base_pos_[arm][0], base_pos_[arm][1], base_pos_[arm][2]};
      const double radial = std::atan2(pos[1], pos[0]);
      pos[0] += -std::sin(radial) * 0.02 * f * side;
      pos[1] += std::cos(radial) * 0.02 * f * side;
      double turn[4], quat[4];
      const double axis[3] = {0, 0, 1};
      mju_axisAngle2Quat(turn, axis, side * 10 * M_PI / 180 * f);
      mju_mulQuat(quat, turn, base_quat_[arm]);
      loop.simulation(name()).MoveBase(arm, pos, quat);
    }
  }
  ScenarioResult Summarize(const ClosedLoop& loop) const override {
    const auto& s = loop.samples();
    const double recovered = RecoveryTime(s, kStart, 0.01);
    double rms, max;
    WindowStats(s, kStart, duration(), TargetError, &rms, &max);
    Figures json(name());
    // seconds after the move until the error stays within 1 cm; 0: it never left
    const double after = SecondsToRecover(recovered, kStart + kDuration);
    json.Number("recovered_after_s", after).Number("error_max_mm", max * 1e3);
    EstimationFigures(loop, 0.0, duration(), &json);
    const bool ok = !std::isnan(after) && after <= 2.0;
    return json.Finish(loop, rms, ok);
  }

 private:
  bool bases_saved_ = false;
  double base_pos_[2][3] = {}, base_quat_[2][4] = {};
};

// A unit vector from an azimuth and an elevation in degrees (PushSettings).
void Direction(double azimuth_deg, double elevation_deg, double force, double out[3]) {
  const double az = azimuth_deg * M_PI / 180, el = elevation_deg * M_PI / 180;
  out[0] = force * std::cos(el) * std::cos(az);
  out[1] = force * std::cos(el) * std::sin(az);
  out[2] = force * std::sin(el);
}

// External pushes (defaults: 1 N on the object for 0.2 s at 4 s, then 0.5 N down on arm 1's shin
// for 0.2 s at 7 s).
class Push : public LiftScenarioBase {
 public:
  explicit Push(const PushSettings& settings) : p_(settings) {
    if (p_.object_force < 0 || p_.arm_force < 0) throw InputError("", "push", "a force must be >= 0");
    if (!(p_.length > 0)) throw InputError("", "push", "its length must be positive");
    if (p_.object_time < 1.0) throw InputError("", "push", "the object push must start after 1 s (the lift)");
    if (p_.arm_time < p_.object_time + p_.length) {
      throw InputError("", "push", "the arm push must start after the object push has ended");
    }
    if (p_.arm_time + p_.length > duration()) throw InputError("", "push", "the arm push must end within the run");
    if (p_.arm < 0) throw InputError("", "push", "the arm index must be >= 0");
  }
  const char* name() const override { return "push"; }
  const char* description() const override {
    return "hold; push the object (1 N for 0.2 s), then an arm (0.5 N for 0.2 s)";
  }
  // 3 s after the arm push, at least 10 s
  double duration() const override { return std::max(10.0, p_.arm_time + 3.0); }
  void Script(double t, ClosedLoop& loop) override {
    Remember(loop);
    if (object_ < 0) {  // found once: the loop runs this every control period
      const mjModel* m = loop.simulation(name()).world_model();
      object_ = RequireId(m, mjOBJ_BODY, "object", "world model");
      const std::vector<ModelArm> arms = FindArms(m, "world model");
      if (p_.arm < 0 || p_.arm >= static_cast<int>(arms.size())) {
        throw InputError("world model", name(), "pushes arm " + std::to_string(p_.arm) + ", and the world has " +
                                                    std::to_string(arms.size()) + " arms");
      }
      shin_ = arms[p_.arm].shin_body;
    }
    const int object = object_, shin = shin_;
    const double half = 0.5 * loop.plant()->control_period();
    double push[3], arm_push[3];
    const double none[3] = {0, 0, 0};
    Direction(p_.object_azimuth_deg, p_.object_elevation_deg, p_.object_force, push);
    Direction(p_.arm_azimuth_deg, p_.arm_elevation_deg, p_.arm_force, arm_push);
    char text[96];
    if (std::abs(t - p_.object_time) < half) {
      loop.simulation(name()).ApplyForce(object, push);
      std::snprintf(text, sizeof text, "push object %.3g N", p_.object_force);
      loop.Event(text);
    }
    if (std::abs(t - p_.object_time - p_.length) < half) loop.simulation(name()).ApplyForce(object, none);
    if (std::abs(t - p_.arm_time) < half) {
      loop.simulation(name()).ApplyForce(shin, arm_push);
      std::snprintf(text, sizeof text, "push arm%d %.3g N", p_.arm, p_.arm_force);
      loop.Event(text);
    }
    if (std::abs(t - p_.arm_time - p_.length) < half) loop.simulation(name()).ApplyForce(shin, none);
  }
  ScenarioResult Summarize(const ClosedLoop& loop) const override {
    const auto& s = loop.samples();
    // recovery from the object push is judged before the arm push
    const double object_back = RecoveryTime(s, p_.object_time + p_.length, 0.01, p_.arm_time);
    const double arm_recovery = RecoveryTime(s, p_.arm_time, 0.01);
    double rms, max, rms2, max2, rms_all, max_all;
    WindowStats(s, p_.object_time, p_.arm_time, TargetError, &rms, &max);
    WindowStats(s, p_.arm_time, duration(), TargetError, &rms2, &max2);
    WindowStats(s, p_.object_time, duration(), TargetError, &rms_all, &max_all);
    // seconds after each push ended until the error stays within 1 cm; 0: it never left
    const double object_after = SecondsToRecover(object_back, p_.object_time + p_.length);
    const double arm_after = SecondsToRecover(arm_recovery, p_.arm_time + p_.length);
    Figures json(name());
    json.Number("object_push_recovered_after_s", object_after)
        .Number("object_push_error_max_mm", max * 1e3)
        .Number("arm_push_recovered_after_s", arm_after)
        .Number("arm_push_error_max_mm", max2 * 1e3);
    EstimationFigures(loop, 0.0, duration(), &json);
    const bool ok = !std::isnan(object_after) && object_after <= 2.0 && !std::isnan(arm_after) &&
                    arm_after <= 2.0;
    return json.Finish(loop, rms_all, ok);
  }

 private:
  PushSettings p_;
  int object_ = -1, shin_ = -1;  // world bodies
};

}  // namespace

std::vector<std::string> ScenarioNames() { return {"lift-drop", "track", "move-bases", "push"}; }

std::unique_ptr<Scenario> MakeScenario(const std::string& name, const ScenarioSettings& settings) {
  if (name == "lift-drop") return std::make_unique<LiftDrop>();
  if (name == "track") return std::make_unique<Track>();
  if (name == "move-bases") return std::make_unique<MoveBases>();
  if (name == "push") return std::make_unique<Push>(settings.push);
  std::string known;
  for (const std::string& n : ScenarioNames()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("", "experiment '" + name + "'", "unknown (known: " + known + ")");
}

}  // namespace dexmpc
