#include "dexmpc/experiments/experiment_file.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <map>
#include <numbers>

#include "dexmpc/config/toml_reader.h"
#include "dexmpc/core/error.h"
#include "dexmpc/core/time_slack.h"
#include "dexmpc/experiments/run_choices.h"

namespace dexmpc {
namespace {

constexpr double kDegree = std::numbers::pi / 180;

// EventAction's alternatives in order, as files spell them.
constexpr const char* kEventKinds[] = {"target", "ramp", "circle", "lissajous", "turn", "move-base", "push", "change-object"};
static_assert(std::size(kEventKinds) == std::variant_size_v<EventAction>);

// The times events and figures may name: "ID.start", "ID.end" of an event read before, and "end"
// (the run's).
class KnownTimes {
 public:
  void Add(const ExperimentEvent& e) {
    if (e.id.empty()) return;
    times_[e.id + ".start"] = e.at;
    times_[e.id + ".end"] = e.until;
  }
  void SetEnd(double end) { times_["end"] = end; }
  // The key's time: a number, or a name above; `fallback` when absent.
  double Read(TomlTable& t, const char* key, double fallback) const {
    const toml::node* node = t.Find(key);
    if (!node) return fallback;
    if (const auto name = node->value<std::string>()) {
      const auto it = times_.find(*name);
      if (it != times_.end()) return it->second;
      std::string known;
      for (const auto& [k, v] : times_) known += (known.empty() ? "" : ", ") + k;
      throw InputError(t.path(), t.Key(key), "'" + *name + "' names no time (known: " + known + ")");
    }
    return t.NumberOf(*node, key, 0, kMaxExperimentDuration);
  }

