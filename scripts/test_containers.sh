#!/usr/bin/env bash
# End-to-end test of the ffrs containers with rootful podman on this machine:
#   setup (packages, podman configuration, debootstrap base image if missing), lint (and the
#   linter must reject a bad Dockerfile), host build of ffrs_mission/ffrs_goal if missing, image
#   build, image checks (non-root user, every binary's libraries resolved, entrypoint help and
#   errors), compose up on a private DDS domain, the one-shot mission service must succeed, a
#   mission and a plan request injected from the HOST with the host-built tools, the received
#   routes checked (docker/test/check_routes.py), compose down, nothing left running.
#   Then the secured variant (DDS Security, docker/compose.secure.yaml) in the same run, own
#   compose project and domain: a fresh keystore (scripts/make_keystore.sh) in a temporary folder
#   outside the repository, secured compose up (scripts/containers.sh up --secure), the secured
#   one-shot mission, from the host hq's mission planned and its routes checked, an unsecured
#   mission without outcome (exit 3) and not logged by the coordinator, the hose robot's mission
#   refused, hq's plan request planned, an unsecured one unanswered; compose down, nothing left.
# Exits 0 when every check passes, 1 with the reason otherwise (also when podman cannot run).
# Environment: FFRS_HOST_INSTALL (the colcon install tree of the host's ffrs_mission and
#   ffrs_goal, default install/, built when missing there; .ci/run gives the sanitizer build's),
#   FFRS_TEST_DOMAIN (default 85), FFRS_TEST_SECURE_DOMAIN (secured phases,
#   default 88; 0-230), FFRS_TEST_SECURE=0 (skip the secured phases), FFRS_CONTAINER_STATE
#   (scripts/containers.sh), FFRS_TEST_WORK (default out/test_containers).
set -euo pipefail

REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$REPO"
export FFRS_DOMAIN=${FFRS_TEST_DOMAIN:-85}
export FFRS_COMPOSE_PROJECT=ffrstest
WORK=${FFRS_TEST_WORK:-$REPO/out/test_containers}
CS="$REPO/scripts/containers.sh"
STATE=${FFRS_CONTAINER_STATE:-/var/tmp/ffrs-containers}
# Host processes: loopback only, like every test of the repository.
export CYCLONEDDS_URI="file://$REPO/config/cyclonedds-loopback.xml"
export FASTRTPS_DEFAULT_PROFILES_FILE="$REPO/config/fastdds-loopback.xml"

T_START=$SECONDS
T_SECURE=-1
PHASES=()
FAILURES=()
UP=0
KEYSTORE=""

fail() {
  echo "test_containers: FAIL: $*" >&2
  FAILURES+=("$*")
}
check() {  # check "message" command...
  local msg=$1
  shift
  if "$@"; then echo "ok: $msg"; else fail "$msg"; fi
}
# phase NAME command...: runs a phase, records its duration; a failing phase ends the test.
phase() {
  local name=$1 t0=$SECONDS rc=0
  shift
  echo "=== phase: $name"
  "$@" || rc=$?
  PHASES+=("$(printf '%-14s %4d s%s' "$name" $((SECONDS - t0)) "$([ $rc -eq 0 ] || echo '  FAILED')")")
  if [ $rc -ne 0 ]; then
    fail "phase '$name' failed (exit $rc)"
    exit 1
  fi
}

