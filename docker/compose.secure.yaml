# Secured variant of the compose deployment (DDS Security), an override of docker/compose.yaml:
#
#   scripts/make_keystore.sh --out docker/keystore        # once, on the host (openssl)
#   docker-compose -f docker/compose.yaml -f docker/compose.secure.yaml up
#
# Each service gets read-only only what its identity needs: the CA certificates (ca/), the
# signed governance and its own folder (cert.pem, key.pem, permissions.p7s). The CA private keys
# (KEYSTORE/private) are never mounted. key.pem is created mode 600: the container's user must
# own it (or run the containers as the keystore's owner). FFRS_KEYSTORE overrides the keystore
# folder (relative paths are relative to this file), FFRS_DOMAIN the DDS domain (default 0).
# The DDS network configuration (CYCLONEDDS_URI) of docker/compose.yaml is kept: security is
# carried by participant QoS properties, not by the XML.
# Untested here: written against the service names, paths and entrypoint agreed for
# docker/compose.yaml (map_pub, planner, coordinator, mission; /opt/ffrs/entrypoint.sh).

services:
  map_pub:
    command: ["map-pub", "/opt/ffrs/config/maps/petrochem.yaml", "--domain", "${FFRS_DOMAIN:-0}",
              "--keystore", "/opt/ffrs/keystore", "--identity", "hq"]
    volumes:
      - ${FFRS_KEYSTORE:-./keystore}/ca:/opt/ffrs/keystore/ca:ro
      - ${FFRS_KEYSTORE:-./keystore}/governance.p7s:/opt/ffrs/keystore/governance.p7s:ro
      - ${FFRS_KEYSTORE:-./keystore}/hq:/opt/ffrs/keystore/hq:ro

  planner:
    command: ["planner", "--config", "/opt/ffrs/config/security/planner.yaml",
              "--domain", "${FFRS_DOMAIN:-0}"]
    volumes:
      - ../config/security:/opt/ffrs/config/security:ro
      - ${FFRS_KEYSTORE:-./keystore}/ca:/opt/ffrs/keystore/ca:ro
      - ${FFRS_KEYSTORE:-./keystore}/governance.p7s:/opt/ffrs/keystore/governance.p7s:ro
      - ${FFRS_KEYSTORE:-./keystore}/planner:/opt/ffrs/keystore/planner:ro

  coordinator:
    command: ["coordinator", "--config", "/opt/ffrs/config/security/coordinator.yaml",
              "--domain", "${FFRS_DOMAIN:-0}"]
    volumes:
      - ../config/security:/opt/ffrs/config/security:ro
      - ${FFRS_KEYSTORE:-./keystore}/ca:/opt/ffrs/keystore/ca:ro
      - ${FFRS_KEYSTORE:-./keystore}/governance.p7s:/opt/ffrs/keystore/governance.p7s:ro
      - ${FFRS_KEYSTORE:-./keystore}/coordinator:/opt/ffrs/keystore/coordinator:ro

  mission:
    # headquarters sends the mission (only hq may publish ffrs/mission)
    command: ["mission", "--domain", "${FFRS_DOMAIN:-0}", "--shooter-pose", "12,14,0",
              "--hose-pose", "4,14,0", "--target", "120,15,0", "--source", "10,5",
              "--timeout", "60", "--keystore", "/opt/ffrs/keystore", "--identity", "hq"]
    volumes:
      - ${FFRS_KEYSTORE:-./keystore}/ca:/opt/ffrs/keystore/ca:ro
      - ${FFRS_KEYSTORE:-./keystore}/governance.p7s:/opt/ffrs/keystore/governance.p7s:ro
      - ${FFRS_KEYSTORE:-./keystore}/hq:/opt/ffrs/keystore/hq:ro
