/// \file
/// An experiment as a file (docs/experiment-format.md): the task and world it runs, its length and
/// planner latency, a timeline of events (target steps, ramps and paths, base moves, pushes, a
/// change of the held object) and the figures that judge the run, with their windows and
/// thresholds. The built-in experiments are such files (models/phantom_lift/experiments/).
///
/// LoadExperimentFile reads and checks everything a file can be checked for alone: unknown kinds
/// and keys, times outside the run, windows that are empty, figures that name no figure. What needs
/// the world (a body to push, an arm's base) is checked when the run starts (ExperimentTimeline).
/// Every error is InputError(file, element, problem), the element a dotted TOML path
/// ("event[2].force", "figure[0].until").
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "dexmpc/agent/agent.h"

namespace dexmpc {

/// Targets are offsets (m) from the task's own target (the lifted pose of the lift task).
struct TargetStep {  // jumps to the offset at `at`
  double offset[3] = {0, 0, 0};
};
struct TargetRamp {  // moves from wherever the target is at `at` to the offset at `until`
  double offset[3] = {0, 0, 0};
};
/// A horizontal circle starting at the offset: offset + radius * (cos(w t + p) - cos p,
/// sin(w t + p) - sin p, 0) with w = 2 pi frequency, t from `at`.
struct TargetCircle {
  double offset[3] = {0, 0, 0};
  double radius = 0, frequency = 0, phase = 0;  ///< m, Hz, rad
};
/// A Lissajous path starting at the offset: per axis i, amplitude_i * (sin(w_i t + p_i) - sin p_i).
struct TargetLissajous {
  double offset[3] = {0, 0, 0};
  double amplitude[3] = {0, 0, 0}, frequency[3] = {0, 0, 0}, phase[3] = {0, 0, 0};
};
/// The target turns about the vertical: its yaw (rad, from the task's target orientation) moves
/// linearly from where it is at `at` to `yaw` at `until`, or turns at `rate` (rad/s) from `at` to
/// `until`; one of the two is set, the other NaN.
struct TargetTurn {
  double yaw = NAN;
  double rate = NAN;
};
/// Arm `arm`'s base slides `slide` m along the circle about the vertical axis through the world's
/// origin (counter-clockwise positive) and turns `turn` rad about its own vertical, linearly from
/// `at` to `until`.
struct BaseMove {
  int arm = 0;
  double slide = 0, turn = 0;
};
/// A constant force (N, world frame) on a world body from `at` for `length` seconds; the body is
/// named, or is an arm's shin (`arm` >= 0).
struct Push {
  std::string body;
  int arm = -1;
  double force[3] = {0, 0, 0};
  double magnitude = 0, length = 0;
};
/// The world's held object changes at `at` (a test of margin: the planner's model does not). NaN
/// keeps a value.
struct ObjectChange {
  double mass = NAN;                ///< kg
  double fingertip_friction = NAN;
};

using EventAction =
    std::variant<TargetStep, TargetRamp, TargetCircle, TargetLissajous, TargetTurn, BaseMove, Push, ObjectChange>;

/// An action's kind, as a file spells it ("target", "push", ...).
const char* EventKind(const EventAction& action);

struct ExperimentEvent {
  std::string element;  ///< "event[i]", for errors
  std::string id;       ///< optional: figures' windows and settings refer to it
  std::string text;     ///< written to the log's events when the event starts ("": none)
  double at = 0;        ///< s
  double until = 0;     ///< s: when it ends (a step, a change: `at`; a push: at + length)
  EventAction action;
};

/// What a figure measures from the run's samples (world truth), in the summary's units: distances
/// in mm, the tilt and the yaw in degrees, times in seconds.
enum class FigureMeasure {
  kRms,       ///< root mean square of the error over [from, until)
  kMax,       ///< its largest magnitude there
  kSettle,    ///< the first time from `from` after which the height error stays below the tolerance
              ///< for `hold` seconds
  kRecovery,  ///< seconds from `after` until the error stays below the tolerance, searched over
              ///< [from, until): 0 when it never left, null when it never came back
  kWorst,     ///< the largest of other figures (`of`)
};
/// kTarget: the 3D distance to the target; kYaw: the object's yaw from the target's (metrics.h)
enum class FigureError { kHeight, kPlanar, kTarget, kTilt, kYaw };
enum class Threshold { kNone, kBelow, kAtMost };

struct FigureSpec {
  std::string element;  ///< "figure[i]"
  std::string name;     ///< the summary's key
  FigureMeasure measure = FigureMeasure::kRms;
  FigureError error = FigureError::kHeight;
  double from = 0, until = 0, after = 0;  ///< s
  double tolerance = 0;                   ///< m
  double hold = 0;                        ///< s
  std::vector<std::string> of;            ///< kWorst: earlier figures
  Threshold threshold = Threshold::kNone;
  double limit = 0;  ///< in the figure's unit
};

/// A boolean of the summary: every figure it names meets its threshold.
struct FlagSpec {
  std::string element, name;
  std::vector<std::string> figures;
};

struct ExperimentSpec {
  std::string path;  ///< the file
  std::string name, description;
  std::string task, world;   ///< absolute paths, or "" for the command's defaults
  double planner_latency = NAN;  ///< s; NaN: the command's
  std::optional<AgentMode> mode;  ///< none: the command's
  double duration = 0;       ///< s, with every event's start at least `duration_after_events` before it
  std::vector<ExperimentEvent> events;
  std::vector<FigureSpec> figures;
  std::vector<FlagSpec> flags;
};

/// The longest run an experiment file may ask for, events included (s): every time in a file
/// (duration, at, until) lies within it.
inline constexpr double kMaxExperimentDuration = 3600;

/// A value of an event set from outside the file (the command line, a sweep): event `event`'s key
/// `key` (as the file spells it) becomes `value`, before the file is checked.
struct EventSetting {
  std::string event, key;
  double value = 0;
};

ExperimentSpec LoadExperimentFile(const std::string& path, const std::vector<EventSetting>& settings = {});

}  // namespace dexmpc

