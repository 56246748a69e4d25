#!/usr/bin/python3
"""Tests of tools/report/report.py on a small synthetic log with known contents.

    /usr/bin/python3 -m unittest discover -s tests/report -v
    /usr/bin/python3 tests/report/test_report.py
"""

import html.parser
import json
import math
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import unittest

import numpy as np
from matplotlib.container import BarContainer

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
REPORT = os.path.join(ROOT, "tools", "report", "report.py")
sys.dont_write_bytecode = True  # keep tools/report/ free of __pycache__
sys.path.insert(0, os.path.dirname(REPORT))
import report  # noqa: E402

DT = 0.01
T_END = 3.0
EST_OFFSET_M = (0.003, -0.004, 0.0)   # estimate - truth: |offset| = 5 mm
EST_TILT_DEG = 2.0                    # estimate = truth rotated 2 degrees about x
PHASE_MS = {                          # planner.csv rows: value per iteration
    "rollout": [1.0, 2.0, 3.0, 6.0],
    "derivatives": [10.0, 12.0, 14.0, 16.0],
    "backward": [0.5, 0.5, 0.5, 0.5],
    "forward": [2.0, 4.0, 2.0, 4.0],
}
PHASE_MS["total"] = [sum(v[i] for v in PHASE_MS.values()) for i in range(4)]
N_PLANS = 6
EVENTS = [(0.5, "target z 0.05"), (1.5, "push object, 1 N")]


