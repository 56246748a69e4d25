#!/usr/bin/python3
"""Turn a dexmpc log directory into PNG plots and an index page.

    /usr/bin/python3 tools/report/report.py LOGDIR [--width PX] [--height PX] [--dpi N]

Reads the files described in docs/log-format.md (run.csv, plans.csv, planner.csv,
optional events.csv, summary.json) and writes into LOGDIR the plots of the table PLOTS
(below: the object's height, its XY path, the planner's time per phase and over the run, the
cost terms, the estimation error) and

    report.html       index page: the run's video (when LOGDIR has one) beside the Fig. 4
                      bars, the timeline, the figures against their thresholds (summary.json
                      "checks"), summary.json as a table, the events, the other plots

The video is LOGDIR/video.mp4, else the newest other *.mp4 in LOGDIR (as written by
--video of dexmpc run/experiment); the page links it by its relative name.

Each plot is a function plot_*(log) -> matplotlib Figure (or None), so that tests can
inspect the plotted series; main() sizes and saves them.  Errors in the log are
reported as "FILE: ELEMENT: PROBLEM" on stderr with exit status 1.

Needs only the standard library, numpy and matplotlib (Debian python3-matplotlib).
"""

import argparse
import csv
import html
import json
import math
import os
import re
import sys
import urllib.parse
import warnings
from typing import Callable, NamedTuple

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

DEFAULT_WIDTH = 1200
DEFAULT_HEIGHT = 700
DEFAULT_DPI = 100

PHASES = ("rollout", "derivatives", "backward", "forward", "total")
# The bands of the timeline, bottom to top: the four phases and the rest of the iteration.
TIMELINE_BANDS = ("rollout", "derivatives", "backward", "forward", "other")
PHASE_COLORS = {"rollout": "tab:blue", "derivatives": "tab:orange", "backward": "tab:green",
                "forward": "tab:purple", "total": "0.35", "other": "0.7"}
VIDEO_FILE = "video.mp4"
# summary.json "checks": FIGURE -> {LIMIT_KEY: number, "met": bool}; the limit's meaning
CHECK_LIMITS = {"below": "<", "at_most": "\u2264"}

# Columns the report cannot do without.  Everything else in the contract is optional
# for the report (but writers should still write it, see docs/log-format.md).
RUN_REQUIRED = ("time", "target_x", "target_y", "target_z", "object_x", "object_y", "object_z")
RUN_QUAT = ("object_qw", "object_qx", "object_qy", "object_qz")
EST_COLUMNS = ("est_object_x", "est_object_y", "est_object_z",
               "est_object_qw", "est_object_qx", "est_object_qy", "est_object_qz")
PLANS_REQUIRED = ("update", "time", "object_z")
PLANNER_REQUIRED = tuple(phase + "_ms" for phase in PHASES)
EVENTS_REQUIRED = ("time", "event")


# a number cut after its exponent's mark, as a log cut mid-write ends
_CUT_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)[eE][+-]?$")

class ReportError(Exception):
    """A problem with the log or the arguments; the message names the file."""


def _error(file, element, problem):
    return ReportError(": ".join(part for part in (str(file), element, problem) if part))


# --------------------------------------------------------------------------- reading


class Table:
    """A CSV file with a header row. Columns are converted to float arrays on demand."""

    def __init__(self, path, columns, rows, line_numbers):
        self.path = path
        self.columns = columns
        self._rows = rows
        self._lines = line_numbers
        self._cache = {}

    def __len__(self):
        return len(self._rows)

    def has(self, name):
        return name in self.columns

    def with_prefix(self, prefix):
        return [c for c in self.columns if c.startswith(prefix)]

    def text(self, name):
        i = self._index(name)
        return [row[i] for row in self._rows]

    def col(self, name):
        """The column as a float array; 'nan'/'inf' are accepted, anything else is an error."""
        if name not in self._cache:
            i = self._index(name)
            values = np.empty(len(self._rows))
            for k, row in enumerate(self._rows):
                cell = row[i]
                try:
                    values[k] = float(cell)
                except ValueError:
                    raise _error(self.path, f"line {self._lines[k]}, column {name}",
                                 f"{cell!r} is not a number") from None
            self._cache[name] = values
        return self._cache[name]

    def check_numbers(self):
        """Every column with a number in it has only numbers, and no cell is a number cut after
        its exponent's mark ("0.1e", "2e-"): either is an error naming the cell."""
        for i, name in enumerate(self.columns):
            numbers, bad = 0, None
            for k, row in enumerate(self._rows):
                try:
                    float(row[i])
                    numbers += 1
                except ValueError:
                    if bad is None or _CUT_NUMBER.match(row[i]):
                        bad = k
                    if _CUT_NUMBER.match(row[i]):
                        break
            if bad is not None and (numbers or _CUT_NUMBER.match(self._rows[bad][i])):
                raise _error(self.path, f"line {self._lines[bad]}, column {name}",
                             f"{self._rows[bad][i]!r} is not a number")

    def require(self, names):
        missing = [n for n in names if n not in self.columns]
        if missing:
            raise _error(self.path, "header",
                         "missing required column(s) " + ", ".join(missing))
        for name in names:
            self.col(name)

    def _index(self, name):
        try:
            return self.columns.index(name)
        except ValueError:
            raise _error(self.path, "header", f"missing column {name}") from None


