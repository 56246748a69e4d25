#!/usr/bin/python3
"""Plan the lift task from its initial state and plot the plan: the object's planned height and
the arms' planned controls over the horizon.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/plan_and_plot.py [--iterations N] [--out plan.png]
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import dexmpc  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default=os.path.join(ROOT, "models", "phantom_lift", "task.xml"))
    parser.add_argument("--iterations", type=int, default=10)
    parser.add_argument("--out", default="out/plan.png")
    args = parser.parse_args()

    task = dexmpc.Task(args.task)
    planner = dexmpc.Planner(task, threads=2)
    planner.set_state(task.initial_state())
    for i, report in enumerate(planner.iterate(args.iterations)):
        print(f"iteration {i}: cost {report['cost']:.4f} (alpha {report['alpha']:.3g}, {report['total_ms']:.1f} ms)")

    z = planner.states[:, task.qpos_index("object") + 2]
    fig, (height, controls) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    height.plot(planner.times, 100 * z, "o-")
    height.set_ylabel("planned object height (cm)")
    height.set_title(f"{os.path.basename(args.task)}: the plan after {args.iterations} iterations")
    controls.step(planner.times[:-1], planner.controls, where="post")
    controls.set_ylabel("planned controls (motor units)")
    controls.set_xlabel("time (s)")
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    fig.savefig(args.out, dpi=100)
    print(f"object from {100 * z[0]:.2f} to {100 * z[-1]:.2f} cm over {planner.horizon} knots; plot in {args.out}")


if __name__ == "__main__":
    main()
