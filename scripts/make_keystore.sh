#!/usr/bin/env bash
# Creates a DDS Security keystore for ffrs with openssl (OMG DDS Security 1.1, builtin plugins
# of Cyclone DDS and Fast DDS):
#   DIR/ca/identity_ca.pem, DIR/ca/permissions_ca.pem      the two CA certificates (public)
#   DIR/private/{identity,permissions}_ca_key.pem           the CA private keys (keep offline;
#                                                           never mount them into a component)
#   DIR/governance.xml, DIR/governance.p7s                  domain rules (signed)
#   DIR/<name>/{cert.pem,key.pem,permissions.xml,permissions.p7s}  one per identity
# Identities: hq, planner, coordinator, shooter, hose, bridge (--identities to change).
# Governance: authentication and access control required (no unauthenticated participants),
# discovery, liveliness, metadata and data ENCRYPTed (AES-GCM), read and write access control on
# every topic. Permissions (default DENY), least privilege: only hq publishes the map, goals,
# the planner's robot pose (initialpose), plan requests, missions and the hazard zones (and, as
# the operator, the robots' poses), which the planner and the coordinator read; only the planner
# publishes rt/plan and its status; only the coordinator publishes the robots' routes, the
# schedule and mission statuses; a robot publishes only its own <robot>/pose; the Foxglove
# bridge (a viewer) reads everything and publishes only its markers and map frame.
# Topics are granted as exact names rt/<prefix><name> (--prefix, default none: the deployed
# names), so that no wildcard lets one role write another's topic.
# Keys: EC prime256v1; documents signed with `openssl smime -sign -text`.
# Idempotent for the packages it needs (openssl): installs them when missing (apt-get).
set -euo pipefail

usage() {
  cat >&2 <<USAGE
usage: make_keystore.sh --out DIR [--identities "hq planner coordinator shooter hose bridge"]
                        [--org NAME] [--days N] [--domains MIN-MAX] [--prefix P] [--force]
  --out DIR        keystore folder (created; refuses to overwrite an existing keystore
                   unless --force)
  --identities L   space-separated identity names (letters, digits, '_', '-')
  --org NAME       O= of every subject (default ffrs)
  --days N         validity of certificates and permissions (default 365)
  --domains A-B    DDS domain ids the governance and permissions cover (default 0-230:
                   Cyclone's security parser accepts no id above 230)
  --prefix P       the components' dds.topic_prefix (topics rt/P<name>; default none)
USAGE
}

OUT="" IDS="hq planner coordinator shooter hose bridge" ORG="ffrs" DAYS=365 DOMAINS="0-230" FORCE=0
PREFIX=""
while [ $# -gt 0 ]; do
  case "$1" in
    --out) OUT="${2:-}"; shift 2 ;;
    --identities) IDS="${2:-}"; shift 2 ;;
    --org) ORG="${2:-}"; shift 2 ;;
    --days) DAYS="${2:-}"; shift 2 ;;
    --domains) DOMAINS="${2:-}"; shift 2 ;;
    --prefix) PREFIX="${2:-}"; shift 2 ;;
    --force) FORCE=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "make_keystore: unknown argument '$1'" >&2; usage; exit 2 ;;
  esac
done
[ -n "$OUT" ] || { echo "make_keystore: --out DIR is required" >&2; usage; exit 2; }
[[ "$DAYS" =~ ^[1-9][0-9]*$ ]] || { echo "make_keystore: --days must be a positive integer" >&2; exit 2; }
[[ "$DOMAINS" =~ ^([0-9]+)-([0-9]+)$ ]] || { echo "make_keystore: --domains must be MIN-MAX" >&2; exit 2; }
DMIN="${BASH_REMATCH[1]}" DMAX="${BASH_REMATCH[2]}"
{ [ "$DMIN" -le "$DMAX" ] && [ "$DMAX" -le 230 ]; } || { echo "make_keystore: --domains must be within 0-230 (Cyclone DDS Security), MIN <= MAX" >&2; exit 2; }
[[ "$ORG" =~ ^[A-Za-z0-9_-]+$ ]] || { echo "make_keystore: --org: letters, digits, '_', '-' only" >&2; exit 2; }
[[ -z "$PREFIX" || "$PREFIX" =~ ^[A-Za-z0-9_][A-Za-z0-9_/]*/$ ]] || { echo "make_keystore: --prefix: letters, digits, '_' and '/', ending in '/'" >&2; exit 2; }
for id in $IDS; do
  [[ "$id" =~ ^[A-Za-z0-9_-]+$ ]] || { echo "make_keystore: bad identity name '$id'" >&2; exit 2; }
done

# openssl (Debian package of the same name), installed only when missing.
if ! command -v openssl >/dev/null 2>&1; then
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  echo "make_keystore: installing openssl" >&2
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends openssl
fi

if [ -e "$OUT/governance.p7s" ] && [ "$FORCE" -ne 1 ]; then
  echo "make_keystore: $OUT already holds a keystore (use --force to replace it)" >&2
  exit 2
fi
mkdir -p "$OUT/ca" "$OUT/private"
chmod 700 "$OUT/private"
OUT="$(cd "$OUT" && pwd)"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
umask 077

