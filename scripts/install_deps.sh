#!/usr/bin/env bash
# Installs every Debian package dexmpc needs; skips those already present.
# Uses sudo only when not root.
set -euo pipefail

packages=(
  g++ cmake ninja-build
  libmujoco-dev libqhull-dev   # MuJoCo 2.2.2; its CMake package needs qhull's headers
  libmujoco-samples            # MuJoCo's programs (mujoco-simulate), which the README shows
  libeigen3-dev libceres-dev   # linear algebra; calibration least squares
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev
  libglfw3-dev xvfb xauth libgl1-mesa-dri   # viewer and headless rendering
  libpng-dev                   # screenshots (PNG)
  ffmpeg                       # videos
  python3 python3-matplotlib   # plots (Debian's python3, /usr/bin/python3)
  python3-dev python3-pybind11 python3-numpy   # the Python module (python/): pybind11 bindings, numpy arrays
  python3-pytest               # the Python module's tests (tests/python)
  libtomlplusplus-dev nlohmann-json3-dev   # sweep specs (TOML), run summaries (JSON)
  parallel                     # GNU parallel: the sweeps' job engine
  slurm-wlm munge              # a one-node Slurm the sweep test starts (tests/slurm), for scripts/sweep_slurm.sh
  libasio-dev zlib1g-dev       # the processes' UDP transport (standalone Asio), CRC-32
  libsodium-dev pkg-config     # the datagrams' MAC (crypto_auth) on a lab network; found by pkg-config
  clang libfuzzer-14-dev       # the wire decoder's libFuzzer target
  doxygen                      # the API reference (scripts/docs.sh) and its test, api_docs_test
  chromium                     # the test that opens report.html in a browser (tests/browser)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "install_deps: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}"