def quat_mul(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return (w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2)


TARGET_YAW_RATE = 3.0  # rad/s


def wrap_angle(a):
    return math.atan2(math.sin(a), math.cos(a))


def write_log(logdir, estimate=True, events=True, mass=False, radius=False, checks=None):
    """A log in the format of docs/log-format.md with known curves; returns its columns."""
    times = [round(k * DT, 10) for k in range(int(round(T_END / DT)) + 1)]
    header = ["time", "target_x", "target_y", "target_z", "object_x", "object_y", "object_z",
              "object_qw", "object_qx", "object_qy", "object_qz"]
    if estimate:
        header += ["est_object_x", "est_object_y", "est_object_z",
                   "est_object_qw", "est_object_qx", "est_object_qy", "est_object_qz"]
        if mass:
            header += ["est_object_mass"]
        if radius:
            header += ["est_object_radius_change"]
    header += ["plan_object_z", "cost_total", "cost_planar", "cost_tilt", "cost_height",
               "cost_control"]
    header += [f"ctrl_{i}" for i in range(12)]
    header += [f"tip{i}_{a}" for i in range(4) for a in "xyz"]
    header += ["target_yaw", "object_yaw", "est_object_yaw", "plan_object_yaw"]
    header += [f"tip{i}_contact" for i in range(4)]
    header += ["mode"]  # an unknown, non-numeric extra column: must be ignored
    h = math.radians(EST_TILT_DEG) / 2
    tilt = (math.cos(h), math.sin(h), 0.0, 0.0)
    cols = {name: [] for name in header}
    lines = [", ".join(header)]
    for t in times:
        yaw = 0.1 * t
        q = (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))
        row = {
            "time": t, "target_x": 0.0, "target_y": 0.0, "target_z": 0.05 if t >= 0.5 else 0.0,
            "object_x": 0.01 * math.cos(t), "object_y": 0.01 * math.sin(t),
            "object_z": 0.05 * math.sin(t),
            "object_qw": q[0], "object_qx": q[1], "object_qy": q[2], "object_qz": q[3],
            "plan_object_z": 0.05 * math.sin(t) + 0.001,
            "cost_planar": 1.0 + t, "cost_tilt": 0.0 if t < 1 else 1e-4 * t,
            "cost_height": 10.0 * math.exp(-3 * t), "cost_control": 0.01,
        }
        row["cost_total"] = sum(row[k] for k in ("cost_planar", "cost_tilt", "cost_height",
                                                  "cost_control"))
        if estimate:
            qe = quat_mul(q, tilt)
            for a, off in zip("xyz", EST_OFFSET_M):
                row["est_object_" + a] = row["object_" + a] + off
            for a, v in zip(("qw", "qx", "qy", "qz"), qe):
                row["est_object_" + a] = v
            if mass:
                # identified from 1 s on: rising towards the world's 0.3 kg
                row["est_object_mass"] = math.nan if t < 1 else 0.3 - 0.1 * math.exp(-(t - 1))
            if radius:
                # identified from 1.2 s on: 2.5 mm, less a step
                row["est_object_radius_change"] = math.nan if t < 1.2 else 0.0025 - 0.0005 * (t < 2)
        for i in range(12):
            row[f"ctrl_{i}"] = 0.1 * i
        for i in range(4):
            for a in "xyz":
                row[f"tip{i}_{a}"] = 0.01 * i
        # headings as logged, in (-pi, pi]: the target turns 3 rad/s (more than a turn in all)
        row["target_yaw"] = wrap_angle(TARGET_YAW_RATE * t)
        row["object_yaw"] = yaw
        row["est_object_yaw"] = yaw + 0.01
        row["plan_object_yaw"] = math.nan if t < 0.2 else yaw - 0.02
        # finger i touches in [0.5 + 0.5 i, 1.5 + 0.5 i)
        for i in range(4):
            row[f"tip{i}_contact"] = 1.0 if 0.5 + 0.5 * i <= t < 1.5 + 0.5 * i else 0.0
        row["mode"] = "hold"
        fields = []
        for name in header:
            value = row[name]
            fields.append(value if isinstance(value, str) else repr(float(value)))
            cols[name].append(value)
        lines.append(", ".join(fields))
    with open(os.path.join(logdir, "run.csv"), "w") as f:
        f.write("\n".join(lines) + "\n")

    plan_lines = ["update, publish_time, knot, time, object_x, object_y, object_z"]
    plans = []
    for u in range(N_PLANS):
        start = 0.5 * u
        kt = [round(start + 0.1 * k, 10) for k in range(11)]
        kz = [0.05 * math.sin(x) + 0.002 * u for x in kt]
        plans.append((u, kt, kz))
        # knots written in reverse order: the report must order them by knot
        for k in reversed(range(11)):
            plan_lines.append(f"{u}, {start + 0.02!r}, {k}, {kt[k]!r}, 0.0, 0.0, {kz[k]!r}")
    with open(os.path.join(logdir, "plans.csv"), "w") as f:
        f.write("\n".join(plan_lines) + "\n")

    planner_lines = ["update, start_time, rollout_ms, derivatives_ms, backward_ms, forward_ms,"
                     " total_ms, cost, alpha, regularization"]
    for i in range(4):
        planner_lines.append(", ".join(
            [str(i // 2), str(0.5 * (i // 2))] + [repr(PHASE_MS[p][i]) for p in report.PHASES]
            + ["12.5", "1.0", "1e-6"]))
    with open(os.path.join(logdir, "planner.csv"), "w") as f:
        f.write("\n".join(planner_lines) + "\n")

    if events:
        with open(os.path.join(logdir, "events.csv"), "w") as f:
            f.write("time, event\n")
            for t, text in EVENTS:
                f.write(f'{t}, "{text}"\n')
    with open(os.path.join(logdir, "summary.json"), "w") as f:
        summary = {"experiment": "lift-drop", "hold_rms_mm": 2.1, "updates": N_PLANS, "passed": True}
        if mass:
            summary["object_mass_kg"] = 0.3
        if radius:
            summary["object_radius_change_mm"] = 2.5
        if checks is not None:
            summary.update(checks)
        json.dump(summary, f)
    return cols, plans


def png_size(path):
    """(width, height) from the IHDR chunk; fails the test if the file is not a PNG."""
    with open(path, "rb") as f:
        head = f.read(33)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", f"{path}: not a PNG signature"
    length, kind = struct.unpack(">I4s", head[8:16])
    assert kind == b"IHDR" and length == 13, f"{path}: first chunk is not IHDR"
    return struct.unpack(">II", head[16:24])


def run_report(*args):
    env = dict(os.environ, MPLBACKEND="Agg")
    return subprocess.run([sys.executable, REPORT, *args], capture_output=True, text=True,
                          env=env, timeout=300)


class PageParser(html.parser.HTMLParser):
    """Every start tag of report.html as (tag, attributes, classes of the enclosing divs),
    and the text of every table cell by its class."""

    def __init__(self, page):
        super().__init__()
        self.tags, self.cells, self._divs, self._cell = [], [], [], None
        self.feed(page)
        self.close()

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        self.tags.append((tag, attrs, list(self._divs)))
        if tag == "div":
            self._divs.append(attrs.get("class", ""))
        elif tag == "td":
            self._cell = [attrs.get("class", ""), ""]

    def handle_endtag(self, tag):
        if tag == "div":
            self._divs.pop()
        elif tag == "td" and self._cell is not None:
            self.cells.append(tuple(self._cell))
            self._cell = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell[1] += data

    def find(self, tag, **attrs):
        return [t for t in self.tags if t[0] == tag
                and all(t[1].get(k) == v for k, v in attrs.items())]


def read_page(logdir):
    with open(os.path.join(logdir, "report.html"), encoding="utf-8") as f:
        return f.read()


def line_by_gid(fig, gid):
    lines = [ln for ax in fig.axes for ln in ax.get_lines() if ln.get_gid() == gid]
    assert len(lines) == 1, f"expected one line with gid {gid!r}, found {len(lines)}"
    return lines[0]


class LogTestCase(unittest.TestCase):
    estimate = True

    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="dexmpc-report-test-")
        self.addCleanup(shutil.rmtree, self.dir)
        self.cols, self.plans = write_log(self.dir, estimate=self.estimate)


class ReportOutputTest(LogTestCase):
    def test_writes_pngs_of_requested_size_and_index(self):
        for width, height, dpi in ((640, 480, 80), (1001, 333, 72)):
            with self.subTest(width=width, height=height, dpi=dpi):
                result = run_report(self.dir, "--width", str(width), "--height", str(height),
                                    "--dpi", str(dpi))
                self.assertEqual(result.returncode, 0, result.stderr)
                self.assertEqual(result.stderr.strip(), "")
                for name in report.PLOT_FILES:
                    path = os.path.join(self.dir, name)
                    self.assertTrue(os.path.isfile(path), name)
                    self.assertEqual(png_size(path), (width, height), name)
        with open(os.path.join(self.dir, "report.html"), encoding="utf-8") as f:
            page = f.read()
        for name in report.PLOT_FILES:
            self.assertIn(f'<img src="{name}"', page)
        self.assertIn("lift-drop", page)
        self.assertIn("hold_rms_mm", page)
        self.assertIn("2.1", page)
        self.assertIn("push object, 1 N", page)
        self.assertIn("target z 0.05", page)
        self.assertEqual([n for n in os.listdir(self.dir) if n.endswith(".tmp")], [])

    def test_default_size(self):
        result = run_report(self.dir)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(png_size(os.path.join(self.dir, "height.png")), (1200, 700))


class PlotDataTest(LogTestCase):
    def setUp(self):
        super().setUp()
        self.log = report.load_log(self.dir)

    def test_height_plots_the_logged_series_and_every_plan(self):
        fig = report.plot_height(self.log)
        actual = line_by_gid(fig, "actual")
        np.testing.assert_array_equal(actual.get_xdata(), self.cols["time"])
        np.testing.assert_array_equal(actual.get_ydata(), self.cols["object_z"])
        np.testing.assert_allclose(actual.get_ydata(), 0.05 * np.sin(self.cols["time"]))
        np.testing.assert_array_equal(line_by_gid(fig, "target").get_ydata(),
                                      self.cols["target_z"])
        np.testing.assert_array_equal(line_by_gid(fig, "plan_in_force").get_ydata(),
                                      self.cols["plan_object_z"])
        for u, kt, kz in self.plans:
            line = line_by_gid(fig, f"plan:{u}")
            np.testing.assert_array_equal(line.get_xdata(), kt)
            np.testing.assert_array_equal(line.get_ydata(), kz)
        dots = line_by_gid(fig, "publish")  # each plan sampled at its publish_time
        np.testing.assert_allclose(dots.get_xdata(), [kt[0] + 0.02 for _, kt, _ in self.plans])
        np.testing.assert_allclose(dots.get_ydata(),
                                   [np.interp(kt[0] + 0.02, kt, kz) for _, kt, kz in self.plans])
        events = [ln for ax in fig.axes for ln in ax.get_lines() if ln.get_gid() == "event"]
        self.assertEqual(sorted(ln.get_xdata()[0] for ln in events), [t for t, _ in EVENTS])

    def test_xy_is_object_over_target_with_equal_axes(self):
        fig = report.plot_xy(self.log)
        actual = line_by_gid(fig, "actual")
        np.testing.assert_array_equal(actual.get_xdata(), self.cols["object_x"])
        np.testing.assert_array_equal(actual.get_ydata(), self.cols["object_y"])
        np.testing.assert_array_equal(line_by_gid(fig, "target").get_xdata(),
                                      self.cols["target_x"])
        self.assertEqual(fig.axes[0].get_aspect(), 1.0)

    def test_planner_bars_are_phase_means_with_std_and_extremes(self):
        fig = report.plot_planner_time(self.log)
        ax = fig.axes[0]
        bars = [c for c in ax.containers if isinstance(c, BarContainer)]
        self.assertEqual(len(bars), 1)
        self.assertTrue(all(p.get_gid() == "mean" for p in bars[0].patches))
        heights = [p.get_height() for p in bars[0].patches]
        self.assertEqual([t.get_text() for t in ax.get_xticklabels()], list(report.PHASES))
        np.testing.assert_allclose(heights, [np.mean(PHASE_MS[p]) for p in report.PHASES])
        np.testing.assert_allclose(line_by_gid(fig, "min").get_ydata(),
                                   [min(PHASE_MS[p]) for p in report.PHASES])
        np.testing.assert_allclose(line_by_gid(fig, "max").get_ydata(),
                                   [max(PHASE_MS[p]) for p in report.PHASES])
        stats = report.planner_stats(self.log.planner)
        for p in report.PHASES:
            self.assertAlmostEqual(stats[p][1], float(np.std(PHASE_MS[p])))
        # the error bars span mean +- std
        segments = bars[0].errorbar.lines[2][0].get_segments()
        for seg, p in zip(segments, report.PHASES):
            m, s = np.mean(PHASE_MS[p]), np.std(PHASE_MS[p])
            np.testing.assert_allclose(sorted(seg[:, 1]), [m - s, m + s])

    def test_cost_plots_every_term(self):
        fig = report.plot_cost(self.log)
        for name in ("cost_total", "cost_planar", "cost_tilt", "cost_height", "cost_control"):
            line = line_by_gid(fig, name)
            np.testing.assert_array_equal(line.get_xdata(), self.cols["time"])
            np.testing.assert_array_equal(line.get_ydata(), self.cols[name])
        # values from 0 to ~10 with zeros: not linear
        self.assertEqual(fig.axes[0].get_yscale(), "symlog")

    def test_estimation_error_is_the_known_offset(self):
        fig = report.plot_estimation(self.log)
        self.assertIsNotNone(fig)
        position = line_by_gid(fig, "position")
        np.testing.assert_array_equal(position.get_xdata(), self.cols["time"])
        np.testing.assert_allclose(position.get_ydata(), 1000 * math.hypot(*EST_OFFSET_M), atol=1e-9)
        for axis, off in zip("xyz", EST_OFFSET_M):
            np.testing.assert_allclose(line_by_gid(fig, f"position_{axis}").get_ydata(),
                                       1000 * off, atol=1e-9)
        np.testing.assert_allclose(line_by_gid(fig, "orientation").get_ydata(), EST_TILT_DEG,
                                   atol=1e-6)


# A planner.csv of two updates, the first of two iterations, and the sums by hand: update 3
# = rows 1 and 3 (other = 13 - 11 = 2), update 4 = row 2 (total below the phases: other 0).
TIMELINE_CSV = """update, start_time, rollout_ms, derivatives_ms, backward_ms, forward_ms, total_ms
3, 0.2, 1.0, 2.0, 0.5, 1.0, 6.0
4, 0.22, 1.0, 1.0, 1.0, 1.0, 3.5
3, 0.2, 2.0, 3.0, 0.5, 1.0, 7.0
"""
TIMELINE_SUMS = {"update": [3, 4], "start_time": [0.2, 0.22], "iterations": [2, 1],
                 "rollout": [3.0, 1.0], "derivatives": [5.0, 1.0], "backward": [1.0, 1.0],
                 "forward": [2.0, 1.0], "total": [13.0, 3.5], "other": [2.0, 0.0]}


class TimelineTest(LogTestCase):
    def write_planner(self, text):
        with open(os.path.join(self.dir, "planner.csv"), "w") as f:
            f.write(text)

    def test_per_update_sums_are_the_hand_computed_ones(self):
        self.write_planner(TIMELINE_CSV)
        times = report.update_phase_times(report.load_log(self.dir).planner)
        self.assertEqual(set(times), set(TIMELINE_SUMS))
        for key, expected in TIMELINE_SUMS.items():
            np.testing.assert_allclose(times[key], expected, err_msg=key)

    def test_bands_are_stacked_sums_with_the_slowest_update_and_events(self):
        self.write_planner(TIMELINE_CSV)
        fig = report.plot_planner_timeline(report.load_log(self.dir))
        ax = fig.axes[0]
        bands = {c.get_gid(): c for c in ax.collections}
        self.assertEqual(sorted(bands), sorted(f"phase:{b}" for b in report.TIMELINE_BANDS))
        bottom = np.zeros(2)
        for band in report.TIMELINE_BANDS:  # each band's upper edge is the running sum
            top = bottom + TIMELINE_SUMS[band]
            vertices = bands[f"phase:{band}"].get_paths()[0].vertices
            for x, y in zip(TIMELINE_SUMS["start_time"], top):
                self.assertTrue(np.any(np.all(np.isclose(vertices, [x, y]), axis=1)),
                                f"{band}: no vertex at ({x}, {y})")
            bottom = top
        slowest = line_by_gid(fig, "slowest")
        np.testing.assert_allclose(slowest.get_xdata(), [0.2])
        np.testing.assert_allclose(slowest.get_ydata(), [13.0])
        self.assertTrue(any("update 3" in t.get_text() and "13 ms" in t.get_text()
                            for t in ax.texts))
        events = [ln for ln in ax.get_lines() if ln.get_gid() == "event"]
        self.assertEqual(sorted(ln.get_xdata()[0] for ln in events), [t for t, _ in EVENTS])

    def test_png_is_written_and_on_the_page(self):
        result = run_report(self.dir, "--width", "500", "--height", "300")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(png_size(os.path.join(self.dir, "planner_timeline.png")), (500, 300))
        page = PageParser(read_page(self.dir))
        self.assertEqual(len(page.find("img", src="planner_timeline.png")), 1)

    def test_no_iterations(self):
        self.write_planner(TIMELINE_CSV.split("\n")[0] + "\n")
        fig = report.plot_planner_timeline(report.load_log(self.dir))
        self.assertEqual(len(fig.axes[0].collections), 0)
        self.assertTrue(any("no iterations" in t.get_text() for t in fig.axes[0].texts))


class VideoTest(LogTestCase):
    def report_page(self):
        result = run_report(self.dir, "--width", "300", "--height", "200")
        self.assertEqual(result.returncode, 0, result.stderr)
        return read_page(self.dir)

    def touch(self, name, mtime):
        path = os.path.join(self.dir, name)
        open(path, "wb").close()
        os.utime(path, (mtime, mtime))

    def test_video_beside_the_fig4_bars(self):
        self.touch("video.mp4", 1e9)
        self.touch("newer.mp4", 2e9)  # video.mp4 comes first however old
        page = PageParser(self.report_page())
        videos = page.find("video")
        self.assertEqual(len(videos), 1)
        _, attrs, divs = videos[0]
        self.assertEqual(attrs["src"], "video.mp4")
        for flag in ("controls", "muted", "loop"):
            self.assertIn(flag, attrs)
        bars = page.find("img", src="planner_time.png")
        self.assertEqual(len(bars), 1)
        self.assertIn("media", divs)  # the same flex row
        self.assertEqual(divs[:divs.index("media") + 1], bars[0][2][:divs.index("media") + 1])

    def test_newest_other_mp4_without_video_mp4(self):
        self.touch("old run.mp4", 1e9)
        self.touch("new run.mp4", 2e9)
        self.touch("notes.txt", 3e9)
        self.assertEqual(report.find_video(self.dir), "new run.mp4")
        videos = PageParser(self.report_page()).find("video")
        self.assertEqual([v[1]["src"] for v in videos], ["new%20run.mp4"])

    def test_no_video(self):
        os.mkdir(os.path.join(self.dir, "video.mp4"))  # not a file: no video
        self.assertIsNone(report.find_video(self.dir))
        text = self.report_page()
        self.assertEqual(PageParser(text).find("video"), [])
        self.assertNotIn("<video", text)
        self.assertIn("No video was recorded", text)
        self.assertIn("--video LOGDIR/video.mp4", text)
        self.assertEqual(len(PageParser(text).find("img", src="planner_time.png")), 1)


CHECKS = {"checks": {"hold_rms_mm": {"below": 5.0, "met": True},
                     "recovered_after_s": {"at_most": 2, "met": False}},
          "recovered_after_s": 2.5, "passed": False}


class ChecksTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="dexmpc-report-test-")
        self.addCleanup(shutil.rmtree, self.dir)

    def page(self, checks):
        write_log(self.dir, checks=checks)
        result = run_report(self.dir, "--width", "300", "--height", "200")
        self.assertEqual(result.returncode, 0, result.stderr)
        return read_page(self.dir)

    def test_met_and_not_met(self):
        text = self.page(CHECKS)
        cells = PageParser(text).cells
        self.assertEqual([c for c in cells if c[0] == "met"], [("met", "met")])
        self.assertEqual([c for c in cells if c[0] == "notmet"], [("notmet", "NOT met")])
        texts = [c[1] for c in cells]
        row = texts.index("hold_rms_mm")  # figure, value (top level), threshold, result
        self.assertEqual(texts[row:row + 4], ["hold_rms_mm", "2.1", "< 5", "met"])
        row = texts.index("recovered_after_s")
        self.assertEqual(texts[row:row + 4], ["recovered_after_s", "2.5", "\u2264 2", "NOT met"])
        self.assertIn("did NOT pass", text)
        self.assertIn("1 of 2 checks met", text)
        self.assertNotIn('"below"', text)  # not dumped as JSON in the summary table
        self.assertNotIn(">checks<", text)

    def test_passed(self):
        checks = json.loads(json.dumps(CHECKS))
        checks["checks"]["recovered_after_s"]["met"] = True
        checks["passed"] = True
        text = self.page(checks)
        self.assertEqual(sum(1 for c in PageParser(text).cells if c[0] == "met"), 2)
        self.assertNotIn("notmet", [c[0] for c in PageParser(text).cells])
        self.assertIn("The run passed", text)

    def test_no_checks(self):
        text = self.page(None)
        self.assertEqual(PageParser(text).find("table", **{"class": "checks"}), [])
        self.assertNotIn("<h2>Checks</h2>", text)
        self.assertIn("hold_rms_mm", text)

    def test_malformed_checks(self):
        for checks, element in (
                ({"checks": [1, 2]}, "checks"),
                ({"checks": {"hold1_rms_mm": {"met": True}}}, "checks.hold1_rms_mm"),
                ({"checks": {"hold1_rms_mm": {"below": 5}}}, "checks.hold1_rms_mm"),
                ({"checks": {"hold1_rms_mm": {"below": 5, "met": "yes"}}},
                 "checks.hold1_rms_mm.met"),
                ({"checks": {"hold1_rms_mm": {"below": "5", "met": True}}},
                 "checks.hold1_rms_mm.below"),
                ({"checks": {"hold1_rms_mm": 5}}, "checks.hold1_rms_mm"),
                ({"checks": {}, "passed": "yes"}, "passed")):
            with self.subTest(checks=checks):
                write_log(self.dir, checks=checks)
                with self.assertRaises(report.ReportError) as caught:
                    report.load_log(self.dir)
                self.assertIn("summary.json", str(caught.exception))
                self.assertIn(f": {element}: ", str(caught.exception))
        result = run_report(self.dir, "--width", "200", "--height", "100")
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("summary.json: passed:", result.stderr)
        self.assertNotIn("Traceback", result.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.dir, "report.html")))


