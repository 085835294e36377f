# ffrs deployment: map publisher (the map built into the image), planner, fleet coordinator and
# a one-shot demo mission. Host networking; DDS stays on loopback unless FFRS_DDS_CONFIG names
# another configuration (docker/README.md: "In the field").
#   scripts/containers.sh up     (podman system service + docker-compose, see docker/README.md)
# Environment (all optional):
#   FFRS_DOMAIN       DDS domain id of every service (default 0)
#   FFRS_DDS_CONFIG   Cyclone DDS XML inside the container (default: loopback only)
#   FFRS_FASTDDS_CONFIG  Fast DDS XML profiles inside the container (default: loopback only)
#   FFRS_CONFIG_DIR   host folder mounted read-only at /opt/ffrs/config (default: ../config)
#   FFRS_IMAGE        image (default localhost/ffrs:latest)
# DDS Security: docker/compose.secure.yaml overrides these services (separate file).

x-ffrs: &ffrs
  image: ${FFRS_IMAGE:-localhost/ffrs:latest}
  network_mode: host
  environment:
    FFRS_DOMAIN: "${FFRS_DOMAIN:-0}"
    FFRS_DDS_CONFIG: "${FFRS_DDS_CONFIG:-/opt/ffrs/config/cyclonedds-loopback.xml}"
    FFRS_FASTDDS_CONFIG: "${FFRS_FASTDDS_CONFIG:-/opt/ffrs/config/fastdds-loopback.xml}"
  volumes:
    - "${FFRS_CONFIG_DIR:-../config}:/opt/ffrs/config:ro"
  stop_grace_period: 10s

services:
  map_pub:
    <<: *ffrs
    command: ["map-pub"]
    restart: unless-stopped

  planner:
    <<: *ffrs
    command: ["planner", "--config", "/opt/ffrs/config/planner.yaml"]
    restart: unless-stopped

  coordinator:
    <<: *ffrs
    command: ["coordinator", "--config", "/opt/ffrs/config/coordinator.yaml"]
    restart: unless-stopped

  # One-shot: sends the README's demo mission (shooter in the staging yard, target on the road
  # at (120, 15) facing east, water source at (10, 5)) and exits 0 when it is planned,
  # 1 when rejected, 3 on timeout.
  mission:
    <<: *ffrs
    command: ["mission", "--id", "demo", "--shooter-pose", "12,14,0", "--hose-pose", "4,14,0",
              "--target", "120,15,0", "--source", "10,5", "--timeout", "60"]
    environment:
      FFRS_DOMAIN: "${FFRS_DOMAIN:-0}"
      FFRS_DDS_CONFIG: "${FFRS_DDS_CONFIG:-/opt/ffrs/config/cyclonedds-loopback.xml}"
      FFRS_FASTDDS_CONFIG: "${FFRS_FASTDDS_CONFIG:-/opt/ffrs/config/fastdds-loopback.xml}"
      FFRS_MISSION_RETRIES: "10"
    depends_on: [map_pub, coordinator]
    restart: "no"
