#!/bin/sh
# Entry point of the ffrs image: /opt/ffrs/entrypoint.sh <component> [args...]
# Starts one named component with the DDS configuration chosen by the environment:
#   FFRS_DDS_CONFIG      Cyclone DDS XML (default /opt/ffrs/config/cyclonedds-loopback.xml),
#                        exported as CYCLONEDDS_URI=file://...
#   FFRS_FASTDDS_CONFIG  Fast DDS XML profiles (default /opt/ffrs/config/fastdds-loopback.xml),
#                        exported as FASTRTPS_DEFAULT_PROFILES_FILE
#   FFRS_DOMAIN          DDS domain id, passed as --domain N to the DDS components unless the
#                        arguments already carry --domain
#   FFRS_MAP             map for map-pub when no map file is given (default: the map built
#                        into the image, /opt/ffrs/install/share/ffrs_tools/maps/petrochem.yaml)
#   FFRS_MISSION_RETRIES mission only: re-send the mission this many times (1 s apart) while
#                        the coordinator answers "no map received yet" (start-up race; default 0)
#   FFRS_INSTALL         merged install folder (default /opt/ffrs/install; the host test of
#                        this script points it elsewhere)
set -eu

FFRS_INSTALL=${FFRS_INSTALL:-/opt/ffrs/install}
BIN="$FFRS_INSTALL/bin"
DEFAULT_MAP="$FFRS_INSTALL/share/ffrs_tools/maps/petrochem.yaml"

usage() {
  cat <<'USAGE'
usage: /opt/ffrs/entrypoint.sh <component> [args...]
components:
  planner        ffrs_planner         path planner over DDS   (--config /opt/ffrs/config/planner.yaml)
  coordinator    ffrs_coordinator     fleet coordinator       (--config /opt/ffrs/config/coordinator.yaml)
  map-pub        ffrs_map_pub         publishes a map on rt/map; without a map file: $FFRS_MAP
                                      or the map built into the image
  mission        ffrs_mission         sends one mission to the coordinator, waits for the outcome
  goal           ffrs_goal            sends one plan request to the planner, waits for the outcome
  echo           ffrs_echo            prints plan statuses and paths
  plan           ffrs_plan            plans one query offline (no DDS), writes CSV/SVG to --out
  bench          ffrs_bench           offline benchmark on a problem file
  mission-bench  ffrs_mission_bench   offline mission benchmark
  dds-bench      ffrs_dds_bench       planner latency benchmark over DDS
  fastdds-client ffrs_fastdds_client  Fast DDS interop client
  help           this list
Each component's own options: <component> --help.
environment: FFRS_DDS_CONFIG (Cyclone XML, default /opt/ffrs/config/cyclonedds-loopback.xml),
  FFRS_FASTDDS_CONFIG (Fast DDS XML, default /opt/ffrs/config/fastdds-loopback.xml),
  FFRS_DOMAIN (DDS domain id), FFRS_MAP (map-pub default map), FFRS_MISSION_RETRIES.
USAGE
}

die() {
  echo "ffrs entrypoint: $*" >&2
  exit 2
}

if [ $# -eq 0 ]; then
  usage
  exit 2
fi
component=$1
shift

# component -> executable, and whether it speaks DDS (gets --domain from FFRS_DOMAIN).
dds=1
case "$component" in
  planner) exe=ffrs_planner ;;
  coordinator) exe=ffrs_coordinator ;;
  map-pub) exe=ffrs_map_pub ;;
  mission) exe=ffrs_mission ;;
  goal) exe=ffrs_goal ;;
  echo) exe=ffrs_echo ;;
  dds-bench) exe=ffrs_dds_bench ;;
  fastdds-client) exe=ffrs_fastdds_client ;;
  plan) exe=ffrs_plan dds=0 ;;
  bench) exe=ffrs_bench dds=0 ;;
  mission-bench) exe=ffrs_mission_bench dds=0 ;;
  help | -h | --help)
    usage
    exit 0
    ;;
  *)
    usage >&2
    die "unknown component '$component'"
    ;;
esac
[ -x "$BIN/$exe" ] || die "$exe is not installed in $BIN"

if [ "$dds" -eq 1 ]; then
  cfg=${FFRS_DDS_CONFIG:-/opt/ffrs/config/cyclonedds-loopback.xml}
  [ -r "$cfg" ] || die "FFRS_DDS_CONFIG=$cfg: no such readable file (mount the config folder?)"
  export CYCLONEDDS_URI="file://$cfg"
  fcfg=${FFRS_FASTDDS_CONFIG:-/opt/ffrs/config/fastdds-loopback.xml}
  [ -r "$fcfg" ] || die "FFRS_FASTDDS_CONFIG=$fcfg: no such readable file"
  export FASTRTPS_DEFAULT_PROFILES_FILE="$fcfg"
  domain_msg="from the arguments/config"
  if [ -n "${FFRS_DOMAIN:-}" ]; then
    case "$FFRS_DOMAIN" in
      *[!0-9]*) die "FFRS_DOMAIN='$FFRS_DOMAIN' is not a domain id (0-232)" ;;
    esac
    [ "$FFRS_DOMAIN" -le 232 ] || die "FFRS_DOMAIN=$FFRS_DOMAIN is out of range (0-232)"
    has_domain=0
    for a in "$@"; do
      case "$a" in --domain | --domain=*) has_domain=1 ;; esac
    done
    if [ "$has_domain" -eq 0 ]; then
      set -- --domain "$FFRS_DOMAIN" "$@"
      domain_msg=$FFRS_DOMAIN
    fi
  fi
  echo "ffrs entrypoint: $component ($exe), CYCLONEDDS_URI=$CYCLONEDDS_URI, domain $domain_msg" >&2
fi

case "$component" in
  map-pub)
    # A map file is the first argument that is not an option; without one, use the default.
    has_map=0
    skip=0
    for a in "$@"; do
      if [ "$skip" -eq 1 ]; then
        skip=0
        continue
      fi
      case "$a" in
        --domain | --prefix | --topic | --frame | --exit-after | --keystore | --identity) skip=1 ;;
        -*) ;;
        *) has_map=1 ;;
      esac
    done
    if [ "$has_map" -eq 0 ]; then
      map=${FFRS_MAP:-$DEFAULT_MAP}
      [ -r "$map" ] || die "map file $map not readable"
      set -- "$map" "$@"
    fi
    ;;
  mission)
    retries=${FFRS_MISSION_RETRIES:-0}
    case "$retries" in *[!0-9]* | '') die "FFRS_MISSION_RETRIES='$retries' is not a count" ;; esac
    if [ "$retries" -gt 0 ]; then
      out=$(mktemp)
      attempt=0
      while :; do
        rc=0
        "$BIN/$exe" "$@" >"$out" 2>&1 || rc=$?
        cat "$out"
        if [ "$rc" -eq 1 ] && grep -q "no map received yet" "$out" && [ "$attempt" -lt "$retries" ]; then
          attempt=$((attempt + 1))
          echo "ffrs entrypoint: coordinator has no map yet, retry $attempt of $retries in 1 s" >&2
          sleep 1
          continue
        fi
        rm -f "$out"
        exit "$rc"
      done
    fi
    ;;
esac

exec "$BIN/$exe" "$@"