class YawAndGaitTest(LogTestCase):
    def setUp(self):
        super().setUp()
        self.log = report.load_log(self.dir)

    def test_yaw_is_unwrapped_in_degrees(self):
        fig = report.plot_yaw(self.log)
        t = np.array(self.cols["time"])
        target = line_by_gid(fig, "target")
        np.testing.assert_allclose(target.get_ydata(), np.degrees(TARGET_YAW_RATE * t), atol=1e-9)
        np.testing.assert_allclose(line_by_gid(fig, "actual").get_ydata(), np.degrees(0.1 * t), atol=1e-9)
        np.testing.assert_allclose(line_by_gid(fig, "estimate").get_ydata(), np.degrees(0.1 * t + 0.01),
                                   atol=1e-9)
        plan = line_by_gid(fig, "plan_in_force").get_ydata()
        self.assertTrue(np.isnan(plan[t < 0.2 - 1e-9]).all())
        np.testing.assert_allclose(plan[t >= 0.2], np.degrees(0.1 * t[t >= 0.2] - 0.02), atol=1e-9)

    def test_no_yaw_plot_when_nothing_turns(self):
        self.assertFalse(self.log.run.has("cost_yaw"))
        self.log.run.col("target_yaw")[:] = 0.0  # the column as read, now standing still
        self.assertIsNone(report.plot_yaw(self.log))

    def test_gait_bars_are_the_contact_intervals(self):
        fig = report.plot_gait(self.log)
        for i in range(4):
            bars = [c for c in fig.axes[0].collections if c.get_gid() == f"finger{i}"]
            self.assertEqual(len(bars), 1)
            (path,) = bars[0].get_paths()
            xs = path.vertices[:, 0]
            self.assertAlmostEqual(xs.min(), 0.5 + 0.5 * i, places=9)
            self.assertAlmostEqual(xs.max(), 1.5 + 0.5 * i, places=9)
            ys = path.vertices[:, 1]
            self.assertAlmostEqual(ys.min(), i - 0.35, places=9)


