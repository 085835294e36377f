# ffrs_bridge, the Foxglove WebSocket bridge, tested with Foxglove's own npm client
# (@foxglove/ws-protocol, @foxglove/rosmsg2-serialization): domain 75, WebSocket ports
# 18765-18766 on loopback. The npm packages (bridge_client/package-lock.json) are installed
# into the build folder by the bridge_client_npm fixture (npm ci, again when the lock changes).
set(FFRS_BRIDGE_CLIENT_DIR ${CMAKE_CURRENT_BINARY_DIR}/bridge_client)
set(FFRS_BRIDGE_CLIENT_SRC ${CMAKE_CURRENT_SOURCE_DIR}/bridge_client)
add_test(NAME bridge_client_npm
  COMMAND sh -c "mkdir -p '${FFRS_BRIDGE_CLIENT_DIR}' && cp '${FFRS_BRIDGE_CLIENT_SRC}/package.json' '${FFRS_BRIDGE_CLIENT_SRC}/package-lock.json' '${FFRS_BRIDGE_CLIENT_SRC}/client.mjs' '${FFRS_BRIDGE_CLIENT_DIR}/' && cd '${FFRS_BRIDGE_CLIENT_DIR}' && { cmp -s package-lock.json .installed-lock || { npm ci --no-audit --no-fund && cp package-lock.json .installed-lock; }; }")
set_tests_properties(bridge_client_npm PROPERTIES FIXTURES_SETUP bridge_client TIMEOUT 300)
# The bridge is installed beside the other packages (install/ffrs_bridge/bin).
find_program(FFRS_BRIDGE_EXE ffrs_bridge HINTS ${ffrs_bridge_DIR}/../../../bin ${FFRS_DDS_BIN}/../../ffrs_bridge/bin
  REQUIRED NO_DEFAULT_PATH)
add_test(NAME bridge_foxglove
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_bridge.py
    --dds-bin ${FFRS_DDS_BIN} --fleet-bin ${FFRS_FLEET_BIN} --bridge ${FFRS_BRIDGE_EXE} --client ${FFRS_BRIDGE_CLIENT_DIR}/client.mjs
    --work ${CMAKE_CURRENT_BINARY_DIR}/bridge --domain 75 --port 18765)
set_tests_properties(bridge_foxglove PROPERTIES ENVIRONMENT "${FFRS_ENV}" TIMEOUT 300
  FIXTURES_REQUIRED bridge_client)
# The bridge with DDS Security: a viewer identity cannot enable publishing; hq can. Domain 76,
# WebSocket ports 18767-18769.
add_test(NAME bridge_security
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_bridge_security.py
    --dds-bin ${FFRS_DDS_BIN} --bridge ${FFRS_BRIDGE_EXE} --client ${FFRS_BRIDGE_CLIENT_DIR}/client.mjs
    --repo ${FFRS_REPO} --work ${CMAKE_CURRENT_BINARY_DIR}/bridge_security --domain 76 --port 18767)
set_tests_properties(bridge_security PROPERTIES ENVIRONMENT "${FFRS_ENV}" TIMEOUT 300
  FIXTURES_REQUIRED bridge_client)
# The benchmark tool's short runs (figures printed, targets not asserted here: the full runs
# are benchmark commands, docs/bridge.md). Clients: 4 reading, 1 never reading, 1 dropping its
# connection, 150 paths in 6 s: every reading client and a DDS reader must get every path and
# the bridge must stop cleanly. Latency: every path reaches the client. Domains 77 and 78,
# ports 18773-18774.
find_program(FFRS_BRIDGE_BENCH_EXE ffrs_bridge_bench HINTS ${ffrs_bridge_DIR}/../../../bin
  ${FFRS_DDS_BIN}/../../ffrs_bridge/bin REQUIRED NO_DEFAULT_PATH)
add_test(NAME bridge_bench_clients
  COMMAND ${FFRS_BRIDGE_BENCH_EXE} --mode clients --bridge ${FFRS_BRIDGE_EXE} --domain 77
    --port 18773 --clients 4 --slow 1 --vanish 1 --plans 150 --duration 6
    --bridge-log ${CMAKE_CURRENT_BINARY_DIR}/bridge_bench_clients.log
    --json ${CMAKE_CURRENT_BINARY_DIR}/bridge_bench_clients.json)
add_test(NAME bridge_bench_latency
  COMMAND ${FFRS_BRIDGE_BENCH_EXE} --mode latency --bridge ${FFRS_BRIDGE_EXE} --domain 78
    --port 18774 --maps 5 --paths 100
    --bridge-log ${CMAKE_CURRENT_BINARY_DIR}/bridge_bench_latency.log
    --json ${CMAKE_CURRENT_BINARY_DIR}/bridge_bench_latency.json)
set_tests_properties(bridge_bench_clients bridge_bench_latency PROPERTIES
  ENVIRONMENT "${FFRS_ENV}" TIMEOUT 120)
# The Foxglove layout of the repository shows bridge channels and publishes where it accepts.
add_test(NAME foxglove_layout
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_foxglove_layout.py
    ${FFRS_REPO}/config/foxglove/ffrs_layout.json)
