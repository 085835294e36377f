# Cold start: a goal, a plan request or a mission that arrives before the map is held for the
# component's dds.map_wait and then planned; Cyclone and Fast DDS map publishers. Domain 45.
add_test(NAME cold_start
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_cold_start.py
    --bin ${FFRS_DDS_BIN} --fleet-bin ${FFRS_FLEET_BIN} --fastdds-client "${FFRS_FASTDDS_CLIENT}"
    --repo ${FFRS_REPO} --work ${CMAKE_CURRENT_BINARY_DIR}/cold_start --domain 45)
set_tests_properties(cold_start PROPERTIES ENVIRONMENT "${FFRS_ENV}" TIMEOUT 240)
