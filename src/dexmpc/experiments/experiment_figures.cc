#include "dexmpc/experiments/experiment_figures.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>

#include "dexmpc/core/object_radius.h"
#include "dexmpc/experiments/metrics.h"

namespace dexmpc {
namespace {

nlohmann::json NumberOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// Distance to the target in 3D.
double TargetError(const RunSample& s) { return std::hypot(PlanarError(s), HeightError(s)); }

double ErrorOf(FigureError e, const RunSample& s) {
  switch (e) {
    case FigureError::kHeight: return HeightError(s);
    case FigureError::kPlanar: return PlanarError(s);
    case FigureError::kTarget: return TargetError(s);
    case FigureError::kTilt: return Tilt(s);
    case FigureError::kYaw: return YawError(s);
  }
  return NAN;
}

// The first time in [from, until) from which the error stays below `tolerance` until `until`
// (NaN if it never does).
double RecoveryTime(const std::vector<RunSample>& s, FigureError e, double from, double tolerance, double until) {
  double since = NAN;
  for (const RunSample& x : s) {
    if (x.time < from || x.time >= until) continue;
    if (ErrorOf(e, x) < tolerance) {
      if (std::isnan(since)) since = x.time;
    } else {
      since = NAN;
    }
  }
  return since;
}

// A figure's value in the summary's unit.
double Measure(const FigureSpec& f, const std::vector<RunSample>& s, const std::map<std::string, double>& before) {
  switch (f.measure) {
    case FigureMeasure::kRms:
    case FigureMeasure::kMax: {
      double rms, max;
      WindowStats(s, f.from, f.until, [&](const RunSample& x) { return ErrorOf(f.error, x); }, &rms, &max);
      const double v = f.measure == FigureMeasure::kRms ? rms : max;
      const bool angle = f.error == FigureError::kTilt || f.error == FigureError::kYaw;
      return angle ? v * 180 / std::numbers::pi : v * 1e3;
    }
    case FigureMeasure::kSettle: return SettleTime(s, f.from, f.tolerance, f.hold);
    case FigureMeasure::kRecovery: {
      const double recovered = RecoveryTime(s, f.error, f.from, f.tolerance, f.until);
      return std::isnan(recovered) ? NAN : std::max(0.0, recovered - f.after);
    }
    case FigureMeasure::kWorst: {
      double worst = -INFINITY;
      for (const std::string& name : f.of) {
        const double v = before.at(name);
        if (std::isnan(v)) return NAN;
        worst = std::max(worst, v);
      }
      return worst;
    }
  }
  return NAN;
}

bool Meets(const FigureSpec& f, double v) {
  switch (f.threshold) {
    case Threshold::kNone: return true;
    case Threshold::kBelow: return v < f.limit;
    case Threshold::kAtMost: return v <= f.limit;
  }
  return false;
}

// The estimator's figures (world truth against its view of the object) and whether they meet the
// estimator's target, position RMS under 1 mm; none when the planner saw the true
// state.
void EstimationFigures(const ClosedLoop& loop, double t0, double t1, nlohmann::json* json) {
  if (!loop.plant()->has_estimator()) return;
  const std::vector<RunSample>& samples = loop.samples();
  double rms, max, orms, omax;
  WindowStats(samples, t0, t1, EstimatePositionError, &rms, &max);
  WindowStats(samples, t0, t1, EstimateOrientationError, &orms, &omax);
  (*json)["estimate_position_rms_mm"] = NumberOrNull(rms * 1e3);
  (*json)["estimate_orientation_rms_deg"] = NumberOrNull(orms * 180 / std::numbers::pi);
  (*json)["estimate_within_1mm"] = rms < 0.001;
  // the held object's identified mass at the end against the world's
  const SimulationAccess* sim = loop.plant()->simulation();
  const ModelObject* object = sim ? sim->world_platform().object() : nullptr;
  if (object && !samples.empty()) {
    const mjModel* world = sim->world_model();
    (*json)["object_mass_kg"] = NumberOrNull(world->body_mass[object->body]);
    (*json)["identified_mass_kg"] = NumberOrNull(samples.back().est_object_mass);
    // the world's object radius now (a scripted change may have varied it) against the planning
    // model's, and the change identified
    const ModelObject* planned = loop.task().platform.object();
    if (object->radius && planned && planned->radius) {
      const double world_radius = world->geom_size[3 * object->radius->main_cylinder()];
      (*json)["object_radius_change_mm"] = NumberOrNull((world_radius - planned->radius->radius()) * 1e3);
    }
    (*json)["identified_radius_change_mm"] = NumberOrNull(samples.back().est_object_radius_change * 1e3);
  }
}

}  // namespace

nlohmann::json ArmServoJson(const std::vector<ArmServoReport>& reports) {
  nlohmann::json arms = nlohmann::json::array();
  for (const ArmServoReport& r : reports) {
    const CommandLimitCounts& c = r.limits;
    arms.push_back({{"damped_ticks", r.damped_ticks},
                    {"damping_onsets", r.damping_onsets},
                    {"limits",
                     {{"range", c.range},
                      {"slew", c.slew},
                      {"velocity_target", c.velocity_target},
                      {"velocity_cut", c.velocity_cut},
                      {"velocity_cut_onsets", c.velocity_cut_onsets},
                      {"saturated", c.saturated}}}});
  }
  return arms;
}

uint64_t LimitTicks(const std::vector<ArmServoReport>& reports) {
  uint64_t ticks = 0;
  for (const ArmServoReport& r : reports) {
    const CommandLimitCounts& c = r.limits;
    ticks += c.range + c.slew + c.velocity_target + c.velocity_cut + c.saturated;
  }
  return ticks;
}

ScenarioResult SummarizeExperiment(const ExperimentSpec& spec, const ClosedLoop& loop) {
  const std::vector<RunSample>& samples = loop.samples();
  nlohmann::json json = {{"experiment", spec.name}};
  nlohmann::json checks = nlohmann::json::object();
  std::map<std::string, double> values;
  bool passed = true;
  for (const FigureSpec& f : spec.figures) {
    const double v = Measure(f, samples, values);
    values[f.name] = v;
    json[f.name] = NumberOrNull(v);
    if (f.threshold == Threshold::kNone) continue;
    const bool met = Meets(f, v);
    checks[f.name] = {{f.threshold == Threshold::kBelow ? "below" : "at_most", f.limit}, {"met", met}};
    passed = passed && met;
  }
  for (const FlagSpec& flag : spec.flags) {
    json[flag.name] = std::all_of(flag.figures.begin(), flag.figures.end(),
                                  [&](const std::string& name) { return checks[name]["met"].get<bool>(); });
  }
  EstimationFigures(loop, 0.0, spec.duration, &json);
  const RealTimeReport& rt = loop.real_time_report();
  if (rt.wall_seconds > 0) {
    json["updates_per_second"] = NumberOrNull(rt.updates_per_second);
    json["mean_lag_ms"] = NumberOrNull(rt.mean_lag_ms);
    json["max_lag_ms"] = NumberOrNull(rt.max_lag_ms);
  }
  if (const std::vector<ArmServoReport> servos = loop.plant()->servo_reports(); !servos.empty()) {
    json["driver_limit_ticks"] = LimitTicks(servos);
    json["arms"] = ArmServoJson(servos);
  }
  json["checks"] = checks;
  json["passed"] = passed;
  return {json, passed};
}

}  // namespace dexmpc
