# Fleet coordination (test_fleet.py), DDS domains 83 and 84: three pairs, two fires at once, a road
# blocked across an active route and a third fire, played by ffrs_scenario against the real
# coordinator; then a coordinator restart on its state file.
add_test(NAME fleet_scenario
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_fleet.py
    --fleet-bin ${FFRS_FLEET_BIN} --dds-bin ${FFRS_DDS_BIN} --repo ${FFRS_REPO}
    --work ${CMAKE_CURRENT_BINARY_DIR}/fleet_scenario --domain 83)
set_tests_properties(fleet_scenario PROPERTIES ENVIRONMENT "${FFRS_ENV}" TIMEOUT 300)
# The same with the robots' poses as PoseWithCovarianceStamped (fleet.pose_type).
add_test(NAME fleet_scenario_covariance
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_fleet.py --pose-with-covariance
    --fleet-bin ${FFRS_FLEET_BIN} --dds-bin ${FFRS_DDS_BIN} --repo ${FFRS_REPO}
    --work ${CMAKE_CURRENT_BINARY_DIR}/fleet_scenario_covariance --domain 84)
set_tests_properties(fleet_scenario_covariance PROPERTIES ENVIRONMENT "${FFRS_ENV}" TIMEOUT 300)
