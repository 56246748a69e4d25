#!/usr/bin/env bash
# Builds the API reference: Doxygen (docs/Doxyfile) over the headers under src/dexmpc, HTML into
# OUT/html (default build/docs/html). Fails when Doxygen warns (docs/api.md).
#   scripts/docs.sh [OUT]
# DOXYGEN names the program (default: doxygen on the PATH).
set -euo pipefail
out=$(realpath -m "${1:-$(dirname "$0")/../build/docs}")
doxygen=${DOXYGEN:-doxygen}
cd "$(dirname "$0")/.."
if ! command -v "$doxygen" >/dev/null; then
  echo "docs.sh: $doxygen not found (scripts/install_deps.sh installs Debian's doxygen)" >&2
  exit 1
fi
mkdir -p "$out"
# the Doxyfile's paths are relative to the tree's root; a later setting overrides an earlier one
{ cat docs/Doxyfile; echo "OUTPUT_DIRECTORY = \"$out\""; } | "$doxygen" -
echo "docs.sh: $out/html/index.html"
