#!/usr/bin/python3
"""report.html of a short run opened in headless Chromium: every image loads, the video
decodes, the checks table shows; and the same probe names a deleted image, a missing, corrupt
or unplayable video and a hidden table on copies of the run.

    DEXMPC_BINARY=build/release/dexmpc xvfb-run -a /usr/bin/python3 tests/browser/test_report_browser.py
    DEXMPC_BINARY=build/release/dexmpc xvfb-run -a /usr/bin/python3 tests/browser/test_report_browser.py \\
        --screenshot docs/images/report.png          # the screenshot in docs/log-format.md

DEXMPC_CHROMIUM names the browser (default: chromium on PATH, Debian's package). The run
records a video, so it needs an X display (xvfb-run). Chromium is driven over its DevTools
pipe rather than by --dump-dom: --dump-dom waits in virtual time, which runs ahead of the
video decoder, so a bounded wait for a frame would depend on the machine's load. Here every
wait is in real time, bounded (BROWSER_TIMEOUT_S, and the probe's own bound per video).
"""

import base64
import fcntl
import json
import os
import pathlib
import select
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PROBE = os.path.join(ROOT, "tests", "browser", "report_probe.js")
BROWSER_TIMEOUT_S = 60  # any one reply of the browser, and the probe of one page
WINDOW = (1280, 900)    # px, the page's viewport

# Lift for 2 s and judge it by two thresholds it meets: a report with a video, every plot and
# a checks table of two rows.
EXPERIMENT = """\
name = "browser-check"
description = "lift for 2 s"
task = "{task}"
duration = 2.0

[[event]]
kind = "target"
at = 0.0
text = "target up 5 cm"

[[figure]]
name = "error_rms_mm"
measure = "rms"
error = "height"
from = 0.0
below = 100

[[figure]]
name = "tilt_max_deg"
measure = "max"
error = "tilt"
from = 0.0
below = 30
"""


class BrowserError(Exception):
    pass


class Chromium:
    """Headless Chromium driven over its DevTools pipe: JSON commands to its fd 3, replies and
    events from its fd 4, each message ended by a NUL byte. Its profile and stderr are kept in
    `work_dir`. Use as a context manager: the browser is closed (killed if it does not close)
    on exit."""

    def __init__(self, executable, work_dir):
        commands_r, commands_w = os.pipe()
        replies_r, replies_w = os.pipe()
        # the browser's ends moved to 10 and up, so that neither is 3 or 4; bash (not dash: it
        # takes one-digit descriptors) puts them at its fds 3 and 4, closed where they were
        low = (commands_r, replies_w)
        commands_r, replies_w = (fcntl.fcntl(fd, fcntl.F_DUPFD, 10) for fd in low)
        for fd in low:
            os.close(fd)
        place_pipe = f'exec "$@" 3<&{commands_r} 4>&{replies_w} {commands_r}<&- {replies_w}>&-'
        self._stderr_path = os.path.join(work_dir, "chromium-stderr.txt")
        with open(self._stderr_path, "wb") as stderr:
            self._process = subprocess.Popen(
                ["/bin/bash", "-c", place_pipe, "bash",
                 executable, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
                 "--mute-audio", "--remote-debugging-pipe",
                 "--user-data-dir=" + os.path.join(work_dir, "chromium-profile"),
                 "--window-size=%d,%d" % WINDOW, "about:blank"],
                stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=stderr,
                pass_fds=(commands_r, replies_w))
        os.close(commands_r)
        os.close(replies_w)
        self._commands, self._replies = commands_w, replies_r
        self._next_id, self._buffer, self._messages = 0, b"", []

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        try:
            self.send("Browser.close")
        except (BrowserError, OSError):
            pass
        try:
            self._process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self._process.kill()
            self._process.wait()
        os.close(self._commands)
        os.close(self._replies)

    def _failure(self, problem):
        with open(self._stderr_path, errors="replace") as f:
            tail = f.read()[-2000:]
        return BrowserError(f"chromium: {problem}; its stderr ends:\n{tail}")

    def _receive(self, matches, what):
        """The first message (queued or arriving within BROWSER_TIMEOUT_S) that `matches`."""
        deadline = time.monotonic() + BROWSER_TIMEOUT_S
        while True:
            for i, message in enumerate(self._messages):
                if matches(message):
                    return self._messages.pop(i)
            left = deadline - time.monotonic()
            if left <= 0:
                raise self._failure(f"no {what} within {BROWSER_TIMEOUT_S} s")
            if not select.select([self._replies], [], [], left)[0]:
                continue
            chunk = os.read(self._replies, 1 << 20)
            if not chunk:
                raise self._failure(f"closed its DevTools pipe waiting for {what} "
                                    f"(exit status {self._process.poll()})")
            *complete, self._buffer = (self._buffer + chunk).split(b"\0")
            self._messages += [json.loads(m) for m in complete]

    def send(self, method, session=None, **params):
        """Runs a DevTools command (in the page `session`, else in the browser); its result."""
        self._next_id += 1
        command_id = self._next_id
        message = {"id": command_id, "method": method, "params": params}
        if session is not None:
            message["sessionId"] = session
        os.write(self._commands, json.dumps(message).encode() + b"\0")
        reply = self._receive(lambda m: m.get("id") == command_id, f"reply to {method}")
        if "error" in reply:
            raise self._failure(f"{method}: {reply['error'].get('message')}")
        return reply.get("result", {})

    def open(self, url):
        """A new page showing `url` after its load event; its session."""
        target = self.send("Target.createTarget", url="about:blank")["targetId"]
        session = self.send("Target.attachToTarget", targetId=target, flatten=True)["sessionId"]
        self.send("Emulation.setDeviceMetricsOverride", session, width=WINDOW[0],
                  height=WINDOW[1], deviceScaleFactor=1, mobile=False)
        self.send("Page.enable", session)
        self.send("Page.navigate", session, url=url)
        self._receive(lambda m: m.get("method") == "Page.loadEventFired"
                      and m.get("sessionId") == session, f"load event of {url}")
        return session

    def evaluate(self, session, expression):
        """The value of a JavaScript expression in the page, a promise awaited."""
        result = self.send("Runtime.evaluate", session, expression=expression,
                           awaitPromise=True, returnByValue=True)
        if "exceptionDetails" in result:
            details = result["exceptionDetails"]
            raise self._failure("the probe threw: "
                                + details.get("exception", {}).get("description", details.get("text", "")))
        return result["result"].get("value")

    def screenshot(self, session, path, height, scale):
        """The page's top `height` px (the viewport's width), scaled by `scale`, as a PNG at `path`."""
        data = self.send("Page.captureScreenshot", session, format="png", captureBeyondViewport=True,
                         clip={"x": 0, "y": 0, "width": WINDOW[0], "height": height,
                               "scale": scale})["data"]
        with open(path, "wb") as f:
            f.write(base64.b64decode(data))