class MassPlotTest(unittest.TestCase):
    def test_identified_mass_is_plotted_against_the_worlds(self):
        directory = tempfile.mkdtemp(prefix="dexmpc-report-test-")
        self.addCleanup(shutil.rmtree, directory)
        cols, _ = write_log(directory, mass=True)
        fig = report.plot_estimation(report.load_log(directory))
        self.assertEqual(len(fig.axes), 3)
        mass = line_by_gid(fig, "mass")
        np.testing.assert_array_equal(mass.get_xdata(), cols["time"])
        np.testing.assert_array_equal(mass.get_ydata(), np.array(cols["est_object_mass"], dtype=float))
        np.testing.assert_array_equal(line_by_gid(fig, "world_mass").get_ydata(), [0.3, 0.3])

    def test_identified_radius_change_is_plotted_in_mm_against_the_worlds(self):
        directory = tempfile.mkdtemp(prefix="dexmpc-report-test-")
        self.addCleanup(shutil.rmtree, directory)
        cols, _ = write_log(directory, mass=True, radius=True)
        fig = report.plot_estimation(report.load_log(directory))
        self.assertEqual(len(fig.axes), 4)
        change = line_by_gid(fig, "radius_change")
        self.assertIs(change.axes, fig.axes[3])
        np.testing.assert_allclose(change.get_ydata(),
                                   1e3 * np.array(cols["est_object_radius_change"], dtype=float))
        np.testing.assert_array_equal(line_by_gid(fig, "world_radius_change").get_ydata(), [2.5, 2.5])
        self.assertIs(line_by_gid(fig, "mass").axes, fig.axes[2])

    def test_no_mass_panel_without_the_column(self):
        directory = tempfile.mkdtemp(prefix="dexmpc-report-test-")
        self.addCleanup(shutil.rmtree, directory)
        write_log(directory)
        self.assertEqual(len(report.plot_estimation(report.load_log(directory)).axes), 2)


