"""Planning and the closed loops release the GIL: another Python thread runs meanwhile."""

import threading
import time

import dexmpc
from conftest import LIFT_TASK


def runs_beside(run):
    """Whether this thread kept running while `run` ran in another thread: holding the GIL, `run`
    would stop it for most of its run (the longest pause a quarter of the run or more)."""
    span = {}

    def target():
        span["start"] = time.perf_counter()
        run()
        span["end"] = time.perf_counter()

    thread = threading.Thread(target=target)
    stamps = []
    thread.start()
    while thread.is_alive():
        stamps.append(time.perf_counter())
    thread.join()
    stamps = [t for t in stamps if span["start"] <= t <= span["end"]] + [span["end"]]
    longest_pause = max(b - a for a, b in zip([span["start"]] + stamps, stamps))
    return longest_pause < 0.25 * (span["end"] - span["start"])


def test_iterate_releases_the_gil():
    task = dexmpc.Task(LIFT_TASK)
    planner = dexmpc.Planner(task, threads=1)
    planner.set_state(task.initial_state())
    assert runs_beside(lambda: planner.iterate(40))


def test_a_loop_without_callback_releases_the_gil():
    assert runs_beside(lambda: dexmpc.run_loop(LIFT_TASK, 1.0, hidden_errors="none"))
