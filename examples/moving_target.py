#!/usr/bin/python3
"""The closed loop from Python: lift the object, then move its target on a circle from a callback
and print how closely the object follows.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/moving_target.py [--duration S] [--radius M]

Lockstep on the world model through the simulated robot (as `dexmpc run`), with the arms' hidden
kinematic errors off (--calibration FILE and --hidden-errors default for the calibrated robot).
"""

import argparse
import math
import os

import numpy as np

import dexmpc

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default=os.path.join(ROOT, "models", "phantom_lift", "task.xml"))
    parser.add_argument("--duration", type=float, default=6.0, help="simulated seconds")
    parser.add_argument("--radius", type=float, default=0.02, help="the circle's radius (m)")
    parser.add_argument("--period", type=float, default=4.0, help="seconds per turn")
    parser.add_argument("--start", type=float, default=2.0, help="when the target starts moving (s)")
    parser.add_argument("--hidden-errors", default="none", choices=("none", "default"))
    parser.add_argument("--calibration", default=None)
    parser.add_argument("--log", default=None, help="a log directory to write")
    args = parser.parse_args()

    centre = []
    next_print = [0.0]

    def circle(time, loop):
        if not centre:
            centre.append(loop.target)  # the task's lifted pose
        if time >= args.start:
            omega = 2 * math.pi / args.period
            phase = omega * (time - args.start)
            # the path's velocity too: the planner then meets the target where it will be
            loop.set_target(centre[0] + args.radius * np.array([math.sin(phase), 1 - math.cos(phase), 0]),
                            velocity=args.radius * omega * np.array([math.cos(phase), math.sin(phase), 0]))
        if time >= next_print[0]:
            error = np.linalg.norm(loop.truth["object_pos"][:2] - loop.target[:2])
            print(f"t {time:4.1f} s  target x {loop.target[0]:+.3f} y {loop.target[1]:+.3f} m  "
                  f"planar error {1000 * error:5.1f} mm")
            next_print[0] += 0.5

    result = dexmpc.run_loop(args.task, args.duration, circle, hidden_errors=args.hidden_errors, log=args.log,
                             calibration=args.calibration)
    s = result["samples"]
    moving = s["time"] >= args.start + 1.0  # after the first second of the circle
    error = np.linalg.norm(s["object"][moving, :2] - s["target"][moving, :2], axis=1)
    print(f"{result['plans']} plans; tracking the circle from {args.start + 1:.1f} s: planar error "
          f"{1000 * np.sqrt(np.mean(error ** 2)):.1f} mm RMS, {1000 * error.max():.1f} mm at most")


if __name__ == "__main__":
    main()