class NoEstimateTest(LogTestCase):
    estimate = False

    def test_no_estimation_png_and_index_says_so(self):
        stale = os.path.join(self.dir, "estimation.png")
        with open(stale, "wb") as f:
            f.write(b"stale")
        self.assertIsNone(report.plot_estimation(report.load_log(self.dir)))
        result = run_report(self.dir, "--width", "400", "--height", "300")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertFalse(os.path.exists(stale))
        for name in ("height.png", "xy.png", "planner_time.png", "cost.png"):
            self.assertEqual(png_size(os.path.join(self.dir, name)), (400, 300))
        with open(os.path.join(self.dir, "report.html"), encoding="utf-8") as f:
            page = f.read()
        self.assertNotIn("estimation.png", page)
        self.assertIn("No estimation plot", page)

    def test_events_file_is_optional(self):
        os.unlink(os.path.join(self.dir, "events.csv"))
        result = run_report(self.dir, "--width", "300", "--height", "200")
        self.assertEqual(result.returncode, 0, result.stderr)


class SparseLogTest(LogTestCase):
    def test_no_plans_no_iterations_and_missing_estimates(self):
        for name in ("plans.csv", "planner.csv"):
            path = os.path.join(self.dir, name)
            with open(path) as f:
                header = f.readline()
            with open(path, "w") as f:
                f.write(header)  # header only: no plan was published
        path = os.path.join(self.dir, "run.csv")
        with open(path) as f:
            lines = f.read().strip().split("\n")
        header = [c.strip() for c in lines[0].split(",")]
        rows = [line.split(", ") for line in lines[1:3]]
        for row in rows:  # the estimator has no value yet
            for i, name in enumerate(header):
                if name.startswith("est_"):
                    row[i] = "nan"
        with open(path, "w") as f:
            f.write("\n".join([lines[0]] + [", ".join(r) for r in rows]) + "\n")
        result = run_report(self.dir, "--width", "300", "--height", "200")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(result.stderr, "")
        for name in report.PLOT_FILES:
            self.assertEqual(png_size(os.path.join(self.dir, name)), (300, 200), name)


