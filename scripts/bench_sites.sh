#!/usr/bin/env bash
# Runs ffrs_bench (smoother proposed, one thread) on freshly generated sites of every kind
# (ffrs_sitegen.py) and prints one line of figures per site (clearance included): sites the planner was
# not tuned on. Needs the tools built (scripts/build.sh --packages-up-to ffrs_tools).
#
#   scripts/bench_sites.sh OUT_DIR [SEED ...]        (default seeds: 11 12)
# Site k of a kind uses seed SEED + 10 * k_kind (petrochem +0, congested +10, open +20), with
# 1000 / 300 / 200 queries like the public sets. Run it alone on the machine: times are wall
# times.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: scripts/bench_sites.sh OUT_DIR [SEED ...]}
shift
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(11 12)
bin=install/ffrs_tools/bin
[ -x "$bin/ffrs_bench" ] || { echo "bench_sites: build the tools first" >&2; exit 2; }
mkdir -p "$out"
printf '%-16s %8s %6s %7s %8s %7s %22s %6s %6s %6s\n' site success erron. angle curv.var ratio \
  "time p50/p99/max [ms]" MiB clr50 "<0.5m"
for seed in "${seeds[@]}"; do
  for kq in petrochem:0:1000 congested:10:300 open:20:200; do
    IFS=: read -r kind off n <<<"$kq"
    s=$((seed + off))
    site="$out/sites/$kind-$s"
    python3 "$bin/ffrs_sitegen.py" --kind "$kind" --seed "$s" --queries "$n" --out "$site" >/dev/null
    log="$out/$kind-$s.txt"
    "$bin/ffrs_bench" --problem "$site/problem.yaml" --smoother proposed --out "$out/$kind-$s" \
      >"$log" 2>&1
    mib=$(sed -n 's/.*peak memory \([0-9.]*\) MiB.*/\1/p' "$log" | tail -1)
    python3 - "$out/$kind-$s/metrics.json" "$kind-$s" "$mib" <<'EOF'
import json, sys
m = json.load(open(sys.argv[1]))
t = m["time_ms"]
bad = m["erroneous_paths"] + m["collision_paths"] + m["reverse_paths"]
c = m["clearance_m"]
print("%-16s %7.1f%% %6d %7.2f %8.4f %7.3f %8.1f/%6.0f/%6.0f %6s %6.2f %5.1f%%" % (
    sys.argv[2], m["success_pct"], bad, m["goal_heading_err_deg"]["mean"],
    m["curvature_variation"]["mean"], m["length_ratio"]["mean"], t["p50"], t["p99"], t["max"],
    sys.argv[3], c["p50"] or 0, 100.0 * m["clearance_under_half"] / max(1, c["n"])))
EOF
  done
done