def read_table(path, required_columns=(), numeric=True, allow_empty=True):
    """Read a CSV file, check its header, and convert the required columns (if numeric)."""
    if not os.path.isfile(path):
        raise _error(path, "", "required file is missing" if not os.path.exists(path)
                     else "not a regular file")
    try:
        with open(path, newline="", encoding="utf-8-sig") as f:
            reader = csv.reader(f, skipinitialspace=True)
            header = None
            rows, lines = [], []
            for fields in reader:
                if not fields or all(not x.strip() for x in fields):
                    continue  # blank line
                fields = [x.strip() for x in fields]
                if header is None:
                    header = fields
                    continue
                rows.append(fields)
                lines.append(reader.line_num)
    except UnicodeDecodeError:
        raise _error(path, "", "not UTF-8 text") from None
    except csv.Error as e:
        raise _error(path, f"line {reader.line_num}", f"CSV syntax error ({e})") from None
    except OSError as e:
        raise _error(path, "", f"cannot read ({e.strerror})") from None
    if header is None:
        raise _error(path, "", "empty file (no header row)")
    if any(not name for name in header):
        raise _error(path, "header", "empty column name")
    duplicates = sorted({n for n in header if header.count(n) > 1})
    if duplicates:
        raise _error(path, "header", "duplicate column(s) " + ", ".join(duplicates))
    for fields, line in zip(rows, lines):
        if len(fields) != len(header):
            raise _error(path, f"line {line}",
                         f"{len(fields)} fields, but the header has {len(header)}")
    if not rows and not allow_empty:
        raise _error(path, "", "no data rows")
    table = Table(path, header, rows, lines)
    missing = [n for n in required_columns if n not in header]
    if missing:
        raise _error(path, "header", "missing required column(s) " + ", ".join(missing))
    if numeric:
        table.require(required_columns)
    return table


def _read_events(path):
    """events.csv: time, event. An event text containing commas should be quoted; if it
    is not, the extra fields are joined back together."""
    if not os.path.isfile(path):
        raise _error(path, "", "required file is missing")
    try:
        with open(path, newline="", encoding="utf-8-sig") as f:
            reader = csv.reader(f, skipinitialspace=True)
            rows = [(reader.line_num, [x.strip() for x in r]) for r in reader
                    if r and any(x.strip() for x in r)]
    except UnicodeDecodeError:
        raise _error(path, "", "not UTF-8 text") from None
    except csv.Error as e:
        raise _error(path, "", f"CSV syntax error ({e})") from None
    except OSError as e:
        raise _error(path, "", f"cannot read ({e.strerror})") from None
    if not rows:
        raise _error(path, "", "empty file (no header row)")
    header = rows[0][1]
    if header[:2] != ["time", "event"]:
        raise _error(path, "header", f"expected 'time, event', found {', '.join(header)!r}")
    events = []
    for line, fields in rows[1:]:
        if len(fields) < 2:
            raise _error(path, f"line {line}", "expected 'time, event'")
        try:
            t = float(fields[0])
        except ValueError:
            raise _error(path, f"line {line}, column time",
                         f"{fields[0]!r} is not a number") from None
        events.append((t, ",".join(fields[1:])))
    return events


def _read_summary(path):
    if not os.path.isfile(path):
        raise _error(path, "", "required file is missing")
    try:
        with open(path, encoding="utf-8-sig") as f:
            summary = json.load(f)
    except UnicodeDecodeError:
        raise _error(path, "", "not UTF-8 text") from None
    except json.JSONDecodeError as e:
        raise _error(path, f"line {e.lineno}, column {e.colno}",
                     f"invalid JSON ({e.msg})") from None
    except OSError as e:
        raise _error(path, "", f"cannot read ({e.strerror})") from None
    if not isinstance(summary, dict):
        raise _error(path, "", f"expected a JSON object, found {type(summary).__name__}")
    return summary


class Log:
    """The parsed log directory."""

    def __init__(self, logdir, run, plans, planner, events, summary):
        self.logdir = logdir
        self.run = run
        self.plans = plans
        self.planner = planner
        self.events = events  # list of (time, text), possibly empty
        self.has_events_file = events is not None
        if events is None:
            self.events = []
        self.summary = summary

    @property
    def has_estimate(self):
        return all(self.run.has(c) for c in EST_COLUMNS)


def load_log(logdir):
    """Parse and validate everything the plots need, so errors come before any output."""
    if not os.path.exists(logdir):
        raise _error(logdir, "", "no such log directory")
    if not os.path.isdir(logdir):
        raise _error(logdir, "", "not a directory")
    join = lambda name: os.path.join(logdir, name)  # noqa: E731
    run = read_table(join("run.csv"), RUN_REQUIRED, allow_empty=False)
    present = [c for c in EST_COLUMNS if run.has(c)]
    if present:
        missing = [c for c in EST_COLUMNS if not run.has(c)]
        if missing:
            raise _error(run.path, "header", "estimator columns are all-or-none; missing "
                         + ", ".join(missing))
        run.require(EST_COLUMNS + RUN_QUAT)
    # a column of numbers with a cell that is none (a log cut mid-number: "0.1e") is an error
    # naming it, wherever it is; a column of text stays text
    run.check_numbers()
    plans = read_table(join("plans.csv"), PLANS_REQUIRED)
    plans.check_numbers()
    planner = read_table(join("planner.csv"), PLANNER_REQUIRED)
    planner.check_numbers()
    events = _read_events(join("events.csv")) if os.path.exists(join("events.csv")) else None
    summary_path = join("summary.json")
    summary = _read_summary(summary_path)
    summary_checks(summary, summary_path)  # a malformed "checks" fails before any output
    return Log(logdir, run, plans, planner, events, summary)


def find_video(logdir):
    """The file name (relative to logdir) of the run's video, or None: video.mp4 when it is
    a regular file, else the most recently modified other regular *.mp4 file (not hidden)."""
    try:
        names = os.listdir(logdir)
    except OSError:
        return None
    if VIDEO_FILE in names and os.path.isfile(os.path.join(logdir, VIDEO_FILE)):
        return VIDEO_FILE
    candidates = []
    for name in names:
        path = os.path.join(logdir, name)
        if name.lower().endswith(".mp4") and not name.startswith(".") and os.path.isfile(path):
            try:
                candidates.append((os.path.getmtime(path), name))
            except OSError:
                continue
    return max(candidates)[1] if candidates else None


