#!/usr/bin/env bash
# The main job: installs what it needs, builds, calibrates the arms' kinematics (an exploration
# run on the world with its seeded hidden errors, fitted: out/calibration.toml) and runs the
# lifting demo on the calibrated model (the paper's lift-drop experiment, in lockstep, on the
# world model through the simulated Phantoms, their PD controllers and the simulated motion
# capture), writing its log, plots, report and video to out/lift-drop/. Extra arguments go to
# `dexmpc experiment` (e.g. --latency 0.04).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build/release -j "$(nproc)" --target dexmpc_cli
mkdir -p out
build/release/dexmpc calibrate kinematics --out out/calibration.toml
xvfb-run -a -s "-screen 0 1280x1024x24" \
  build/release/dexmpc experiment lift-drop --calibration out/calibration.toml \
  --log out/lift-drop --video out/lift-drop/video.mp4 "$@"
echo "open out/lift-drop/report.html"
