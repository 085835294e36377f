#!/usr/bin/env bash
# Builds everything and runs every test; exits non-zero when any test fails.
# FFRS_TEST_JOBS: tests run at a time within a package (ctest -j, default 2; every test has its
# own DDS domain, ports and work folder). colcon also tests independent packages side by side.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
scripts/build.sh
colcon --log-base log test --base-paths packages test --event-handlers console_cohesion+ \
  --return-code-on-test-failure --ctest-args -j"${FFRS_TEST_JOBS:-2}" --output-on-failure
colcon test-result --test-result-base build --verbose