subject() { echo "/C=NL/O=$ORG/CN=$1"; }       # openssl form
dds_subject() { echo "C=NL,O=$ORG,CN=$1"; }    # as written in permissions (no spaces)

genkey() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -out "$1" 2>/dev/null; }

make_ca() {  # name key cert
  genkey "$2"
  openssl req -x509 -new -key "$2" -sha256 -days "$DAYS" -subj "$(subject "$1")" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" \
    -out "$3"
}
make_ca "${ORG}_identity_ca" "$OUT/private/identity_ca_key.pem" "$OUT/ca/identity_ca.pem"
make_ca "${ORG}_permissions_ca" "$OUT/private/permissions_ca_key.pem" "$OUT/ca/permissions_ca.pem"
chmod 644 "$OUT/ca/identity_ca.pem" "$OUT/ca/permissions_ca.pem"

sign() {  # in out
  openssl smime -sign -text -in "$1" -out "$2" -signer "$OUT/ca/permissions_ca.pem" \
    -inkey "$OUT/private/permissions_ca_key.pem"
  chmod 644 "$2"
}

# Topic names: rt/<prefix><name>, exactly (a '*' in a name is a subscription pattern).
topics() {
  for t in "$@"; do
    printf '          <topic>rt/%s%s</topic>\n' "$PREFIX" "$t"
  done
}

cat > "$OUT/governance.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<!-- ffrs governance: authenticated participants only; discovery, liveliness and data encrypted;
     read and write access control on every topic. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>$DMIN</min><max>$DMAX</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML
chmod 644 "$OUT/governance.xml"
sign "$OUT/governance.xml" "$OUT/governance.p7s"

# What each role may publish and subscribe (topic names without rt/ and prefix).
PLANNER_IN="map goal_pose initialpose ffrs/plan_request ffrs/hazard_zones"
PLANNER_OUT="plan ffrs/plan_status"
COORD_IN="ffrs/mission map shooter/pose hose/pose ffrs/hazard_zones"
COORD_OUT="ffrs/mission_status ffrs/schedule shooter/plan hose/plan hose/rollback_plan hose/laid_hose"
HQ_OUT="map goal_pose initialpose ffrs/plan_request ffrs/mission ffrs/hazard_zones markers tf_static"
# The Foxglove bridge (ffrs_bridge) as a viewer: reads everything, writes only its markers and
# the static map frame, may not command (a bridge that forwards goals and fires runs as hq).
BRIDGE_OUT="markers tf_static"
for id in $IDS; do  # the operator may also set a robot's pose (simulation, a manual fix)
  case "$id" in hq|planner|coordinator|bridge) ;; *) HQ_OUT="$HQ_OUT $id/pose" ;; esac
done

rules_for() {  # name -> publish list | subscribe list ("*" = every topic)
  case "$1" in
    hq) PUB="$HQ_OUT"; SUB="*" ;;
    planner) PUB="$PLANNER_OUT"; SUB="$PLANNER_IN */pose" ;;
    coordinator) PUB="$COORD_OUT"; SUB="$COORD_IN" ;;
    bridge) PUB="$BRIDGE_OUT"; SUB="*" ;;
    *) # a robot: its own pose only; reads the map, the plans and routes of the fleet, the
       # schedule and the statuses.
      PUB="$1/pose"
      SUB="map plan $1/* */plan */rollback_plan */laid_hose ffrs/schedule ffrs/plan_status ffrs/mission_status" ;;
  esac
}

now_utc() { date -u -d "$1" +%Y-%m-%dT%H:%M:%S; }
NOT_BEFORE="$(now_utc '-1 day')"
NOT_AFTER="$(now_utc "+$DAYS days")"

for id in $IDS; do
  d="$OUT/$id"
  mkdir -p "$d"
  chmod 755 "$d"
  genkey "$d/key.pem"
  openssl req -new -key "$d/key.pem" -subj "$(subject "$id")" -out "$TMP/$id.csr"
  openssl x509 -req -in "$TMP/$id.csr" -CA "$OUT/ca/identity_ca.pem" \
    -CAkey "$OUT/private/identity_ca_key.pem" -set_serial "0x$(openssl rand -hex 8)" \
    -days "$DAYS" -sha256 -out "$d/cert.pem" 2>/dev/null
  chmod 644 "$d/cert.pem"
  rules_for "$id"
  {
    cat <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="${id}_grant">
      <subject_name>$(dds_subject "$id")</subject_name>
      <validity><not_before>$NOT_BEFORE</not_before><not_after>$NOT_AFTER</not_after></validity>
      <allow_rule>
        <domains><id_range><min>$DMIN</min><max>$DMAX</max></id_range></domains>
        <publish>
          <topics>
XML
    # shellcheck disable=SC2086
    set -f; topics $PUB; set +f
    cat <<XML
          </topics>
        </publish>
        <subscribe>
          <topics>
XML
    if [ "$SUB" = "*" ]; then
      echo "          <topic>*</topic>"
    else
      # shellcheck disable=SC2086
      set -f; topics $SUB; set +f
    fi
    cat <<XML
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
  } > "$d/permissions.xml"
  chmod 644 "$d/permissions.xml"
  sign "$d/permissions.xml" "$d/permissions.p7s"
  chmod 600 "$d/key.pem"
done
echo "make_keystore: keystore in $OUT (identities: $IDS)"
