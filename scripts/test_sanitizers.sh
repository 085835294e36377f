#!/usr/bin/env bash
# Builds the whole workspace with AddressSanitizer and UndefinedBehaviorSanitizer (Debug, -O1)
# in build-asan/ and install-asan/ and runs every test (FFRS_TEST_JOBS at a time, default 2, as
# scripts/test.sh); non-zero on any failure or report.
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
colcon --log-base log-asan test --base-paths packages test --build-base build-asan \
  --install-base install-asan --event-handlers console_cohesion- \
  --return-code-on-test-failure --ctest-args -j"${FFRS_TEST_JOBS:-2}" --output-on-failure
colcon test-result --test-result-base build-asan --verbose
