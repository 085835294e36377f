#!/usr/bin/env bash
# Runs ffrs_bench (smoother proposed, one thread) on benchmark problems and prints one line of
# figures per problem and variant: valid paths, clearance (median, share under 0.5 m and under
# the desired clearance), length ratio, difference from target angle, erroneous paths, time
# p50 / p99, curvature variation and the smoother's share of paths with accepted iterations.
# Variants: "default", "no-smooth" (--no-smooth) and, with BEFORE_BENCH=PATH (another build's
# ffrs_bench, e.g. of an older commit), "before", whose paths are re-evaluated with today's
# metrics (ffrs_bench --reevaluate). Run it alone on the machine: times are wall times.
#
#   scripts/bench_public.sh OUT_DIR PROBLEM_DIR...
#   e.g. scripts/bench_public.sh out/bench ../shared/bench/public-{petrochem,congested,open}
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: scripts/bench_public.sh OUT_DIR PROBLEM_DIR...}
shift
[ $# -gt 0 ] || { echo "bench_public: name at least one problem folder" >&2; exit 2; }
bin=install/ffrs_tools/bin/ffrs_bench
[ -x "$bin" ] || { echo "bench_public: build the tools first (scripts/build.sh)" >&2; exit 2; }
mkdir -p "$out"
printf '%-18s %-9s %6s %6s %6s %7s %7s %6s %6s %4s %7s %7s %7s %6s\n' problem variant valid \
  "clr50" "clrav" "<0.5m" "<want" ratio angle err "p50ms" "p99ms" curvvar "smooth"
row() {  # row PROBLEM VARIANT METRICS_JSON TABLE_TXT
  python3 - "$@" <<'PY'
import json, re, sys
name, variant, mfile, tfile = sys.argv[1:5]
m = json.load(open(mfile))
c, t = m.get("clearance_m") or {}, m["time_ms"]
n = c.get("n") or 0
pct = lambda k: 100.0 * m.get(k, 0) / n if n else float("nan")
sm = re.search(r"\(([0-9.]+) %\)\s*$", open(tfile).read().strip().splitlines()[-1])
bad = m["erroneous_paths"]
print("%-18s %-9s %6d %6.2f %6.2f %6.1f%% %6.1f%% %6.3f %6.2f %4d %7.2f %7.1f %7.4f %6s" % (
    name, variant, m["valid_paths"], c.get("p50") or 0, c.get("mean") or 0,
    pct("clearance_under_half"), pct("clearance_under_target"), m["length_ratio"]["mean"],
    m["goal_heading_err_deg"]["mean"], bad, t["p50"], t["p99"], m["curvature_variation"]["mean"],
    (sm.group(1) + "%") if sm else "-"))
PY
}
for dir in "$@"; do
  name=$(basename "$dir")
  if [ -n "${BEFORE_BENCH:-}" ]; then
    "$BEFORE_BENCH" --problem "$dir/problem.yaml" --smoother proposed --out "$out/$name-before" \
      >"$out/$name-before.log" 2>&1
    "$bin" --problem "$dir/problem.yaml" --reevaluate "$out/$name-before" \
      >"$out/$name-before/table_reevaluated.txt"
    row "$name" before "$out/$name-before/metrics_reevaluated.json" \
      "$out/$name-before/table_reevaluated.txt"
  fi
  "$bin" --problem "$dir/problem.yaml" --smoother proposed --out "$out/$name" \
    >"$out/$name.log" 2>&1
  row "$name" default "$out/$name/metrics.json" "$out/$name/table.txt"
  "$bin" --problem "$dir/problem.yaml" --no-smooth --out "$out/$name-nosmooth" \
    >"$out/$name-nosmooth.log" 2>&1
  row "$name" no-smooth "$out/$name-nosmooth/metrics.json" "$out/$name-nosmooth/table.txt"
done