def chromium_executable():
    name = os.environ.get("DEXMPC_CHROMIUM", "chromium")
    found = shutil.which(name)
    if found is None:
        raise BrowserError(f"no browser '{name}' (apt-get install chromium, or set DEXMPC_CHROMIUM)")
    return found


def make_short_run(log_dir):
    """A 2 s lift with its video and report in log_dir (dexmpc experiment)."""
    binary = os.environ.get("DEXMPC_BINARY", os.path.join(ROOT, "build", "release", "dexmpc"))
    experiment = os.path.join(os.path.dirname(log_dir), "browser-check.toml")
    with open(experiment, "w") as f:
        f.write(EXPERIMENT.format(task=os.path.join(ROOT, "models", "phantom_lift", "task.xml")))
    result = subprocess.run([binary, "experiment", experiment, "--log", log_dir,
                             "--video", os.path.join(log_dir, "video.mp4")],
                            capture_output=True, text=True, timeout=300,
                            env=dict(os.environ, MPLBACKEND="Agg"))
    if result.returncode != 0:
        hint = "" if os.environ.get("DISPLAY") else "; the video needs an X display (xvfb-run -a)"
        raise BrowserError(f"{binary} experiment {experiment} failed (status {result.returncode}"
                           f"{hint}):\n{result.stderr[-3000:]}")


def probe(browser, page_path):
    """What the browser made of the page (report_probe.js) and the page's session."""
    session = browser.open(pathlib.Path(page_path).absolute().as_uri())
    with open(PROBE) as f:
        return browser.evaluate(session, f.read()), session


def broken_elements(verdict):
    """The page's elements that did not load or do not show, each as 'KIND SRC: WHY'."""
    broken = [f"img {i['src']}: not loaded" for i in verdict["images"] if not i["loaded"]]
    for v in verdict["videos"]:
        if v["error"] is not None or v["decoded_frames"] == 0 or v["width"] == 0:
            broken.append(f"video {v['src']}: {v['error'] or 'no frame decoded'} ({v['event']})")
    table = verdict["checks_table"]
    if table is None:
        broken.append("table.checks: missing")
    elif table["rows"] == 0 or table["height"] == 0 or not table["visible"]:
        broken.append(f"table.checks: not shown ({table})")
    return broken


class ReportInBrowserTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work_dir = tempfile.mkdtemp(prefix="dexmpc-browser-test-")
        cls.log_dir = os.path.join(cls.work_dir, "run")
        try:
            make_short_run(cls.log_dir)
            cls.browser = Chromium(chromium_executable(), cls.work_dir)
        except BaseException:
            shutil.rmtree(cls.work_dir)
            raise

    @classmethod
    def tearDownClass(cls):
        cls.browser.__exit__(None, None, None)
        shutil.rmtree(cls.work_dir)

    def copy_of_run(self, name):
        """A copy of the run's directory, to break."""
        copy = os.path.join(self.work_dir, name)
        shutil.copytree(self.log_dir, copy)
        return copy

    def verdict(self, log_dir):
        return probe(self.browser, os.path.join(log_dir, "report.html"))[0]

    def test_every_image_the_video_and_the_checks_table_load(self):
        verdict = self.verdict(self.log_dir)
        self.assertEqual(broken_elements(verdict), [], verdict)
        pngs = sorted(n for n in os.listdir(self.log_dir) if n.endswith(".png"))
        self.assertEqual(sorted(i["src"] for i in verdict["images"]), pngs)
        (video,) = verdict["videos"]
        self.assertEqual(video["src"], "video.mp4")
        self.assertAlmostEqual(video["duration"], 2.0, delta=0.1)
        with open(os.path.join(self.log_dir, "summary.json")) as f:
            checks = json.load(f)["checks"]
        self.assertEqual(verdict["checks_table"]["rows"], len(checks))

    def test_a_deleted_image_is_named(self):
        log_dir = self.copy_of_run("no-height-png")
        os.unlink(os.path.join(log_dir, "height.png"))
        self.assertEqual(broken_elements(self.verdict(log_dir)), ["img height.png: not loaded"])

    def test_a_missing_corrupt_or_unplayable_video_is_named(self):
        for case in ("missing", "cut after its header", "in a codec Chromium does not play"):
            with self.subTest(case=case):
                log_dir = self.copy_of_run("video-" + case.replace(" ", "-"))
                video = os.path.join(log_dir, "video.mp4")
                if case == "missing":
                    os.unlink(video)
                elif case == "cut after its header":
                    # the moov box comes first (faststart): the browser reads the video's size
                    # and length, then fails on its frames
                    with open(video, "r+b") as f:
                        f.truncate(2000)
                else:  # MPEG-4 Part 2 in the same mp4 container
                    subprocess.run(["ffmpeg", "-loglevel", "error", "-y", "-i",
                                    os.path.join(self.log_dir, "video.mp4"), "-c:v", "mpeg4", video],
                                   check=True, timeout=60)
                broken = broken_elements(self.verdict(log_dir))
                self.assertEqual(len(broken), 1, broken)
                self.assertTrue(broken[0].startswith("video video.mp4: MEDIA_ERR_"), broken)

    def test_a_hidden_checks_table_is_named(self):
        log_dir = self.copy_of_run("hidden-checks")
        page = os.path.join(log_dir, "report.html")
        with open(page, encoding="utf-8") as f:
            text = f.read()
        self.assertIn("</style>", text)
        with open(page, "w", encoding="utf-8") as f:
            f.write(text.replace("</style>", "table.checks{display:none}</style>", 1))
        broken = broken_elements(self.verdict(log_dir))
        self.assertEqual(len(broken), 1, broken)
        self.assertTrue(broken[0].startswith("table.checks: not shown"), broken)


def write_screenshot(path, scale=0.75):
    """The short run's report.html from its top to the end of its checks table, as the browser
    test sees it (the video at its middle), `scale` times its size, as a PNG at `path`."""
    work_dir = tempfile.mkdtemp(prefix="dexmpc-browser-shot-")
    try:
        log_dir = os.path.join(work_dir, "run")
        make_short_run(log_dir)
        with Chromium(chromium_executable(), work_dir) as browser:
            verdict, session = probe(browser, os.path.join(log_dir, "report.html"))
            broken = broken_elements(verdict)
            if broken:
                raise BrowserError(f"{log_dir}/report.html: {broken}")
            bottom = browser.evaluate(session, "document.querySelector('table.checks')"
                                      ".getBoundingClientRect().bottom + window.scrollY + 16")
            browser.screenshot(session, path, bottom, scale)
    finally:
        shutil.rmtree(work_dir)


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--screenshot":
        write_screenshot(sys.argv[2])
    else:
        unittest.main()
