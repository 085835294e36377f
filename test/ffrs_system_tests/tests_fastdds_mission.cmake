# Missions from Fast DDS: the real ffrs_coordinator (Cyclone DDS) and ffrs_map_pub with
# ffrs_fastdds_client --mission on loopback (domain 44, own topic prefixes).
add_test(NAME fastdds_mission
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_fastdds_mission.py
    --client "${FFRS_FASTDDS_CLIENT}" --fleet-bin ${FFRS_FLEET_BIN} --dds-bin ${FFRS_DDS_BIN}
    --repo ${FFRS_REPO} --work ${CMAKE_CURRENT_BINARY_DIR}/fastdds_mission --domain 44)
set_tests_properties(fastdds_mission PROPERTIES ENVIRONMENT "${FFRS_ENV}" TIMEOUT 240)