def _is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def summary_checks(summary, path="summary.json"):
    """summary["checks"] as [(figure, limit_key, limit, met)] in the file's order; [] when the
    summary has no "checks" (older logs).  A malformed entry is a ReportError naming it."""
    if "checks" not in summary:
        return []
    checks = summary["checks"]
    if not isinstance(checks, dict):
        raise _error(path, "checks", f"expected a JSON object, found {_json_type(checks)}")
    limits = " or ".join(f'"{k}"' for k in CHECK_LIMITS)
    result = []
    for figure, entry in checks.items():
        element = f"checks.{figure}"
        if not isinstance(entry, dict):
            raise _error(path, element, f"expected a JSON object with {limits} and \"met\", "
                         f"found {_json_type(entry)}")
        keys = [k for k in CHECK_LIMITS if k in entry]
        if len(keys) != 1:
            raise _error(path, element, f"expected one limit, {limits}, found "
                         + (", ".join(f'"{k}"' for k in keys) if keys else "none"))
        limit = entry[keys[0]]
        if not _is_number(limit):
            raise _error(path, f"{element}.{keys[0]}",
                         f"expected a number, found {_json_type(limit)}")
        if "met" not in entry:
            raise _error(path, element, 'missing "met"')
        if not isinstance(entry["met"], bool):
            raise _error(path, f"{element}.met",
                         f"expected true or false, found {_json_type(entry['met'])}")
        result.append((figure, keys[0], limit, entry["met"]))
    if "passed" in summary and not isinstance(summary["passed"], bool):
        raise _error(path, "passed",
                     f"expected true or false, found {_json_type(summary['passed'])}")
    return result


