#!/usr/bin/python3
"""Plot a gathered dexmpc sweep: success and error against each drawn parameter.

    /usr/bin/python3 tools/report/sweep_plots.py SWEEPDIR

Reads SWEEPDIR/sweep.csv (written by `dexmpc sweep`, docs/sweep.md) and writes
SWEEPDIR/sweep.png: one panel per parameter that varies, with every run's error_rms_mm
against the parameter (green: passed, red: failed; runs that crashed, timed out or did not
run are red crosses at the top) and the success rate in four bins over the drawn range
(grey steps, right axis). Errors are reported as "FILE: ELEMENT: PROBLEM" with exit status 1.
"""

import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")

from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

FIXED_COLUMNS = ("run", "seed", "status", "passed")
BINS = 4


def read_table(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{path}: rows: the sweep has no runs")
    for column in FIXED_COLUMNS:
        if column not in rows[0]:
            raise ValueError(f"{path}: header: no column '{column}'")
    return rows


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def drawn_parameters(rows, draws_header):
    """The parameters whose drawn values differ between runs."""
    varied = []
    for name in draws_header:
        values = {rows[i][name] for i in range(len(rows))}
        if len(values) > 1:
            varied.append(name)
    return varied


def binned_success(xs, passed, lo, hi):
    edges = [lo + (hi - lo) * b / BINS for b in range(BINS + 1)]
    rates = []
    for b in range(BINS):
        inside = [p for x, p in zip(xs, passed)
                  if edges[b] <= x and (x < edges[b + 1] or (b == BINS - 1 and x <= hi))]
        rates.append(sum(inside) / len(inside) if inside else math.nan)
    return edges, rates


def plot_sweep(rows, parameters):
    columns = 3
    panels = max(1, len(parameters))
    lines = (panels + columns - 1) // columns
    fig = Figure(figsize=(4.2 * columns, 3.2 * lines), dpi=100)
    FigureCanvasAgg(fig)
    errors = [number(r.get("error_rms_mm", "")) for r in rows]
    finite = [e for e in errors if math.isfinite(e)]
    top = max(finite) * 1.15 if finite else 1.0
    passed = [r["status"] == "passed" for r in rows]
    finished = [r["status"] in ("passed", "failed") for r in rows]
    for k, name in enumerate(parameters):
        ax = fig.add_subplot(lines, columns, k + 1)
        xs = [number(r[name]) for r in rows]
        for x, e, p, f in zip(xs, errors, passed, finished):
            if not f:
                ax.plot([x], [top], "x", color="tab:red")
            elif math.isfinite(e):
                ax.plot([x], [e], "o", ms=3, color="tab:green" if p else "tab:red")
        ax.set_xlabel(name)
        ax.set_ylabel("error_rms_mm")
        ax.set_ylim(0, top * 1.05)
        lo, hi = min(xs), max(xs)
        edges, rates = binned_success(xs, passed, lo, hi)
        rate_axis = ax.twinx()
        rate_axis.stairs([0 if math.isnan(r) else r for r in rates], edges, color="0.5", linewidth=1.5)
        rate_axis.set_ylim(0, 1.05)
        rate_axis.set_ylabel("success rate")
    total = sum(passed)
    fig.suptitle(f"{total} of {len(rows)} runs passed")
    fig.tight_layout()
    return fig


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    directory = argv[1]
    path = os.path.join(directory, "sweep.csv")
    try:
        rows = read_table(path)
        with open(os.path.join(directory, "draws.csv"), newline="") as f:
            draws_header = next(csv.reader(f))[2:]
        for name in draws_header:
            if name not in rows[0]:
                raise ValueError(f"{path}: header: no column '{name}' (drawn in draws.csv)")
        fig = plot_sweep(rows, drawn_parameters(rows, draws_header))
        fig.savefig(os.path.join(directory, "sweep.png"))
    except (OSError, ValueError, StopIteration) as e:
        print(f"sweep_plots: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