 private:
  std::map<std::string, double> times_;
};

void ReadOffset(TomlTable& t, double out[3]) {
  if (!t.Find("offset")) return;
  const std::vector<double> v = t.RequireNumbers("offset", 3);
  std::copy(v.begin(), v.end(), out);
}

// A unit vector from an azimuth (degrees from +x towards +y) and an elevation (degrees above the
// horizontal plane), times `magnitude`.
void Direction(double azimuth_deg, double elevation_deg, double magnitude, double out[3]) {
  const double az = azimuth_deg * std::numbers::pi / 180, el = elevation_deg * std::numbers::pi / 180;
  out[0] = magnitude * std::cos(el) * std::cos(az);
  out[1] = magnitude * std::cos(el) * std::sin(az);
  out[2] = magnitude * std::sin(el);
}

// The kinds that last from `at` to `until` (the others end at `at`, a push after its length).
bool HasDuration(const EventAction& a) {
  return std::holds_alternative<TargetRamp>(a) || std::holds_alternative<TargetCircle>(a) ||
         std::holds_alternative<TargetLissajous>(a) || std::holds_alternative<TargetTurn>(a) ||
         std::holds_alternative<BaseMove>(a);
}

EventAction ReadAction(TomlTable& t, const std::string& kind, std::string* default_text) {
  char text[96];
  if (kind == "target") {
    TargetStep s;
    ReadOffset(t, s.offset);
    std::snprintf(text, sizeof text, "target %+.3g %+.3g %+.3g cm", 100 * s.offset[0], 100 * s.offset[1], 100 * s.offset[2]);
    *default_text = text;
    return s;
  }
  if (kind == "ramp") {
    TargetRamp r;
    ReadOffset(t, r.offset);
    *default_text = "target ramp";
    return r;
  }
  if (kind == "circle") {
    TargetCircle c;
    ReadOffset(t, c.offset);
    c.radius = t.RequireNumber("radius", 0);
    c.frequency = t.RequireNumber("frequency", 0);
    double phase_deg = 0;
    t.ReadNumber("phase_deg", &phase_deg);
    c.phase = phase_deg * kDegree;
    *default_text = "target circle";
    return c;
  }
  if (kind == "lissajous") {
    TargetLissajous l;
    ReadOffset(t, l.offset);
    const std::vector<double> a = t.RequireNumbers("amplitude", 3), f = t.RequireNumbers("frequency", 3);
    std::vector<double> p = {0, 0, 0};
    if (t.Find("phase_deg")) p = t.RequireNumbers("phase_deg", 3);
    for (int i = 0; i < 3; ++i) {
      if (f[i] < 0) throw InputError(t.path(), t.Key("frequency"), "must be >= 0");
      l.amplitude[i] = a[i];
      l.frequency[i] = f[i];
      l.phase[i] = p[i] * kDegree;
    }
    *default_text = "target lissajous";
    return l;
  }
  if (kind == "turn") {
    TargetTurn turn;
    double yaw_deg = NAN, rate_deg_s = NAN;
    const bool to = t.ReadNumber("yaw_deg", &yaw_deg, -3600, 3600);
    const bool steady = t.ReadNumber("rate_deg_s", &rate_deg_s, -360, 360);
    if (to == steady) throw InputError(t.path(), t.Key("kind"), "a turn has yaw_deg (turn to it) or rate_deg_s (turn at it), one of them");
    if (to) {
      turn.yaw = yaw_deg * kDegree;
      std::snprintf(text, sizeof text, "target turns to %+.3g deg", yaw_deg);
    } else {
      turn.rate = rate_deg_s * kDegree;
      std::snprintf(text, sizeof text, "target turns %+.3g deg/s", rate_deg_s);
    }
    *default_text = text;
    return turn;
  }
  if (kind == "move-base") {
    BaseMove b;
    b.arm = static_cast<int>(t.RequireInteger("arm", 0, 63));
    t.ReadNumber("slide", &b.slide, -1, 1);
    double turn_deg = 0;
    t.ReadNumber("turn_deg", &turn_deg, -180, 180);
    b.turn = turn_deg * std::numbers::pi / 180;
    *default_text = "arm" + std::to_string(b.arm) + " base moves";
    return b;
  }
  if (kind == "push") {
    Push p;
    const bool named = t.ReadString("body", &p.body);
    int64_t arm;
    if (t.ReadInteger("arm", &arm, 0, 63)) p.arm = static_cast<int>(arm);
    if (named == (p.arm >= 0)) throw InputError(t.path(), t.Key("body"), "a push names a body or an arm (its shin), one of them");
    p.magnitude = t.RequireNumber("force", 0, 1000);
    double azimuth = 0, elevation = 0;
    t.ReadNumber("azimuth_deg", &azimuth);
    t.ReadNumber("elevation_deg", &elevation, -90, 90);
    Direction(azimuth, elevation, p.magnitude, p.force);
    p.length = t.RequireNumber("length", 1e-6);
    std::snprintf(text, sizeof text, "push %s %.3g N", named ? p.body.c_str() : ("arm" + std::to_string(p.arm)).c_str(),
                  p.magnitude);
    *default_text = text;
    return p;
  }
  if (kind == "change-object") {
    ObjectChange c{NAN, NAN};
    t.ReadNumber("mass_kg", &c.mass, 1e-3, 100);
    t.ReadNumber("fingertip_friction", &c.fingertip_friction, 0, 10);
    if (std::isnan(c.mass) && std::isnan(c.fingertip_friction)) {
      throw InputError(t.path(), t.Key("kind"), "change-object changes mass_kg, fingertip_friction or both");
    }
    *default_text = "the object changes";
    return c;
  }
  std::string known;
  for (size_t i = 0; i < std::variant_size_v<EventAction>; ++i) known += (i ? ", " : "") + std::string(kEventKinds[i]);
  throw InputError(t.path(), t.Key("kind"), "unknown event '" + kind + "' (known: " + known + ")");
}

ExperimentEvent ReadEvent(TomlTable& t, const std::string& element, const KnownTimes& times) {
  ExperimentEvent e;
  e.element = element;
  t.ReadString("id", &e.id);
  const std::string kind = t.RequireString("kind");
  std::string default_text;
  e.action = ReadAction(t, kind, &default_text);
  e.text = default_text;
  t.ReadString("text", &e.text);
  e.at = times.Read(t, "at", NAN);
  if (std::isnan(e.at)) throw InputError(t.path(), t.Key("at"), "missing");
  e.until = e.at;
  if (const auto* push = std::get_if<Push>(&e.action)) e.until = e.at + push->length;
  if (HasDuration(e.action)) {
    const bool path = std::holds_alternative<TargetCircle>(e.action) || std::holds_alternative<TargetLissajous>(e.action);
    e.until = times.Read(t, "until", path ? INFINITY : NAN);
    if (std::isnan(e.until)) throw InputError(t.path(), t.Key("until"), "missing: a " + kind + " lasts from at to until");
    if (!(e.until > e.at)) throw InputError(t.path(), t.Key("until"), "must be after at");
  }
  t.RejectUnreadKeys();
  return e;
}

FigureSpec ReadFigure(TomlTable& t, const std::string& element, const KnownTimes& times, double duration,
                      const std::vector<FigureSpec>& before) {
  FigureSpec f;
  f.element = element;
  f.name = t.RequireString("name");
  for (const FigureSpec& g : before) {
    if (g.name == f.name) throw InputError(t.path(), t.Key("name"), "'" + f.name + "' is already a figure (" + g.element + ")");
  }
  const std::string measure = t.RequireString("measure");
  static const std::map<std::string, FigureMeasure> kMeasures = {{"rms", FigureMeasure::kRms},
                                                                 {"max", FigureMeasure::kMax},
                                                                 {"settle", FigureMeasure::kSettle},
                                                                 {"recovery", FigureMeasure::kRecovery},
                                                                 {"worst", FigureMeasure::kWorst}};
  const auto m = kMeasures.find(measure);
  if (m == kMeasures.end()) {
    throw InputError(t.path(), t.Key("measure"), "unknown measure '" + measure + "' (known: rms, max, settle, recovery, worst)");
  }
  f.measure = m->second;
  if (f.measure == FigureMeasure::kWorst) {
    f.of = t.RequireStrings("of");
    if (f.of.empty()) throw InputError(t.path(), t.Key("of"), "names no figure");
    for (const std::string& name : f.of) {
      if (std::none_of(before.begin(), before.end(), [&](const FigureSpec& g) { return g.name == name; })) {
        throw InputError(t.path(), t.Key("of"), "'" + name + "' is not a figure defined before this one");
      }
    }
  } else {
    static const std::map<std::string, FigureError> kErrors = {{"height", FigureError::kHeight},
                                                               {"planar", FigureError::kPlanar},
                                                               {"target", FigureError::kTarget},
                                                               {"tilt", FigureError::kTilt},
                                                               {"yaw", FigureError::kYaw}};
    std::string error = f.measure == FigureMeasure::kSettle ? "height" : "target";
    t.ReadString("error", &error);
    const auto e = kErrors.find(error);
    if (e == kErrors.end()) throw InputError(t.path(), t.Key("error"), "unknown error '" + error + "' (known: height, planar, target, tilt, yaw)");
    f.error = e->second;
    if (f.measure == FigureMeasure::kSettle && f.error != FigureError::kHeight) {
      throw InputError(t.path(), t.Key("error"), "settle measures the height error");
    }
    if ((f.measure == FigureMeasure::kSettle || f.measure == FigureMeasure::kRecovery) &&
        (f.error == FigureError::kTilt || f.error == FigureError::kYaw)) {
      throw InputError(t.path(), t.Key("error"), "a tolerance is a distance: not an angle (tilt, yaw)");
    }
    f.from = times.Read(t, "from", 0);
    // a recovery is searched for until the run's last sample, the other windows end with the run
    f.until = times.Read(t, "until", f.measure == FigureMeasure::kRecovery ? INFINITY : duration);
    if (std::isfinite(f.until) && f.until > duration + kTimeSlack) throw InputError(t.path(), f.element, "its window ends after the run");
    if (!(f.until > f.from)) {
      throw InputError(t.path(), f.element,
                       "its window [" + std::to_string(f.from) + ", " + std::to_string(f.until) + ") s is empty");
    }
    if (f.measure == FigureMeasure::kSettle || f.measure == FigureMeasure::kRecovery) {
      // millimetres to metres by a division, so that 10 mm is the double 0.01
      f.tolerance = t.RequireNumber("tolerance_mm", 0) / 1000;
    }
    if (f.measure == FigureMeasure::kSettle) f.hold = t.RequireNumber("hold_s", 0);
    if (f.measure == FigureMeasure::kRecovery) {
      f.after = times.Read(t, "after", f.from);
    }
  }
  const bool below = t.ReadNumber("below", &f.limit), at_most = !below && t.ReadNumber("at_most", &f.limit);
  if (below && t.Find("at_most")) throw InputError(t.path(), t.Key("at_most"), "a figure has one threshold: below or at_most");
  f.threshold = below ? Threshold::kBelow : at_most ? Threshold::kAtMost : Threshold::kNone;
  t.RejectUnreadKeys();
  return f;
}

// Applies the settings to the file's events, by id.
void ApplySettings(const std::string& path, const std::vector<EventSetting>& settings, toml::table* top) {
  toml::array* events = (*top)["event"].as_array();
  for (const EventSetting& s : settings) {
    bool found = false;
    for (size_t i = 0; events && i < events->size(); ++i) {
      toml::table* e = (*events)[i].as_table();
      if (!e || (*e)["id"].value<std::string>() != s.event) continue;
      // a whole number is written as an integer, which an arm's index must be
      if (s.value == std::round(s.value) && std::abs(s.value) < 1e15) {
        e->insert_or_assign(s.key, static_cast<int64_t>(s.value));
      } else {
        e->insert_or_assign(s.key, s.value);
      }
      found = true;
    }
    if (!found) throw InputError(path, "event '" + s.event + "'", "no event has this id (its " + s.key + " was set from outside the file)");
  }
}

// Calls read(table, "KEY[i]") for each table of the file's array of tables [[KEY]], none when the
// file has no KEY. Throws when KEY is not an array of tables.
template <class Read>
void ForEachTable(TomlTable& top, const char* key, Read&& read) {
  const toml::node* node = top.Find(key);
  if (!node) return;
  const toml::array* array = node->as_array();
  if (!array) throw InputError(top.path(), key, std::string("must be an array of tables [[") + key + "]]");
  for (size_t i = 0; i < array->size(); ++i) {
    const std::string element = std::string(key) + "[" + std::to_string(i) + "]";
    TomlTable t(top.path(), (*array)[i].as_table(), element);
    if (!t.table()) throw InputError(top.path(), element, "must be a table");
    read(t, element);
  }
}

std::string Beside(const std::string& file, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  return (p.is_absolute() ? p : fs::path(file).parent_path() / p).lexically_normal().string();
}

}  // namespace

const char* EventKind(const EventAction& action) { return kEventKinds[action.index()]; }

ExperimentSpec LoadExperimentFile(const std::string& path, const std::vector<EventSetting>& settings) {
  toml::table file = ParseTomlFile(path);
  ApplySettings(path, settings, &file);
  TomlTable top(path, &file);
  ExperimentSpec spec;
  spec.path = path;
  spec.name = top.RequireString("name");
  top.ReadString("description", &spec.description);
  if (top.ReadString("task", &spec.task)) spec.task = Beside(path, spec.task);
  if (top.ReadString("world", &spec.world)) spec.world = Beside(path, spec.world);
  spec.planner_latency = NAN;
  if (top.ReadNumber("planner_latency_ms", &spec.planner_latency, 0, 1000)) spec.planner_latency *= 1e-3;
  if (std::string mode; top.ReadString("mode", &mode)) {
    spec.mode = FromName<AgentMode>(mode);
    if (!spec.mode) throw InputError(path, "mode", "must be lockstep or realtime, not '" + mode + "'");
  }
  spec.duration = top.RequireNumber("duration", 1e-3, kMaxExperimentDuration);
  double after_events = 0;
  top.ReadNumber("duration_after_events", &after_events, 0, kMaxExperimentDuration);

  KnownTimes times;
  ForEachTable(top, "event", [&](TomlTable& t, const std::string& element) {
    spec.events.push_back(ReadEvent(t, element, times));
    times.Add(spec.events.back());
  });
  for (const ExperimentEvent& e : spec.events) {
    if (e.at + after_events > kMaxExperimentDuration) {
      throw InputError(path, e.element + ".at",
                       "at " + std::to_string(e.at) + " s with duration_after_events " + std::to_string(after_events) +
                           " s makes the run longer than its maximum " + std::to_string(kMaxExperimentDuration) + " s");
    }
    spec.duration = std::max(spec.duration, e.at + after_events);
  }
  for (ExperimentEvent& e : spec.events) {
    if (std::isinf(e.until)) e.until = spec.duration;  // a path without an end runs to the run's
    if (e.at >= spec.duration || e.until > spec.duration + kTimeSlack) {
      throw InputError(path, e.element, "lasts from " + std::to_string(e.at) + " to " + std::to_string(e.until) +
                                            " s, outside the run (0 to " + std::to_string(spec.duration) + " s)");
    }
  }
  times.SetEnd(spec.duration);

  ForEachTable(top, "figure", [&](TomlTable& t, const std::string& element) {
    spec.figures.push_back(ReadFigure(t, element, times, spec.duration, spec.figures));
  });
  if (spec.figures.empty()) throw InputError(path, "figure", "missing: an experiment is judged by its [[figure]]s");
  if (std::none_of(spec.figures.begin(), spec.figures.end(), [](const FigureSpec& f) { return f.name == "error_rms_mm"; })) {
    throw InputError(path, "figure", "none is named error_rms_mm (the headline error that sweeps read)");
  }

  ForEachTable(top, "flag", [&](TomlTable& t, const std::string& element) {
    FlagSpec f{element, t.RequireString("name"), t.RequireStrings("met")};
    for (const std::string& name : f.figures) {
      const auto g = std::find_if(spec.figures.begin(), spec.figures.end(), [&](const FigureSpec& x) { return x.name == name; });
      if (g == spec.figures.end()) throw InputError(path, t.Key("met"), "'" + name + "' is not a figure");
      if (g->threshold == Threshold::kNone) throw InputError(path, t.Key("met"), "'" + name + "' has no threshold to meet");
    }
    t.RejectUnreadKeys();
    spec.flags.push_back(std::move(f));
  });
  top.RejectUnreadKeys();
  return spec;
}

}  // namespace dexmpc
