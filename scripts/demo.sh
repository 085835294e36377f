#!/usr/bin/env bash
# The main job on the embedded default: installs what is missing, builds, plans a path on the
# default petrochemical map shipped in config/maps and writes a picture of it.
# Extra arguments go to ffrs_plan (e.g. --start 20,10,90 --goal 262,118,-90 --out out/demo).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
scripts/build.sh
set +u
source install/setup.bash
set -u
ffrs_plan --map config/maps/petrochem.yaml --out out/demo --compare "$@"
