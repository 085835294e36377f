#!/usr/bin/env bash
# Builds everything and runs every test; exits non-zero when any test fails.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
scripts/build.sh
colcon --log-base log test --base-paths packages test --event-handlers console_cohesion+ \
  --return-code-on-test-failure --ctest-args --output-on-failure
colcon test-result --test-result-base build --verbose
