#!/usr/bin/env bash
# A dexmpc sweep as a Slurm array job (Debian's slurm-wlm), for users with a cluster.
#
#   scripts/sweep_slurm.sh SPEC OUT [sbatch options...]
#
# Writes OUT/jobs.txt (`dexmpc sweep --prepare-only`), submits one array task per line of it
# (task i runs line i; at most 50 at once unless the options say otherwise), and a last job that
# gathers the table and plots once every task has ended, however it ended
# (--dependency=afterany), and prints both jobs' ids. OUT must be on a filesystem every node sees,
# and dexmpc must be at the same path on them. The cluster's MaxArraySize (1001 by default) bounds
# the runs. Without Slurm: `dexmpc sweep SPEC --out OUT` (GNU parallel).
#
# As the array task (SLURM_ARRAY_TASK_ID set, called by Slurm): runs that line of OUT/jobs.txt.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
dexmpc="${DEXMPC:-$here/../build/release/dexmpc}"

if [ -n "${SLURM_ARRAY_TASK_ID:-}" ] && [ "${1:-}" = "--task" ]; then
  jobs="$2/jobs.txt"
  line="$(sed -n "${SLURM_ARRAY_TASK_ID}p" "$jobs")"
  if [ -z "$line" ]; then
    echo "sweep_slurm: $jobs has no line ${SLURM_ARRAY_TASK_ID}" >&2
    exit 1
  fi
  exec bash -c "$line"
fi

if [ $# -lt 2 ]; then
  sed -n '2,/^[^#]/{/^#/p}' "$0" >&2   # this header
  exit 2
fi
spec="$1"
out="$(realpath -m "$2")"
shift 2
"$dexmpc" sweep "$spec" --out "$out" --prepare-only
runs="$(wc -l < "$out/jobs.txt")"
mkdir -p "$out/slurm"
array="$(sbatch --parsable --job-name=dexmpc-sweep --array="1-${runs}%50" --cpus-per-task=1 \
  --output="$out/slurm/%A_%a.out" "$@" "$here/sweep_slurm.sh" --task "$out")"
# --wrap runs its command with /bin/sh (dash on Debian), which does not read bash's $'...' (what
# printf %q writes for a non-ASCII path in the C locale): quote for any POSIX shell
sh_quote() { printf "'%s'" "${1//\'/\'\\\'\'}"; }
gather="$(sbatch --parsable --job-name=dexmpc-gather --dependency="afterany:${array}" \
  --output="$out/slurm/gather.out" --wrap "$(sh_quote "$dexmpc") sweep --gather $(sh_quote "$out")")"
echo "sweep_slurm: array job $array ($runs runs) and gather job $gather submitted; results in $out/sweep.md"