def _json_type(value):
    """The JSON name of a parsed value's type, for error messages."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, (int, float)):
        return "a number"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, list):
        return "an array"
    return "an object"


# --------------------------------------------------------------------------- analysis


def plan_segments(plans):
    """[(update, knot_times, knot_z, publish_time or None)], one per published plan."""
    if len(plans) == 0:
        return []
    update = plans.col("update")
    t = plans.col("time")
    z = plans.col("object_z")
    order_key = plans.col("knot") if plans.has("knot") else t
    publish = plans.col("publish_time") if plans.has("publish_time") else None
    order = np.lexsort((order_key, update))  # by update, then by knot within it
    starts = np.flatnonzero(np.r_[True, np.diff(update[order]) != 0])
    segments = []
    for idx in np.split(order, starts[1:]):
        segments.append((update[idx[0]], t[idx], z[idx],
                         None if publish is None else publish[idx[0]]))
    return segments


def planner_stats(planner):
    """{phase: (mean, std, min, max, count)} over the iterations (population std)."""
    stats = {}
    for phase in PHASES:
        v = planner.col(phase + "_ms")
        v = v[np.isfinite(v)]
        if v.size:
            stats[phase] = (float(v.mean()), float(v.std()), float(v.min()), float(v.max()),
                            int(v.size))
        else:
            stats[phase] = (math.nan, math.nan, math.nan, math.nan, 0)
    return stats


def update_phase_times(planner):
    """Per planner update, in the order of the update index: {"update", "start_time",
    "iterations", "rollout", "derivatives", "backward", "forward", "total", "other"} as
    arrays.  Each phase (ms) is the sum over the update's iterations (non-finite values count
    as 0); "other" is total minus the four phases, clipped at 0; "start_time" is the earliest
    of its rows.  Without an "update" column every iteration is its own update; without
    "start_time" that entry is None."""
    n = len(planner)
    if planner.has("update"):
        updates, inverse = np.unique(planner.col("update"), return_inverse=True)
    else:
        updates, inverse = np.arange(float(n)), np.arange(n)
    sums = {}
    for phase in PHASES:
        v = planner.col(phase + "_ms")
        sums[phase] = np.bincount(inverse, weights=np.where(np.isfinite(v), v, 0.0),
                                  minlength=updates.size)[:updates.size]
    times = {"update": updates,
             "iterations": np.bincount(inverse, minlength=updates.size)[:updates.size]}
    if planner.has("start_time"):
        start = np.full(updates.size, np.inf)
        np.minimum.at(start, inverse, planner.col("start_time"))
        times["start_time"] = start
    else:
        times["start_time"] = None
    times.update(sums)
    phases = sum(sums[p] for p in TIMELINE_BANDS[:-1])
    times["other"] = np.clip(sums["total"] - phases, 0.0, None)
    return times


def _unit_quaternions(table, prefix):
    q = np.column_stack([table.col(prefix + s) for s in ("qw", "qx", "qy", "qz")])
    norm = np.linalg.norm(q, axis=1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(norm > 0, q / norm, np.nan)


def estimation_errors(run):
    """(time, position error vector in mm (n x 3), |position error| in mm,
    orientation error in degrees), truth vs estimate."""
    t = run.col("time")
    true_p = np.column_stack([run.col("object_" + a) for a in "xyz"])
    est_p = np.column_stack([run.col("est_object_" + a) for a in "xyz"])
    dp = (est_p - true_p) * 1000.0
    q_true = _unit_quaternions(run, "object_")
    q_est = _unit_quaternions(run, "est_object_")
    # Rotation angle of q_true^-1 q_est: w = <q_true, q_est>, |v| = |w1 v2 - w2 v1 - v1 x v2|.
    w = np.sum(q_true * q_est, axis=1)
    v = (q_true[:, :1] * q_est[:, 1:] - q_est[:, :1] * q_true[:, 1:]
         - np.cross(q_true[:, 1:], q_est[:, 1:]))
    angle = np.degrees(2.0 * np.arctan2(np.linalg.norm(v, axis=1), np.abs(w)))
    return t, dp, np.linalg.norm(dp, axis=1), angle


# --------------------------------------------------------------------------- plots


def _figure(nrows=1, sharex=False):
    fig = Figure(figsize=(DEFAULT_WIDTH / DEFAULT_DPI, DEFAULT_HEIGHT / DEFAULT_DPI),
                 dpi=DEFAULT_DPI, layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(nrows, 1, sharex=sharex, squeeze=False)[:, 0]
    return fig, axes


def _mark_events(ax, events, label=True):
    for k, (t, text) in enumerate(events):
        ax.axvline(t, color="0.45", linestyle=":", linewidth=1.0, zorder=1, gid="event",
                   label="events" if k == 0 else None)
        if label:
            ax.annotate(text, xy=(t, 1.0), xycoords=("data", "axes fraction"),
                        xytext=(2, -2), textcoords="offset points", rotation=90,
                        va="top", ha="left", fontsize=7, color="0.3")


def _legend(ax, **kwargs):
    """Legend outside the axes, to the right: never hides data, and avoids loc="best",
    whose search over every vertex is slow for long runs."""
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, fontsize=8,
              **kwargs)


def _no_data(ax, text):
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", color="0.4")


def _title(log, what):
    name = log.summary.get("experiment")
    return f"{name}: {what}" if isinstance(name, str) and name else what


def plot_height(log):
    """Actual (truth) and target object height, every published plan over its horizon,
    the plan in force (plan_object_z) if logged, and the events."""
    run = log.run
    fig, (ax,) = _figure()
    t = run.col("time")
    segments = plan_segments(log.plans)
    dots_t, dots_z = [], []
    for k, (u, kt, kz, publish) in enumerate(segments):
        ax.plot(kt, kz, color="tab:blue", linewidth=0.6, alpha=0.55, zorder=2,
                gid=f"plan:{u:g}", label=f"published plans ({len(segments)})" if k == 0 else None)
        if publish is not None and kt.size and kt[0] <= publish <= kt[-1]:
            dots_t.append(publish)
            dots_z.append(np.interp(publish, kt, kz))
    if dots_t:  # where each plan was published, i.e. where it took over
        ax.plot(dots_t, dots_z, linestyle="none", marker=".", markersize=3, color="tab:blue",
                zorder=2, gid="publish", label="plan published")
    if run.has("plan_object_z"):
        ax.plot(t, run.col("plan_object_z"), color="tab:orange", linewidth=0.9,
                linestyle="--", zorder=3, gid="plan_in_force", label="plan in force")
    _against_target(ax, log, t, run.col("target_z"), run.col("object_z"), "object height z (m)",
                    "planned vs actual object height", drawstyle="steps-post")
    return fig


def _against_target(ax, log, t, target, actual, ylabel, what, **target_style):
    """Draws the target and the actual (truth) series over the plans, the events, the labels."""
    ax.plot(t, target, color="tab:green", linewidth=1.2, zorder=3, gid="target", label="target",
            **target_style)
    ax.plot(t, actual, color="black", linewidth=1.6, zorder=4, gid="actual",
            label="actual (truth)")
    _mark_events(ax, log.events)
    ax.set_xlabel("time (s)")
    ax.set_ylabel(ylabel)
    ax.set_title(_title(log, what))
    ax.grid(True, alpha=0.3)
    _legend(ax)


def plot_xy(log):
    """XY path of the object over the target path, equal axes."""
    run = log.run
    fig, (ax,) = _figure()
    tx, ty = run.col("target_x"), run.col("target_y")
    ox, oy = run.col("object_x"), run.col("object_y")
    constant_target = np.nanmax(np.abs(np.diff(tx)), initial=0) == 0 and \
        np.nanmax(np.abs(np.diff(ty)), initial=0) == 0
    ax.plot(tx, ty, color="tab:green", linewidth=2.0, alpha=0.7, gid="target", label="target",
            marker="x" if constant_target else None, markersize=10)
    ax.plot(ox, oy, color="black", linewidth=1.2, gid="actual", label="object (truth)")
    if run.has("est_object_x") and run.has("est_object_y"):
        ax.plot(run.col("est_object_x"), run.col("est_object_y"), color="tab:red",
                linewidth=0.8, linestyle="--", alpha=0.8, gid="estimate", label="object (estimate)")
    ax.plot(ox[:1], oy[:1], linestyle="none", marker="o", color="black", gid="start",
            label="start")
    ax.plot(ox[-1:], oy[-1:], linestyle="none", marker="s", color="black", gid="end",
            label="end")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(_title(log, "object path in the horizontal plane"))
    ax.grid(True, alpha=0.3)
    _legend(ax)
    return fig


def plot_planner_time(log):
    """Per phase of an iLQG iteration: mean (bar) with one standard deviation, min/max marks."""
    fig, (ax,) = _figure()
    stats = planner_stats(log.planner)
    x = np.arange(len(PHASES))
    means = [stats[p][0] for p in PHASES]
    stds = [stats[p][1] for p in PHASES]
    colors = [PHASE_COLORS[p] for p in PHASES]
    # A phase without finite samples gets an empty bar (matplotlib fails on all-NaN yerr).
    ax.bar(x, np.nan_to_num(means), yerr=np.nan_to_num(stds), capsize=6, color=colors, alpha=0.85, gid="mean",
           label="mean ± 1 std", error_kw={"gid": "std"})
    ax.plot(x, [stats[p][2] for p in PHASES], linestyle="none", marker="v", color="black",
            gid="min", label="min")
    ax.plot(x, [stats[p][3] for p in PHASES], linestyle="none", marker="^", color="black",
            gid="max", label="max")
    ax.set_xticks(x, PHASES)
    ax.set_ylabel("wall-clock time per iteration (ms)")
    n = len(log.planner)
    if n == 0:
        _no_data(ax, "planner.csv has no iterations")
    else:
        text = f"{n} iterations"
        if log.planner.has("update"):
            updates = np.unique(log.planner.col("update")).size
            text += f" in {updates} updates ({n / updates:.2g} per update)"
        ax.text(0.01, 0.98, text, transform=ax.transAxes, va="top", fontsize=8)
    ax.set_title(_title(log, "planner time per phase"))
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    return fig


def plot_planner_timeline(log):
    """Wall-clock time of every planner update, stacked by phase (summed over the update's
    iterations; "other" is the rest of total), over the simulated time the update started
    from; the slowest update is marked, and the events."""
    fig, (ax,) = _figure()
    times = update_phase_times(log.planner)
    n = times["update"].size
    if len(log.planner) == 0:
        _no_data(ax, "planner.csv has no iterations")
    elif times["start_time"] is None:
        _no_data(ax, "planner.csv has no start_time column")
    else:
        x = times["start_time"]
        bands = [times[b] for b in TIMELINE_BANDS]
        polys = ax.stackplot(x, bands, colors=[PHASE_COLORS[b] for b in TIMELINE_BANDS],
                             labels=TIMELINE_BANDS, alpha=0.85, linewidth=0)
        for poly, band in zip(polys, TIMELINE_BANDS):
            poly.set_gid(f"phase:{band}")
        top = sum(bands)  # = max(total, sum of the phases)
        k = int(np.nanargmax(top)) if np.isfinite(top).any() else 0
        ax.plot([x[k]], [top[k]], linestyle="none", marker="v", markersize=8, color="tab:red",
                zorder=5, gid="slowest", label="slowest update")
        right = x[k] > np.nanmean(ax.get_xlim())  # label towards the middle: never clipped
        ax.annotate(f"{top[k]:.3g} ms at {x[k]:.3f} s", xy=(x[k], top[k]),
                    xytext=(-7 if right else 7, 3), textcoords="offset points",
                    ha="right" if right else "left", fontsize=8, color="tab:red", zorder=5)
        ax.set_ylim(0, max(top[k], 1e-9) * 1.3)  # room for the mark's and the events' labels
        # outside the axes, under the legend: never over the data or the events' labels
        ax.text(1.01, 0.0, f"{n} updates\n{len(log.planner)} iterations\n"
                f"median update {float(np.nanmedian(top)):.3g} ms\n"
                f"slowest: update {times['update'][k]:g}\nat {x[k]:.3f} s, {top[k]:.3g} ms",
                transform=ax.transAxes, va="bottom", ha="left", fontsize=8, gid="info")
        _mark_events(ax, log.events)
        handles, labels = ax.get_legend_handles_labels()
        rank = {band: -k for k, band in enumerate(TIMELINE_BANDS)}  # bands top first, as stacked
        order = sorted(range(len(labels)), key=lambda i: (rank.get(labels[i], 1), i))
        _legend(ax, handles=[handles[i] for i in order], labels=[labels[i] for i in order])
    ax.set_xlabel("simulated time the update started from (s)")
    ax.set_ylabel("wall-clock time per update (ms)")
    ax.set_title(_title(log, "planner time per update, by phase"))
    ax.grid(True, alpha=0.3)
    return fig


def _cost_scale(arrays):
    """('log'|'symlog'|'linear', kwargs): log scale when all values are positive and span
    more than two decades; symlog when zeros occur too; linear otherwise."""
    values = np.concatenate([a[np.isfinite(a)] for a in arrays]) if arrays else np.array([])
    if values.size == 0 or values.min() < 0:
        return "linear", {}
    positive = values[values > 0]
    if positive.size == 0 or positive.max() / positive.min() < 100:
        return "linear", {}
    if values.min() > 0:
        return "log", {}
    return "symlog", {"linthresh": max(positive.min(), positive.max() * 1e-9)}


def plot_cost(log):
    """cost_total and every cost_<term> over time."""
    run = log.run
    fig, (ax,) = _figure()
    t = run.col("time")
    names = run.with_prefix("cost_")
    terms = [n for n in names if n != "cost_total"]
    arrays = []
    for name in terms:
        y = run.col(name)
        arrays.append(y)
        ax.plot(t, y, linewidth=1.0, gid=name, label=name[len("cost_"):])
    if "cost_total" in names:
        y = run.col("cost_total")
        arrays.append(y)
        ax.plot(t, y, color="black", linewidth=1.8, gid="cost_total", label="total")
    if not names:
        _no_data(ax, "run.csv has no cost_* columns")
    scale, kwargs = _cost_scale(arrays)
    ax.set_yscale(scale, **kwargs)
    _mark_events(ax, log.events, label=False)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("cost" + ("" if scale == "linear" else f" ({scale} scale)"))
    ax.set_title(_title(log, "cost terms"))
    ax.grid(True, alpha=0.3)
    if names:
        _legend(ax)
    return fig


def plot_estimation(log):
    """Position error (mm) and orientation error (degrees) of the estimate; None when the
    run used the true state (no est_object_* columns)."""
    if not log.has_estimate:
        return None
    t, dp, dist, angle = estimation_errors(log.run)
    mass = log.run.col("est_object_mass") if log.run.has("est_object_mass") else None
    with_mass = mass is not None and np.isfinite(mass).any()
    radius = (log.run.col("est_object_radius_change") if log.run.has("est_object_radius_change")
              else None)
    with_radius = radius is not None and np.isfinite(radius).any()
    fig, panels = _figure(2 + int(with_mass) + int(with_radius), sharex=True)
    ax_p, ax_q = panels[0], panels[1]
    ax_m = panels[2] if with_mass else None
    ax_r = panels[-1] if with_radius else None
    for k, axis in enumerate("xyz"):
        ax_p.plot(t, dp[:, k], linewidth=0.7, alpha=0.7, gid=f"position_{axis}",
                  label=f"{axis} error")
    ax_p.plot(t, dist, color="black", linewidth=1.4, gid="position", label="|position error|")
    ax_p.set_ylabel("position error (mm)")
    ax_q.plot(t, angle, color="tab:red", linewidth=1.4, gid="orientation",
              label="orientation error")
    ax_q.set_ylabel("orientation error (deg)")
    axes = [ax_p, ax_q]
    if with_mass:
        # the held object's mass as the estimator identified it, and the world's
        ax_m.plot(t, mass, color="tab:purple", linewidth=1.4, gid="mass", label="identified mass")
        world_mass = log.summary.get("object_mass_kg") if isinstance(log.summary, dict) else None
        if isinstance(world_mass, (int, float)):
            ax_m.axhline(world_mass, color="black", linestyle="--", linewidth=1, gid="world_mass",
                         label="world's mass")
        ax_m.set_ylabel("held object mass (kg)")
        axes.append(ax_m)
    if with_radius:
        # the held object's radius change from the planning model's, identified and the world's
        ax_r.plot(t, 1e3 * radius, color="tab:green", linewidth=1.4, gid="radius_change",
                  label="identified radius change")
        world_change = (log.summary.get("object_radius_change_mm")
                        if isinstance(log.summary, dict) else None)
        if isinstance(world_change, (int, float)):
            ax_r.axhline(world_change, color="black", linestyle="--", linewidth=1,
                         gid="world_radius_change", label="world's")
        ax_r.set_ylabel("radius change (mm)")
        axes.append(ax_r)
    axes[-1].set_xlabel("time (s)")
    for ax in axes:
        _mark_events(ax, log.events, label=ax is ax_p)
        ax.grid(True, alpha=0.3)
        _legend(ax)
    ax_p.set_title(_title(log, "estimation error (estimate - truth)"))
    return fig


def _unwrapped_degrees(values):
    """Headings in radians (-pi to pi) as a continuous angle in degrees (NaN kept)."""
    out = np.full(values.shape, np.nan)
    finite = np.isfinite(values)
    out[finite] = np.degrees(np.unwrap(values[finite]))
    return out


def _turns(run):
    """True when the run is about yaw: a yaw cost term, or a target whose yaw changes."""
    if not (run.has("target_yaw") and run.has("object_yaw")):
        return False
    target = run.col("target_yaw")
    return run.has("cost_yaw") or bool(np.nanmax(target) - np.nanmin(target) > 1e-9)


def plot_yaw(log):
    """The object's yaw, actual (truth), estimated and planned (the plan in force), against the
    target's, unwrapped, in degrees (like the paper's Fig. 5 for the height); None when the run
    is not about yaw."""
    run = log.run
    if not _turns(run):
        return None
    fig, (ax,) = _figure()
    t = run.col("time")
    if run.has("plan_object_yaw"):
        ax.plot(t, _unwrapped_degrees(run.col("plan_object_yaw")), color="tab:orange",
                linewidth=0.9, linestyle="--", zorder=3, gid="plan_in_force", label="plan in force")
    if run.has("est_object_yaw"):
        ax.plot(t, _unwrapped_degrees(run.col("est_object_yaw")), color="tab:red", linewidth=0.8,
                alpha=0.8, zorder=3, gid="estimate", label="estimate")
    _against_target(ax, log, t, _unwrapped_degrees(run.col("target_yaw")),
                    _unwrapped_degrees(run.col("object_yaw")), "object yaw (deg)",
                    "planned vs actual object yaw")
    return fig


def contact_intervals(t, touching):
    """The [start, end) times over which a 0/1 series is 1, each ending at the next sample."""
    intervals, start = [], None
    for k, value in enumerate(touching):
        on = bool(np.isfinite(value) and value > 0.5)
        if on and start is None:
            start = t[k]
        if not on and start is not None:
            intervals.append((start, t[k]))
            start = None
    if start is not None:
        intervals.append((start, t[-1]))
    return intervals


def plot_gait(log):
    """Which finger touches the object when (tip{i}_contact): a bar per finger over the times it
    touches; None when the log has no contact columns with values."""
    run = log.run
    fingers = []
    while run.has(f"tip{len(fingers)}_contact"):
        fingers.append(run.col(f"tip{len(fingers)}_contact"))
    if not fingers or not any(np.isfinite(f).any() for f in fingers):
        return None
    t = run.col("time")
    fig, (ax,) = _figure()
    for i, touching in enumerate(fingers):
        spans = [(start, end - start) for start, end in contact_intervals(t, touching)]
        bars = ax.broken_barh(spans, (i - 0.35, 0.7), facecolors="tab:blue")
        bars.set_gid(f"finger{i}")
    _mark_events(ax, log.events)
    ax.set_yticks(range(len(fingers)))
    ax.set_ylabel("finger")
    ax.set_ylim(-0.6, len(fingers) - 0.4)
    ax.set_xlabel("time (s)")
    ax.set_title(_title(log, "gait: fingertips touching the object"))
    ax.grid(True, axis="x", alpha=0.3)
    return fig


class Plot(NamedTuple):
    """A plot: its file, the function that draws it (a Figure, or None when the log has nothing
    for it), its place on the page (beside the video, under it, or among the plots at the end),
    its heading and caption."""
    file: str
    draw: Callable
    place: str  # "beside video", "under video" or "end"
    heading: str
    caption: str = ""
    absent: str = ""  # said on the page when the plot is not drawn ("": nothing)


# The plots, in the order they are drawn and, within each place, shown.
PLOTS = (
    Plot("height.png", plot_height, "end", "Planned vs actual object height",
         "Black: actual height (truth); green: target; thin blue: every published "
         "plan over its horizon, dots where it was published; dashed orange: the "
         "plan in force; dotted verticals: events."),
    Plot("yaw.png", plot_yaw, "end", "Planned vs actual object yaw",
         "Black: actual yaw (truth); green: target; red: estimate; dashed orange: the plan in "
         "force; unwrapped; dotted verticals: events.",
         absent="No yaw plot: the run is not about yaw (no yaw term, a target that does not "
                "turn)."),
    Plot("gait.png", plot_gait, "end", "Gait",
         "A bar where a fingertip touches the object (the world's contacts).",
         absent="No gait diagram: run.csv has no tip contact columns."),
    Plot("xy.png", plot_xy, "end", "Object path in the horizontal plane"),
    Plot("planner_time.png", plot_planner_time, "beside video",
         "Planner time per iteration phase (Fig. 4)",
         "Bars: mean with one standard deviation; triangles: min and max."),
    Plot("planner_timeline.png", plot_planner_timeline, "under video",
         "Planner time per update over the run",
         "Each update's wall-clock time, stacked by phase and summed over "
         "its iterations (other: the rest of the iterations' total), at the "
         "simulated time the update started from; red triangle: the slowest "
         "update; dotted verticals: events."),
    Plot("cost.png", plot_cost, "end", "Cost terms"),
    Plot("estimation.png", plot_estimation, "end", "Estimation error",
         absent="No estimation plot: run.csv has no est_object_* columns "
                "(the run used the true state)."),
)
PLOT_FILES = tuple(plot.file for plot in PLOTS)


# --------------------------------------------------------------------------- output


def _replace_atomically(path, write):
    tmp = os.path.join(os.path.dirname(path), f".{os.path.basename(path)}.{os.getpid()}.tmp")
    try:
        write(tmp)
        os.replace(tmp, path)
    except OSError as e:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise _error(path, "", f"cannot write ({e.strerror or e})") from None


def save_figure(fig, path, width, height, dpi):
    """Save at exactly width x height pixels (Agg truncates figsize*dpi, hence the +0.5)."""
    fig.set_size_inches((width + 0.5) / dpi, (height + 0.5) / dpi)
    with matplotlib.rc_context({"savefig.bbox": "standard"}), \
            warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        _replace_atomically(path, lambda tmp: fig.savefig(tmp, format="png", dpi=dpi))
    for message in sorted({str(w.message).split(".")[0] for w in caught}):
        print(f"report.py: warning: {path}: {message} "
              f"({width}x{height} px at {dpi} dpi)", file=sys.stderr)


def _format_value(value):
    if isinstance(value, bool) or value is None:
        return json.dumps(value)
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, (int, str)):
        return str(value)
    return json.dumps(value, sort_keys=True)


def _image_html(name, heading, caption, level="h2"):
    """A plot as a linked image under its heading, with its caption (empty: none)."""
    e = html.escape
    src = e(urllib.parse.quote(name))
    out = [f"<{level}>{e(heading)}</{level}>",
           f'<p><a href="{src}"><img src="{src}" alt="{e(heading)}"></a></p>']
    if caption:
        out.append(f"<p>{e(caption)}</p>")
    return out


def _plots_html(place, written):
    """The plots of a place on the page: each drawn one as an image, an absent one as its
    heading and why it is absent (when the table says)."""
    out = []
    for plot in PLOTS:
        if plot.place != place:
            continue
        if plot.file in written:
            out += _image_html(plot.file, plot.heading, plot.caption)
        elif plot.absent:
            out += [f"<h2>{html.escape(plot.heading)}</h2>", f"<p>{html.escape(plot.absent)}</p>"]
    return out


def _video_html(video):
    """The run's video (a file name relative to the page), or how to record one."""
    if video is None:
        return ["<h2>Video</h2>",
                '<p class="novideo">No video was recorded for this run. To get one, give '
                "<code>dexmpc experiment</code> or <code>dexmpc run</code> the option "
                "<code>--video FILE.mp4</code>, e.g. <code>--video LOGDIR/video.mp4</code> "
                "(under <code>xvfb-run -a</code> on a headless machine), and rerun the "
                "report: it shows <code>video.mp4</code> (else the newest <code>*.mp4</code>) "
                "of the log directory here.</p>"]
    e = html.escape
    src = e(urllib.parse.quote(video))
    return ["<h2>Video</h2>",
            f'<video controls muted loop preload="metadata" src="{src}">'
            f'Your browser cannot play the video: <a href="{src}">{e(video)}</a>.</video>',
            f'<p><a href="{src}">{e(video)}</a>: the world as simulated, with the plan\'s trace '
            "(yellow: the object's planned path; blue: the fingertips').</p>"]