summary() {
  local rc=$?
  if [ "$UP" -eq 1 ]; then
    echo "=== cleanup after failure: service logs in $WORK/logs, compose down"
    mkdir -p "$WORK/logs"
    "$CS" logs >"$WORK/logs/compose.log" 2>&1 || true
    "$CS" down >/dev/null 2>&1 || true
  fi
  if [ -n "$KEYSTORE" ]; then rm -rf "$KEYSTORE"; fi
  echo "=== phases"
  printf '  %s\n' "${PHASES[@]}"
  if [ "$T_SECURE" -ge 0 ]; then echo "  secured total  $((SECONDS - T_SECURE)) s"; fi
  echo "  total          $((SECONDS - T_START)) s"
  if [ ${#FAILURES[@]} -gt 0 ] || [ $rc -ne 0 ]; then
    echo "test_containers: ${#FAILURES[@]} failure(s):" >&2
    printf '  - %s\n' "${FAILURES[@]}" >&2
    exit 1
  fi
  echo "test_containers: all checks passed"
}
trap summary EXIT

p_setup() {
  [ "$(id -u)" -eq 0 ] || command -v sudo >/dev/null ||
    { echo "rootful podman needs root or sudo" >&2; return 1; }
  "$CS" setup
}

p_lint() {
  "$CS" lint || return 1
  # The linter must be able to fail: a Dockerfile with an untagged base image and sudo.
  local bad="$WORK/bad.Dockerfile"
  printf 'FROM debian\nRUN sudo apt-get install -y curl\n' >"$bad"
  if "$CS" lint "$bad" >"$WORK/bad-lint.log" 2>&1; then
    echo "dockerfilelint accepted a bad Dockerfile ($bad)" >&2
    return 1
  fi
  grep -q "Base Image Missing" "$WORK/bad-lint.log" || { echo "dockerfilelint did not name the missing tag" >&2; return 1; }
  echo "ok: dockerfilelint rejects a bad Dockerfile"
}

HOST_INSTALL=${FFRS_HOST_INSTALL:-$REPO/install}
HOST_MISSION="$HOST_INSTALL/ffrs_fleet/bin/ffrs_mission"
HOST_GOAL="$HOST_INSTALL/ffrs_dds/bin/ffrs_goal"
p_host_build() {
  if [ -x "$HOST_MISSION" ] && [ -x "$HOST_GOAL" ]; then
    echo "host tools present: $HOST_MISSION, $HOST_GOAL"
    return 0
  fi
  if [ -n "${FFRS_HOST_INSTALL:-}" ]; then
    echo "FFRS_HOST_INSTALL=$FFRS_HOST_INSTALL holds no ffrs_mission and ffrs_goal" >&2
    return 1
  fi
  scripts/install_deps.sh
  scripts/build.sh --packages-up-to ffrs_fleet ffrs_dds
  [ -x "$HOST_MISSION" ] && [ -x "$HOST_GOAL" ]
}

p_build() { "$CS" build; }

p_image() {
  local user size out rc
  user=$("$CS" podman image inspect --format '{{.Config.User}}' localhost/ffrs:latest)
  check "image runs as the non-root user ffrs (User=$user)" test "$user" = ffrs
  out=$("$CS" podman run --rm --network none --entrypoint id localhost/ffrs:latest -u)
  check "container processes run with uid $out (not 0)" test "$out" != 0
  size=$("$CS" podman image inspect --format '{{.Size}}' localhost/ffrs:latest)
  IMAGE_MB=$((size / 1000000))
  echo "image size: $IMAGE_MB MB"
  check "image smaller than 250 MB ($IMAGE_MB MB)" test "$IMAGE_MB" -lt 250
  # shellcheck disable=SC2016  # expanded inside the container
  out=$("$CS" podman run --rm --network none --entrypoint sh localhost/ffrs:latest -c \
    'for f in /opt/ffrs/install/bin/* /opt/ffrs/install/lib/*.so*; do ldd "$f" | sed "s|^|$f: |"; done' 2>&1)
  check "every installed binary and library resolves its shared libraries" \
    test -z "$(echo "$out" | grep 'not found')"
  echo "$out" | grep 'not found' || true
  for b in ffrs_planner ffrs_coordinator ffrs_map_pub ffrs_mission ffrs_goal ffrs_echo ffrs_plan ffrs_bench; do
    check "image has $b" grep -q "/opt/ffrs/install/bin/$b:" <<<"$out"
  done
  out=$("$CS" podman run --rm --network none localhost/ffrs:latest help)
  for c in planner coordinator map-pub mission goal echo plan bench; do
    check "entrypoint help lists '$c'" grep -qE "^  $c " <<<"$out"
  done
  rc=0
  out=$("$CS" podman run --rm --network none localhost/ffrs:latest frobnicate 2>&1) || rc=$?
  check "unknown component: exit 2 with a message (exit $rc)" \
    test "$rc" -eq 2 -a -n "$(grep "unknown component 'frobnicate'" <<<"$out")"
  rc=0
  out=$("$CS" podman run --rm --network none -e FFRS_DDS_CONFIG=/nonexistent.xml \
    localhost/ffrs:latest planner 2>&1) || rc=$?
  check "missing DDS config: exit 2 naming the file (exit $rc)" \
    test "$rc" -eq 2 -a -n "$(grep "/nonexistent.xml" <<<"$out")"
  # The offline planner in the image on its built-in default map (no DDS, no network).
  rc=0
  out=$("$CS" podman run --rm --network none localhost/ffrs:latest plan --out /tmp/p 2>&1) || rc=$?
  check "offline 'plan' on the image's default map exits 0 (exit $rc)" test "$rc" -eq 0
}

container_state() {
  "$CS" podman inspect --format '{{.State.Status}} {{.State.ExitCode}}' "$1" 2>/dev/null || echo "missing -1"
}

p_up() {
  "$CS" down >/dev/null 2>&1 || true  # leftovers of an earlier, interrupted run
  UP=1
  "$CS" up
}

p_oneshot() {
  local name=${FFRS_COMPOSE_PROJECT}_mission_1 st deadline=$((SECONDS + 120)) s
  while :; do
    st=$(container_state "$name")
    case "$st" in exited*) break ;; esac
    [ $SECONDS -lt $deadline ] || { echo "mission service still '$st' after 120 s" >&2; break; }
    sleep 1
  done
  "$CS" podman logs "$name" >"$WORK/mission-service.log" 2>&1 || true
  cat "$WORK/mission-service.log"
  check "one-shot mission service exited 0 ($st)" test "$st" = "exited 0"
  check "one-shot mission service reports 'state: planned'" grep -q "^state: planned" "$WORK/mission-service.log"
  # What the compose-down phase must find gone: the container monitors of this storage.
  check "container monitors (conmon) of this storage are running" \
    test -n "$(pgrep -f "conmon .*$STATE/storage" || true)"
  for s in map_pub planner coordinator; do
    st=$(container_state "${FFRS_COMPOSE_PROJECT}_${s}_1")
    check "service $s is running ($st)" test "${st%% *}" = running
    "$CS" podman logs "${FFRS_COMPOSE_PROJECT}_${s}_1" >"$WORK/$s.log" 2>&1 || true
    check "service $s uses the loopback DDS config on domain $FFRS_DOMAIN" \
      grep -q "CYCLONEDDS_URI=file:///opt/ffrs/config/cyclonedds-loopback.xml, domain $FFRS_DOMAIN" "$WORK/$s.log"
  done
}

# host_mission ID [ffrs_mission options...]: the host-built ffrs_mission sends a mission
# (target 100,15,0) to the coordinator container; the outcome must be planned, all four routes
# received and checked (docker/test/check_routes.py). Log: $WORK/mission-ID.log.
host_mission() {
  local id=$1 out="$WORK/routes-$1" log="$WORK/mission-$1.log" rc=0 t0
  shift
  rm -rf "$out"
  mkdir -p "$out"
  t0=$(date +%s%N)
  timeout 90 "$HOST_MISSION" --domain "$FFRS_DOMAIN" --id "$id" --shooter-pose 12,14,0 \
    --hose-pose 4,14,0 --target 100,15,0 --source 10,5 --timeout 60 --out "$out" "$@" \
    >"$log" 2>&1 || rc=$?
  cat "$log"
  echo "mission $id: $((($(date +%s%N) - t0) / 1000000)) ms from start to outcome"
  check "mission $id exits 0 (exit $rc)" test "$rc" -eq 0
  check "mission $id status planned" grep -q "^state: planned" "$log"
  # ffrs_mission's route table: one row per route with its length, or "NAME NOT received".
  for r in shooter hose rollback laid_hose; do
    check "mission $id: route $r received" grep -qE "^$r +[0-9.]+ m +[0-9]+ " "$log"
  done
  check "mission $id: no route missing" test -z "$(grep "NOT received" "$log" || true)"
  check "mission $id: ffrs_mission's own route checks passed" grep -q "^checks: passed" "$log"
  if [ ! -s "$out/shooter.csv" ] || [ ! -s "$out/hose.csv" ]; then
    fail "mission $id: shooter/hose routes missing in $out"
    return 0
  fi
  check "mission $id: shooter route: curvature, spacing, start, target pose" python3 docker/test/check_routes.py \
    "$out/shooter.csv" --name shooter --start 12,14,0 --end 100,15,0
  check "mission $id: hose robot route: curvature, spacing, start, stops behind the shooter" python3 docker/test/check_routes.py \
    "$out/hose.csv" --name hose --start 4,14,0 --behind "$out/shooter.csv"
  check "mission $id: rollback route: curvature, spacing" python3 docker/test/check_routes.py \
    "$out/rollback.csv" --name rollback
}

# From the host: host-built ffrs_mission against the coordinator container.
p_host_mission() { host_mission host1; }

# host_goal NAME [ffrs_goal options...]: the host-built ffrs_goal asks the planner container
# for 20,10,90 -> 262,118,-90; status ok and the received path checked. Log: $WORK/goal-NAME.log.
host_goal() {
  local name=$1 log="$WORK/goal-$1.log" rc=0
  shift
  timeout 60 "$HOST_GOAL" --domain "$FFRS_DOMAIN" --x 262 --y 118 --yaw -90 --start 20,10,90 \
    --timeout 30 --path-out "$WORK/plan-$name.csv" "$@" >"$log" 2>&1 || rc=$?
  cat "$log"
  check "plan request $name exits 0 (exit $rc)" test "$rc" -eq 0
  check "plan request $name: status ok" grep -q "^status: ok" "$log"
  [ -s "$WORK/plan-$name.csv" ] || { fail "planner path not written to $WORK/plan-$name.csv"; return 0; }
  check "plan request $name: path curvature, spacing, start, goal pose" python3 docker/test/check_routes.py \
    "$WORK/plan-$name.csv" --name plan --start 20,10,90 --end 262,118,-90
}

# From the host: host-built ffrs_goal against the planner container.
p_host_goal() { host_goal host; }

p_down() {
  "$CS" down
  UP=0
  local left
  left=$("$CS" podman ps -a --format '{{.Names}}' --filter "label=com.docker.compose.project=$FFRS_COMPOSE_PROJECT")
  check "no container of project $FFRS_COMPOSE_PROJECT left" test -z "$left"
  check "podman system service stopped (no pid file)" test ! -e "$STATE/podman-$FFRS_COMPOSE_PROJECT.pid"
  check "no podman system service on $STATE/podman-$FFRS_COMPOSE_PROJECT.sock" \
    test -z "$(pgrep -f "system service --time=0 unix://$STATE/podman-$FFRS_COMPOSE_PROJECT.sock" || true)"
  check "no container monitor (conmon) of this storage left" \
    test -z "$(pgrep -f "conmon .*$STATE/storage" || true)"
}

# ---- Secured variant (DDS Security): docker/compose.yaml + docker/compose.secure.yaml ----

SECURE_COPY() { echo "$STATE/keystore-$FFRS_COMPOSE_PROJECT"; }

p_secure_up() {
  KEYSTORE=$(mktemp -d /tmp/ffrs-test-keystore.XXXXXX)
  case "$KEYSTORE" in "$REPO" | "$REPO"/*) echo "keystore $KEYSTORE inside the repository" >&2; return 1 ;; esac
  "$REPO/scripts/make_keystore.sh" --out "$KEYSTORE" --force >"$WORK/make_keystore.log" 2>&1 ||
    { cat "$WORK/make_keystore.log" >&2; return 1; }
  echo "keystore: $KEYSTORE"
  "$CS" down >/dev/null 2>&1 || true  # leftovers of an earlier, interrupted run
  # Bad input is refused with the reason, before anything starts.
  local rc=0 out
  out=$("$CS" up --secure "$KEYSTORE/nowhere" 2>&1) || rc=$?
  check "up --secure with a missing keystore: exit 1 naming it (exit $rc)" \
    test "$rc" -eq 1 -a -n "$(grep -F "$KEYSTORE/nowhere: no such keystore folder" <<<"$out")"
  rc=0
  out=$("$CS" up --secure "$KEYSTORE/ca" 2>&1) || rc=$?
  check "up --secure with a folder that is no keystore: exit 1 (exit $rc)" \
    test "$rc" -eq 1 -a -n "$(grep "ca/identity_ca.pem missing or unreadable (not a keystore" <<<"$out")"
  # A keystore without the coordinator's key: refused naming the file.
  local partial="$KEYSTORE.partial"
  rm -rf "$partial"
  cp -a "$KEYSTORE" "$partial"
  rm -f "$partial/coordinator/key.pem"
  rc=0
  out=$("$CS" up --secure "$partial" 2>&1) || rc=$?
  rm -rf "$partial"
  check "up --secure without coordinator/key.pem: exit 1 naming it (exit $rc)" \
    test "$rc" -eq 1 -a -n "$(grep "identity 'coordinator': coordinator/key.pem missing" <<<"$out")"
  check "nothing started by the refused up --secure" \
    test -z "$("$CS" podman ps -a --format '{{.Names}}' --filter "label=com.docker.compose.project=$FFRS_COMPOSE_PROJECT")"
  UP=1
  "$CS" up --secure "$KEYSTORE" || return 1
  # The deployment copy: no CA private keys, each key.pem readable by the image's user only.
  local copy uid
  copy=$(SECURE_COPY)
  uid=$("$CS" podman run --rm --network none --entrypoint id localhost/ffrs:latest -u)
  check "deployment keystore $copy exists" test -d "$copy"
  check "deployment keystore holds no CA private key" \
    test -z "$(find "$copy" -name '*ca_key*' -o -name private)"
  check "deployment keystore holds only hq, planner, coordinator" \
    test "$(find "$copy" -mindepth 1 -maxdepth 1 -type d -printf '%f\n' | LC_ALL=C sort | tr '\n' ' ')" = "ca coordinator hq planner "
  for id in hq planner coordinator; do
    check "deployed $id/key.pem: owner uid $uid, mode 400" \
      test "$(stat -c '%u %a' "$copy/$id/key.pem")" = "$uid 400"
  done
}

p_secure_checks() {
  local s c out want id
  # What each container sees of the keystore: CA certificates, governance, its own identity.
  for s in map_pub:hq planner:planner coordinator:coordinator; do
    c="${FFRS_COMPOSE_PROJECT}_${s%%:*}_1"
    id=${s##*:}
    out=$("$CS" podman exec "$c" sh -c 'cd /opt/ffrs/keystore && find . -type f | LC_ALL=C sort | tr "\n" " "' 2>&1)
    want=$(printf '%s\n' ./ca/identity_ca.pem ./ca/permissions_ca.pem ./governance.p7s \
      "./$id/cert.pem" "./$id/key.pem" "./$id/permissions.p7s" | LC_ALL=C sort | tr '\n' ' ')
    check "container ${s%%:*} sees only ca/, governance.p7s and $id/ ($out)" test "$out" = "$want"
    out=$("$CS" podman exec "$c" sh -c 'find / -xdev -name "*_ca_key.pem" 2>/dev/null | head -1')
    check "container ${s%%:*}: no CA private key anywhere" test -z "$out"
  done
  out=$("$CS" podman exec "${FFRS_COMPOSE_PROJECT}_planner_1" cat /opt/ffrs/keystore/planner/key.pem 2>&1 | head -1)
  check "planner container reads its own key as uid 10001" test "$out" = "-----BEGIN PRIVATE KEY-----"
}

p_secure_mission() {
  local rc out clog
  # headquarters: planned, routes checked
  host_mission sec-hq --keystore "$KEYSTORE" --identity hq
  # unsecured: the coordinator never sees it (no outcome, exit 3)
  rc=0
  out=$(timeout 30 "$HOST_MISSION" --domain "$FFRS_DOMAIN" --id sec-open --shooter-pose 12,14,0 \
    --hose-pose 4,14,0 --target 100,15,0 --source 10,5 --timeout 5 2>&1) || rc=$?
  echo "$out" >"$WORK/mission-sec-open.log"
  check "unsecured mission: no outcome, exit 3 (exit $rc)" test "$rc" -eq 3
  check "unsecured mission: timeout reported" grep -q "timeout" "$WORK/mission-sec-open.log"
  # the hose robot: authenticated, but not allowed to publish missions
  rc=0
  # (no --shooter-pose: the hose robot may not publish the shooter's pose either)
  out=$(timeout 30 "$HOST_MISSION" --domain "$FFRS_DOMAIN" --id sec-hose --target 100,15,0 \
    --source 10,5 --timeout 10 --keystore "$KEYSTORE" --identity hose 2>&1) || rc=$?
  echo "$out" >"$WORK/mission-sec-hose.log"
  cat "$WORK/mission-sec-hose.log"
  check "hose robot's mission refused: exit 1 (exit $rc)" test "$rc" -eq 1
  check "hose robot's mission refused: Not Allowed By Security on ffrs/mission" \
    grep -q "ffrs/mission.*Not Allowed By Security" "$WORK/mission-sec-hose.log"
  "$CS" podman logs "${FFRS_COMPOSE_PROJECT}_coordinator_1" >"$WORK/coordinator-after.log" 2>&1 || true
  clog="$WORK/coordinator-after.log"
  check "coordinator logged hq's mission" grep -qF "[sec-hq]" "$clog"
  check "coordinator logged the one-shot mission" grep -qF "[demo-secure]" "$clog"
  check "coordinator logged nothing of the unsecured mission" test -z "$(grep -F "sec-open" "$clog" || true)"
  check "coordinator logged nothing of the hose robot's mission" test -z "$(grep -F "sec-hose" "$clog" || true)"
  check "coordinator still running" test "$(container_state "${FFRS_COMPOSE_PROJECT}_coordinator_1" | cut -d' ' -f1)" = running
}

p_secure_plan() {
  local rc=0 plog
  host_goal sec-hq --keystore "$KEYSTORE" --identity hq --id sec-goal-hq
  timeout 30 "$HOST_GOAL" --domain "$FFRS_DOMAIN" --x 262 --y 118 --yaw -90 --start 20,10,90 \
    --timeout 5 --id sec-goal-open >"$WORK/goal-sec-open.log" 2>&1 || rc=$?
  check "unsecured plan request: no status, exit 3 (exit $rc)" test "$rc" -eq 3
  "$CS" podman logs "${FFRS_COMPOSE_PROJECT}_planner_1" >"$WORK/planner-after.log" 2>&1 || true
  plog="$WORK/planner-after.log"
  check "planner logged hq's request" grep -qF "[sec-goal-hq]" "$plog"
  check "planner logged nothing of the unsecured request" test -z "$(grep -F "sec-goal-open" "$plog" || true)"
}

p_secure_down() {
  p_down
  check "deployment keystore $(SECURE_COPY) deleted" test ! -e "$(SECURE_COPY)"
}

mkdir -p "$WORK"
phase setup p_setup
phase lint p_lint
phase host-build p_host_build
phase image-build p_build
phase image-checks p_image
phase compose-up p_up
phase one-shot p_oneshot
phase host-mission p_host_mission
phase host-plan p_host_goal
phase compose-down p_down

if [ "${FFRS_TEST_SECURE:-1}" != 0 ]; then
  T_SECURE=$SECONDS
  export FFRS_COMPOSE_PROJECT=ffrstestsec
  export FFRS_DOMAIN=${FFRS_TEST_SECURE_DOMAIN:-88}
  WORK="$WORK/secure"
  mkdir -p "$WORK"
  phase secure-up p_secure_up
  phase secure-oneshot p_oneshot
  phase secure-checks p_secure_checks
  phase secure-mission p_secure_mission
  phase secure-plan p_secure_plan
  phase secure-down p_secure_down
fi