class MalformedLogTest(LogTestCase):
    def replace_in(self, name, old, new, count=1):
        path = os.path.join(self.dir, name)
        with open(path) as f:
            text = f.read()
        self.assertIn(old, text)
        with open(path, "w") as f:
            f.write(text.replace(old, new, count))

    def assert_fails(self, file_name, *fragments, logdir=None):
        result = run_report(logdir or self.dir, "--width", "200", "--height", "100")
        self.assertNotEqual(result.returncode, 0)
        self.assertIn(file_name, result.stderr)
        for fragment in fragments:
            self.assertIn(fragment, result.stderr)
        self.assertNotIn("Traceback", result.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.dir, "report.html")))
        self.assertFalse(os.path.exists(os.path.join(self.dir, "height.png")))

    def test_non_number_in_run_csv(self):
        # the 3rd data row (line 4): object_z = "abc"
        path = os.path.join(self.dir, "run.csv")
        with open(path) as f:
            lines = f.read().split("\n")
        header = [c.strip() for c in lines[0].split(",")]
        fields = lines[3].split(", ")
        fields[header.index("object_z")] = "abc"
        lines[3] = ", ".join(fields)
        with open(path, "w") as f:
            f.write("\n".join(lines))
        self.assert_fails("run.csv", "line 4", "object_z", "abc")

    def test_number_cut_in_the_last_column(self):
        # a log cut mid-number in a column the plots do not read is refused all the same
        path = os.path.join(self.dir, "run.csv")
        with open(path) as f:
            lines = f.read().rstrip("\n").split("\n")
        header = [c.strip() for c in lines[0].split(",")]
        fields = lines[-1].split(", ")
        fields[-1] = "0.1e"
        lines[-1] = ", ".join(fields)
        with open(path, "w") as f:
            f.write("\n".join(lines) + "\n")
        self.assert_fails("run.csv", f"line {len(lines)}", header[-1], "'0.1e' is not a number")

    def test_missing_required_column(self):
        self.replace_in("run.csv", "object_z,", "objectz,")
        self.assert_fails("run.csv", "object_z")

    def test_ragged_row(self):
        self.replace_in("planner.csv", "12.5, 1.0, 1e-6", "12.5, 1.0")
        self.assert_fails("planner.csv", "line 2")

    def test_missing_file(self):
        os.unlink(os.path.join(self.dir, "plans.csv"))
        self.assert_fails("plans.csv", "missing")

    def test_bad_json(self):
        with open(os.path.join(self.dir, "summary.json"), "w") as f:
            f.write('{"experiment": "lift-drop",')
        self.assert_fails("summary.json", "JSON")

    def test_partial_estimator_columns(self):
        self.replace_in("run.csv", "est_object_qz,", "est_qz,")
        self.assert_fails("run.csv", "est_object_qz")

    def test_empty_run(self):
        with open(os.path.join(self.dir, "run.csv"), "w") as f:
            f.write("time, target_x, target_y, target_z, object_x, object_y, object_z\n")
        self.assert_fails("run.csv", "no data rows")

    def test_missing_directory(self):
        self.assert_fails("no-such-dir", logdir=os.path.join(self.dir, "no-such-dir"))

    def test_bad_size_argument(self):
        result = run_report(self.dir, "--width", "0")
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("--width", result.stderr)
        self.assertNotIn("Traceback", result.stderr)


if __name__ == "__main__":
    unittest.main()
