"""The distributed system's figures table (scripts/distributed_figures.sh): lift-drop in one
process against the processes on a perfect and a bad network, the drivers' loops, the restarts.

    python3 tools/report/distributed_table.py OUT_DIR SEEDS
"""
import json
import os
import sys


def load(path):
    try:
        with open(os.path.join(path, "summary.json")) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def held(s):
    return bool(s and s.get("never_dropped") and (s.get("error_rms_mm") or 1e9) < 10)


def column(out, prefix, seeds):
    runs = [load(os.path.join(out, f"{prefix}-{s}")) for s in range(1, seeds + 1)]
    errors = [r["error_rms_mm"] for r in runs if r and r.get("error_rms_mm") is not None]
    ok = sum(held(r) for r in runs)
    if not errors:
        return "no runs", runs
    return f"{sum(errors) / len(errors):.2f} mm (worst {max(errors):.2f}), {ok} of {seeds}", runs


def drivers(runs):
    rates, p99, worst = [], [], 0.0
    for r in runs:
        for name, p in ((r or {}).get("processes") or {}).items():
            if name.startswith("robotd") and p:
                rates.append(p["loop"]["rate_hz"])
                p99.append(p["loop"]["period_p99_ms"])
                worst = max(worst, p["loop"]["period_max_ms"])
    if not rates:
        return "-"
    return f"{min(rates):.0f}-{max(rates):.0f} Hz, p99 {min(p99):.2f}-{max(p99):.2f} ms, max {worst:.1f} ms"


def main():
    out, seeds = sys.argv[1], int(sys.argv[2])
    inproc, _ = column(out, "inprocess", seeds)
    launch, launch_runs = column(out, "launch", seeds)
    faulty, faulty_runs = column(out, "faulty", seeds)
    print("| lift-drop, real time | in one process | processes, perfect network | processes, 10 % loss + 5 ms jitter |")
    print("|---|---|---|---|")
    print(f"| error_rms_mm (mean, worst), held | {inproc} | {launch} | {faulty} |")
    print(f"| drivers' loops | | {drivers(launch_runs)} | {drivers(faulty_runs)} |")
    for at in (6, 4):
        runs = [load(os.path.join(out, f"kill{at}-{s}")) for s in range(1, seeds + 1)]
        damped = [r["control_killed"]["damped_within_ms"] for r in runs
                  if r and r.get("control_killed") and r["control_killed"].get("damped_within_ms") is not None]
        lifted = sum(held(r) for r in runs)
        finite = all(r and r["processes"]["world"]["state_finite"] for r in runs)
        print(f"\ncontrol killed at {at} s: damped within {max(damped) if damped else float('nan'):.1f} ms (worst of "
              f"{len(damped)}), world finite: {finite}; the restarted run met lift-drop's figures in {lifted} of {seeds}")


if __name__ == "__main__":
    main()