def _format_limit(limit):
    return f"{limit:g}" if isinstance(limit, float) else str(limit)


def _checks_html(log):
    """The figures against their thresholds (summary.json "checks"); [] without them."""
    if "checks" not in log.summary:
        return []
    e = html.escape
    checks = summary_checks(log.summary)
    met = sum(1 for *_, ok in checks if ok)
    passed = log.summary.get("passed")
    if passed is True:
        verdict = '<p class="passed"><strong>The run passed</strong>'
    elif passed is False:
        verdict = '<p class="failed"><strong>The run did NOT pass</strong>'
    else:
        verdict = "<p>summary.json does not say whether the run passed"
    out = ["<h2>Checks</h2>", f"{verdict}: {met} of {len(checks)} checks met.</p>"]
    if checks:
        out.append('<table class="checks"><tr><th>figure</th><th>value</th><th>threshold</th>'
                   "<th>result</th></tr>")
        for figure, kind, limit, ok in checks:
            value = _format_value(log.summary[figure]) if figure in log.summary else "missing"
            result = '<td class="met">met</td>' if ok else '<td class="notmet">NOT met</td>'
            out.append(f'<tr><td>{e(figure)}</td><td class="num">{e(value)}</td>'
                       f'<td class="num">{e(CHECK_LIMITS[kind])} {e(_format_limit(limit))}</td>'
                       f"{result}</tr>")
        out.append("</table>")
    return out


