cmake_minimum_required(VERSION 3.16)
project(ffrs_fleet VERSION 0.1.0 LANGUAGES CXX)

find_package(ffrs_cmake REQUIRED)
ffrs_package(DEPENDS CLI11)
find_package(ffrs_coordinator REQUIRED)
find_package(ffrs_dds REQUIRED)
find_package(ffrs_io REQUIRED)

add_library(ffrs_fleet src/coordinator_config.cpp src/coordinator_node.cpp src/mission_intake.cpp
  src/state_store.cpp)
target_compile_features(ffrs_fleet PUBLIC cxx_std_17)
target_include_directories(ffrs_fleet PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ffrs_fleet PUBLIC ffrs_coordinator::ffrs_coordinator ffrs_dds::ffrs_dds)

add_executable(ffrs_coordinator src/ffrs_coordinator.cpp)
target_link_libraries(ffrs_coordinator PRIVATE ffrs_fleet)
add_executable(ffrs_mission src/ffrs_mission.cpp src/mission_report.cpp)
target_link_libraries(ffrs_mission PRIVATE ffrs_dds::ffrs_dds ffrs_io::ffrs_io CLI11::CLI11)
add_executable(ffrs_scenario src/ffrs_scenario.cpp src/mission_report.cpp)
target_link_libraries(ffrs_scenario PRIVATE ffrs_dds::ffrs_dds ffrs_io::ffrs_io CLI11::CLI11)
ffrs_warnings(ffrs_fleet ffrs_coordinator ffrs_mission ffrs_scenario)
set_target_properties(ffrs_coordinator ffrs_mission ffrs_scenario PROPERTIES
  INSTALL_RPATH_USE_LINK_PATH ON)
install(TARGETS ffrs_coordinator ffrs_mission ffrs_scenario RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# ---- tests
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(ffrs_fleet_tests
    test/test_coordinator_config.cpp
    test/test_mission_intake.cpp
    test/test_mission_report.cpp
    test/test_state_store.cpp
    src/mission_report.cpp
  )
  target_compile_definitions(ffrs_fleet_tests PRIVATE
    FFRS_FLEET_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../config")
  target_link_libraries(ffrs_fleet_tests PRIVATE ffrs_fleet ffrs_io::ffrs_io GTest::gtest_main)
  ffrs_warnings(ffrs_fleet_tests)
  gtest_discover_tests(ffrs_fleet_tests DISCOVERY_TIMEOUT 60)
endif()
