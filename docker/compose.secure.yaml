# Secured variant of the compose deployment (DDS Security), an override of docker/compose.yaml:
#
#   scripts/make_keystore.sh --out KEYSTORE                  # once, on the host (openssl)
#   scripts/containers.sh up --secure KEYSTORE               # or FFRS_SECURE_KEYSTORE=KEYSTORE
#
# containers.sh makes a deployment copy of KEYSTORE in its state folder and sets FFRS_KEYSTORE
# to it: the CA certificates, the signed governance and the hq, planner and coordinator
# identities, each key.pem owned by the image's user (uid 10001), mode 400; KEYSTORE/private
# (the CA private keys) is never copied. Each service mounts read-only only ca/, governance.p7s
# and its own identity folder at /opt/ffrs/keystore. With another engine:
#   FFRS_KEYSTORE=/abs/copy docker compose -f docker/compose.yaml -f docker/compose.secure.yaml up
# where the copy's key.pem files are readable by uid 10001 (make_keystore.sh writes them 600 for
# its own user). FFRS_DOMAIN (docker/compose.yaml; the entry point passes it as --domain): DDS
# domain, default 0; make_keystore.sh's governance and permissions cover 0-230.
# The DDS network configuration (CYCLONEDDS_URI, FFRS_DDS_CONFIG) of docker/compose.yaml is
# kept: security is carried by participant QoS properties, not by the XML. planner and
# coordinator read config/security/{planner,coordinator}.yaml of the mounted config folder.

services:
  map_pub:
    # the map built into the image, as in docker/compose.yaml; headquarters publishes it
    command: ["map-pub", "--keystore", "/opt/ffrs/keystore", "--identity", "hq"]
    volumes:
      - "${FFRS_KEYSTORE:?FFRS_KEYSTORE: keystore deployment copy (scripts/containers.sh up --secure KEYSTORE)}/ca:/opt/ffrs/keystore/ca:ro"
      - "${FFRS_KEYSTORE}/governance.p7s:/opt/ffrs/keystore/governance.p7s:ro"
      - "${FFRS_KEYSTORE}/hq:/opt/ffrs/keystore/hq:ro"

  planner:
    command: ["planner", "--config", "/opt/ffrs/config/security/planner.yaml"]
    volumes:
      - "${FFRS_KEYSTORE}/ca:/opt/ffrs/keystore/ca:ro"
      - "${FFRS_KEYSTORE}/governance.p7s:/opt/ffrs/keystore/governance.p7s:ro"
      - "${FFRS_KEYSTORE}/planner:/opt/ffrs/keystore/planner:ro"

  coordinator:
    command: ["coordinator", "--config", "/opt/ffrs/config/security/coordinator.yaml"]
    volumes:
      - "${FFRS_KEYSTORE}/ca:/opt/ffrs/keystore/ca:ro"
      - "${FFRS_KEYSTORE}/governance.p7s:/opt/ffrs/keystore/governance.p7s:ro"
      - "${FFRS_KEYSTORE}/coordinator:/opt/ffrs/keystore/coordinator:ro"

  mission:
    # headquarters sends the demo mission (only hq may publish ffrs/mission)
    command: ["mission", "--id", "demo-secure",
              "--shooter-pose", "12,14,0", "--hose-pose", "4,14,0", "--target", "120,15,0",
              "--source", "10,5", "--timeout", "60",
              "--keystore", "/opt/ffrs/keystore", "--identity", "hq"]
    volumes:
      - "${FFRS_KEYSTORE}/ca:/opt/ffrs/keystore/ca:ro"
      - "${FFRS_KEYSTORE}/governance.p7s:/opt/ffrs/keystore/governance.p7s:ro"
      - "${FFRS_KEYSTORE}/hq:/opt/ffrs/keystore/hq:ro"
