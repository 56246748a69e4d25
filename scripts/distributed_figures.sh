#!/usr/bin/env bash
# The figures of docs/distributed.md's "Real time" (run by hand, on a quiet host: it runs in real
# time): lift-drop on seeds 1..N, in one process (real time, one planner thread; the held mass
# identified, as the hub does) against `dexmpc launch` on a perfect and on a bad network
# (configs/faulty_network.toml), and the restart test killed at 6 s and at 4 s; then one table.
#   scripts/distributed_figures.sh [SEEDS] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
seeds=${1:-5}
out=${2:-out/distributed-figures}
dexmpc=build/release/dexmpc
common=(--hidden-errors none --no-report)
mkdir -p "$out"
for s in $(seq 1 "$seeds"); do
  timeout 120 $dexmpc experiment lift-drop --mode realtime --threads 1 --seed "$s" \
    --log "$out/inprocess-$s" "${common[@]}" > /dev/null 2>&1 || true
  timeout 120 $dexmpc launch lift-drop --seed "$s" --log "$out/launch-$s" "${common[@]}" > /dev/null 2>&1 || true
  timeout 120 $dexmpc launch lift-drop --seed "$s" --config configs/faulty_network.toml --log "$out/faulty-$s" \
    "${common[@]}" > /dev/null 2>&1 || true
  for at in 6 4; do
    timeout 200 $dexmpc launch lift-drop --seed "$s" --config configs/faulty_network.toml --kill-control-at $at \
      --restart-control-after 1 --log "$out/kill$at-$s" "${common[@]}" > /dev/null 2>&1 || true
  done
done
/usr/bin/python3 tools/report/distributed_table.py "$out" "$seeds"