def write_html(log, written, path, video=None):
    """The index page; `written` is the list of PNG file names that were produced and
    `video` the video's file name relative to the page (None: no video)."""
    e = html.escape
    title = log.summary.get("experiment")
    title = f"dexmpc report: {title}" if isinstance(title, str) and title else "dexmpc report"
    out = ["<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
           f"<title>{e(title)}</title>",
           "<style>body{font-family:sans-serif;margin:2em;max-width:1300px}"
           "img,video{max-width:100%;border:1px solid #ccc}video{width:100%;background:#000}"
           ".media{display:flex;flex-wrap:wrap;gap:1em;align-items:flex-start}"
           ".media>div{flex:1 1 480px;min-width:0}"
           "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 8px;"
           "text-align:left}td.num{text-align:right;font-family:monospace}"
           "td.met{background:#c6efce;color:#006100}"
           "td.notmet{background:#ffc7ce;color:#9c0006;font-weight:bold}"
           "p.failed{color:#9c0006}</style>",
           "</head><body>", f"<h1>{e(title)}</h1>",
           f"<p>Log directory: <code>{e(os.path.abspath(log.logdir))}</code>; "
           f"{len(log.run)} logged ticks, {len(plan_segments(log.plans))} published plans, "
           f"{len(log.planner)} planner iterations.</p>"]

    # The run: its video beside the paper's Fig. 4 bars (wrapping on narrow screens), then
    # the time of every update, so that a slow moment can be found in the video.
    out.append('<div class="media"><div class="video">')
    out += _video_html(video)
    out.append('</div><div class="fig4">')
    out += _plots_html("beside video", written)
    out.append("</div></div>")
    out += _plots_html("under video", written)
    if len(log.planner):
        out.append("<h3>Planner time (ms per iteration)</h3>")
        out.append("<table><tr><th>phase</th><th>mean</th><th>std</th><th>min</th>"
                   "<th>max</th><th>n</th></tr>")
        for phase, (mean, std, lo, hi, n) in planner_stats(log.planner).items():
            out.append(f"<tr><td>{phase}</td>" + "".join(
                f'<td class="num">{v:.3f}</td>' for v in (mean, std, lo, hi))
                + f'<td class="num">{n}</td></tr>')
        out.append("</table>")

    out += _checks_html(log)

    out.append("<h2>Summary</h2>")
    rows = [(k, v) for k, v in log.summary.items() if k != "checks"]  # checks: above
    if rows:
        out.append("<table><tr><th>metric</th><th>value</th></tr>")
        for key, value in rows:
            out.append(f'<tr><td>{e(str(key))}</td><td class="num">{e(_format_value(value))}'
                       "</td></tr>")
        out.append("</table>")
    else:
        out.append("<p>summary.json is empty.</p>" if not log.summary
                   else "<p>summary.json has no metrics besides the checks.</p>")

    out.append("<h2>Events</h2>")
    if log.events:
        out.append("<table><tr><th>time (s)</th><th>event</th></tr>")
        for t, text in log.events:
            out.append(f'<tr><td class="num">{t:.3f}</td><td>{e(text)}</td></tr>')
        out.append("</table>")
    else:
        out.append("<p>No events" + ("" if log.has_events_file else " (no events.csv)")
                   + ".</p>")

    out += _plots_html("end", written)

    if log.has_estimate:
        _, _, dist, angle = estimation_errors(log.run)
        def stats(a):  # (RMS, max) over the ticks that have an estimate
            a = a[np.isfinite(a)]
            return (float(np.sqrt(np.mean(a ** 2))), float(a.max())) if a.size else (math.nan,) * 2
        out.append("<h3>Estimation error</h3><table><tr><th></th><th>RMS</th><th>max</th></tr>")
        for what, a in (("position (mm)", dist), ("orientation (deg)", angle)):
            out.append(f"<tr><td>{what}</td>" + "".join(
                f'<td class="num">{v:.3f}</td>' for v in stats(a)) + "</tr>")
        out.append("</table>")
    out.append("</body></html>\n")

    def write(tmp):
        with open(tmp, "w", encoding="utf-8") as f:
            f.write("\n".join(out))
    _replace_atomically(path, write)


