#!/usr/bin/env bash
# Fuzzes ffrs with libFuzzer: builds ffrs_fuzz and what it depends on with clang, AddressSanitizer,
# UndefinedBehaviorSanitizer and coverage instrumentation (build-fuzz/, install-fuzz/, log-fuzz/),
# then runs every fuzz target for SECONDS (default 60; two targets at a time on a machine with
# two or more cores) on a copy of its seed corpus
# (test/fuzz/<target>/; new inputs go to build-fuzz/fuzz-work/<target>/, never into the repo).
# Exits non-zero when any target crashes, leaks, runs out of memory or hangs (one input over
# 10 s), and prints which, with the reproducer; ends with a table of executions and coverage.
#
#   scripts/fuzz.sh [SECONDS]
#   FFRS_FUZZ_TARGETS="pgm cdr" scripts/fuzz.sh 30   # only some targets
#   FFRS_FUZZ_SKIP_BUILD=1 scripts/fuzz.sh           # reuse the last build
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
SECONDS_PER_TARGET=${1:-60}
ALL_TARGETS="map_yaml pgm occupancy_grid pose cdr planner planner_config bridge"
TARGETS=${FFRS_FUZZ_TARGETS:-$ALL_TARGETS}

# --- Debian packages: the workspace's, plus clang and its runtimes (libFuzzer, ASan, UBSan) -----
scripts/install_deps.sh
FUZZ_PKGS=(clang-14 libclang-rt-14-dev llvm-14)
missing=()
for p in "${FUZZ_PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  echo "fuzz: installing ${missing[*]}"
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi

# Nothing here uses the network, but every process gets the loopback-only DDS configurations.
export CYCLONEDDS_URI="file://$ROOT/config/cyclonedds-loopback.xml"
export FASTRTPS_DEFAULT_PROFILES_FILE="$ROOT/config/fastdds-loopback.xml"

# --- build ---------------------------------------------------------------------------------------
if [ -z "${FFRS_FUZZ_SKIP_BUILD:-}" ]; then
  export MAKEFLAGS="-j${FFRS_JOBS:-2}"
  # Libraries: sanitizers plus the coverage instrumentation libFuzzer follows (fuzzer-no-link);
  # the fuzz executables add -fsanitize=fuzzer themselves (FFRS_FUZZ=ON).
  FLAGS="-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined"
  # Line tables only: symbolized reports without full debug information; no test executables.
  FLAGS="$FLAGS -fno-omit-frame-pointer -O1 -gline-tables-only"
  CC=clang-14 CXX=clang++-14 colcon --log-base log-fuzz build --base-paths packages test \
    --build-base build-fuzz --install-base install-fuzz --packages-up-to ffrs_fuzz \
    --parallel-workers 1 --event-handlers console_cohesion- \
    --cmake-args -DCMAKE_BUILD_TYPE=Debug -DFFRS_FUZZ=ON -DBUILD_TESTING=OFF "-DCMAKE_CXX_FLAGS=$FLAGS" \
    -DCMAKE_CXX_FLAGS_DEBUG= -DCMAKE_C_FLAGS_DEBUG= \
    "-DCMAKE_C_FLAGS=$FLAGS" "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" \
    "-DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=address,undefined"
fi

# --- fuzz ----------------------------------------------------------------------------------------
# new_delete_type_mismatch=0: see scripts/sanitizer_env.sh (Debian's libfastrtps; no target
# starts Fast DDS, the option only keeps the settings of the two scripts alike).
export ASAN_OPTIONS=detect_leaks=1:new_delete_type_mismatch=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
BIN="$ROOT/install-fuzz/ffrs_fuzz/lib/ffrs_fuzz"
WORK="$ROOT/build-fuzz/fuzz-work"
# One target: fuzz it, then write its table row to $dir/row and its result to $dir/result.
fuzz_one() {
  local t=$1 exe="$BIN/fuzz_$1" dir="$WORK/$1"
  local log="$dir/fuzz.log" rc execs speed cov ft corp result
  echo "fuzz: $t for ${SECONDS_PER_TARGET} s (log $log)"
  set +e
  "$exe" -max_total_time="$SECONDS_PER_TARGET" -timeout=10 -rss_limit_mb=2048 \
    -malloc_limit_mb=1024 -detect_leaks=1 -print_final_stats=1 -max_len=8192 \
    -artifact_prefix="$dir/artifacts/" "$dir/corpus" >"$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1 || true)
  speed=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1 || true)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || true)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || true)
  corp=$(find "$dir/corpus" -type f | wc -l)
  result=ok
  if [ $rc -ne 0 ]; then
    if grep -q 'ERROR: libFuzzer: timeout' "$log"; then result=hang
    elif grep -q 'ERROR: LeakSanitizer' "$log"; then result=leak
    elif grep -q 'out-of-memory\|ERROR: libFuzzer: out-of-memory\|malloc(.*) exceeds' "$log"; then result=oom
    else result=crash
    fi
    {
      echo "fuzz: $t FAILED ($result, exit $rc); reproducer(s):"
      ls "$dir/artifacts" | sed "s|^|  $dir/artifacts/|"
      grep -m3 'SUMMARY\|FFRS_FUZZ_CHECK\|ERROR:' "$log" | sed 's/^/  /' || true
    } >&2
  fi
  printf '%-16s %-6s %12s %9s %7s %7s %7s\n' "$t" "$result" "${execs:--}" "${speed:--}" \
    "${cov:--}" "${ft:--}" "$corp" >"$dir/row"
  echo "$result" >"$dir/result"
}

for t in $TARGETS; do
  if [ ! -x "$BIN/fuzz_$t" ]; then
    echo "fuzz: no fuzzer $BIN/fuzz_$t (build failed or unknown target '$t')" >&2
    exit 2
  fi
  dir="$WORK/$t"
  rm -rf "$dir"
  mkdir -p "$dir/corpus" "$dir/artifacts"
  cp -r "$ROOT/test/fuzz/$t/." "$dir/corpus/"
done
# FFRS_FUZZ_JOBS targets at a time (default: one per core, at most 2), each for the full time.
JOBS=${FFRS_FUZZ_JOBS:-$(( $(nproc) < 2 ? 1 : 2 ))}
running=0
for t in $TARGETS; do
  if [ "$running" -ge "$JOBS" ]; then
    wait -n || true
    running=$((running - 1))
  fi
  fuzz_one "$t" &
  running=$((running + 1))
done
wait
rows=()
failed=()
for t in $TARGETS; do
  rows+=("$(cat "$WORK/$t/row" 2>/dev/null || echo "$t (no result)")")
  [ "$(cat "$WORK/$t/result" 2>/dev/null)" = ok ] || failed+=("$t")
done

echo
printf '%-16s %-6s %12s %9s %7s %7s %7s\n' target result executions exec/s cov ft corpus
for r in "${rows[@]}"; do echo "$r"; done
echo "(${SECONDS_PER_TARGET} s per target; cov = edges covered, ft = libFuzzer features;"
echo " reproduce a failure: install-fuzz/ffrs_fuzz/lib/ffrs_fuzz/fuzz_TARGET FILE)"
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: FAILED: ${failed[*]}" >&2
  exit 1
fi
echo "fuzz: all targets ran ${SECONDS_PER_TARGET} s without a crash, leak or hang"
