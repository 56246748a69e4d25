#!/usr/bin/env bash
# The test command: installs what it needs, builds and runs every test.
#   1. release build: all tests, the closed-loop scenarios and a sweep on a one-node Slurm
#      (tests/slurm) included;
#   2. ASan + UBSan build: the unit tests;
#   3. TSan build: the threading tests (names ending in _thread_test);
#   4. clang libFuzzer build: a million inputs at the wire decoder (fuzz/decode_fuzzer.cc).
# Tests that open a window or render run under xvfb-run (a virtual X display).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh

jobs=$(nproc)
xvfb=(xvfb-run -a -s "-screen 0 1280x1024x24")

echo "== release build"
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build/release -j "$jobs"
"${xvfb[@]}" ctest --test-dir build/release --output-on-failure -j "$jobs" --timeout 1500

echo "== ASan + UBSan build: unit tests"
cmake -S . -B build/asan -G Ninja -DCMAKE_BUILD_TYPE=Release -DDEXMPC_SANITIZE=address -DDEXMPC_BENCHMARKS=OFF
cmake --build build/asan -j "$jobs"
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  "${xvfb[@]}" ctest --test-dir build/asan --output-on-failure -j "$jobs" -L unit --timeout 1500

echo "== TSan build: threading tests"
cmake -S . -B build/tsan -G Ninja -DCMAKE_BUILD_TYPE=Release -DDEXMPC_SANITIZE=thread -DDEXMPC_BENCHMARKS=OFF \
  -DDEXMPC_TEST_PATTERN="_thread_test$"
mapfile -t thread_tests < <(ninja -C build/tsan -t targets all | grep -o '^[a-z0-9_]*_thread_test:' | tr -d ':' | sort -u)
cmake --build build/tsan -j "$jobs" --target "${thread_tests[@]}"
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" \
  ctest --test-dir build/tsan --output-on-failure -L thread --timeout 1500

echo "== libFuzzer build: the wire decoder"
cmake -S . -B build/fuzz -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DDEXMPC_FUZZ=ON -DDEXMPC_TESTS=OFF -DDEXMPC_BENCHMARKS=OFF
cmake --build build/fuzz --target decode_fuzzer
ctest --test-dir build/fuzz --output-on-failure --timeout 600
