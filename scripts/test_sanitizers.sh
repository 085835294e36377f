#!/usr/bin/env bash
# Builds the whole workspace with AddressSanitizer and UndefinedBehaviorSanitizer (Debug, -O1)
# in build-asan/ and install-asan/ and runs every test (FFRS_TEST_JOBS at a time, default 2, as
# scripts/test.sh); non-zero on any failure or report, with the failed tests' output.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
export MAKEFLAGS="-j${FFRS_JOBS:-2}"
# -g1: line tables for the reports' stack traces, without full debug information (a quarter less
# compile time, much smaller objects); CMAKE_*_FLAGS_DEBUG emptied so that Debug adds no -g.
FLAGS="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -O1 -g1"
colcon --log-base log-asan build --base-paths packages test --build-base build-asan \
  --install-base install-asan --parallel-workers 1 --event-handlers console_cohesion- \
  --cmake-args -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS=$FLAGS" "-DCMAKE_C_FLAGS=$FLAGS" \
  -DCMAKE_CXX_FLAGS_DEBUG= -DCMAKE_C_FLAGS_DEBUG= \
  "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" \
  "-DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=address,undefined"
# shellcheck source=scripts/sanitizer_env.sh
. scripts/sanitizer_env.sh
# The coordinator's tests multiply their planning budgets [s] by this (test_maps.hpp): this build
# plans about 2.5 to 3 times slower than Release (ffrs_mission_bench), and two tests run at once.
export FFRS_TEST_TIME_SCALE=${FFRS_TEST_TIME_SCALE:-4}
# The output is kept short on success; test-result --verbose prints every failed test's
# output, and runs even when a test failed, so that a CI log says what failed.
rc=0
colcon --log-base log-asan test --base-paths packages test --build-base build-asan \
  --install-base install-asan --event-handlers console_cohesion- \
  --return-code-on-test-failure --ctest-args -j"${FFRS_TEST_JOBS:-2}" --output-on-failure || rc=$?
colcon test-result --test-result-base build-asan --verbose || { [ "$rc" -ne 0 ] || rc=1; }
exit "$rc"