def generate(logdir, width=DEFAULT_WIDTH, height=DEFAULT_HEIGHT, dpi=DEFAULT_DPI, debug=False):
    """Write all plots and report.html into logdir; returns the paths written."""
    log = load_log(logdir)
    written, paths = [], []
    for plot in PLOTS:
        name = plot.file
        path = os.path.join(logdir, name)
        try:
            fig = plot.draw(log)
        except ReportError:
            raise
        except Exception as e:  # a bug or an unforeseen log: one line, not a traceback
            if debug:
                raise
            raise _error(path, "", f"cannot plot ({type(e).__name__}: {e}); "
                         "rerun with --debug for the traceback") from None
        if fig is None:
            if os.path.exists(path):  # a stale plot from an earlier report
                os.unlink(path)
            continue
        save_figure(fig, path, width, height, dpi)
        written.append(name)
        paths.append(path)
    html_path = os.path.join(logdir, "report.html")
    write_html(log, written, html_path, find_video(logdir))
    paths.append(html_path)
    return paths


def _positive_int(limit):
    def parse(text):
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
        if not 1 <= value <= limit:
            raise argparse.ArgumentTypeError(f"{value} is not in 1..{limit}")
        return value
    return parse


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="report.py", description="Write plots and report.html for a dexmpc log directory.")
    parser.add_argument("logdir", help="log directory (run.csv, plans.csv, planner.csv, ...)")
    parser.add_argument("--width", type=_positive_int(20000), default=DEFAULT_WIDTH,
                        help=f"PNG width in pixels (default {DEFAULT_WIDTH})")
    parser.add_argument("--height", type=_positive_int(20000), default=DEFAULT_HEIGHT,
                        help=f"PNG height in pixels (default {DEFAULT_HEIGHT})")
    parser.add_argument("--dpi", type=_positive_int(1200), default=DEFAULT_DPI,
                        help=f"resolution, i.e. the scale of text and lines (default {DEFAULT_DPI})")
    parser.add_argument("--debug", action="store_true",
                        help="show the Python traceback of an unexpected failure")
    args = parser.parse_args(argv)
    matplotlib.rcdefaults()  # ignore any matplotlibrc: the output must not depend on it
    try:
        for path in generate(args.logdir, args.width, args.height, args.dpi, args.debug):
            print(path)
    except ReportError as e:
        print(f"report.py: error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
