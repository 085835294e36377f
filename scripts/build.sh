#!/usr/bin/env bash
# Builds every colcon package of the repository in Release (2 jobs by default: FFRS_JOBS).
set -euo pipefail
cd "$(dirname "$0")/.."
export MAKEFLAGS="-j${FFRS_JOBS:-2}"
colcon --log-base log build --base-paths packages test --metas colcon.meta \
  --parallel-workers 1 --event-handlers console_cohesion+ "$@"
