cmake_minimum_required(VERSION 3.16)
project(ffrs_system_tests LANGUAGES CXX)

find_package(ffrs_cmake REQUIRED)
include(CTest)
if(NOT BUILD_TESTING)
  return()
endif()

find_package(ffrs_dds REQUIRED)
find_package(ffrs_bridge REQUIRED)  # its executable is tested (tests_bridge.cmake)
find_package(GTest REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
include(GoogleTest)

get_filename_component(FFRS_REPO ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
# Executables of the packages under test, found through their installed CMake configs.
find_program(FFRS_PLANNER ffrs_planner HINTS ${ffrs_dds_DIR}/../../../bin REQUIRED NO_DEFAULT_PATH)
get_filename_component(FFRS_DDS_BIN ${FFRS_PLANNER} DIRECTORY)
find_program(FFRS_COORDINATOR ffrs_coordinator
  HINTS ${FFRS_DDS_BIN}/../../ffrs_fleet/bin REQUIRED NO_DEFAULT_PATH)
get_filename_component(FFRS_FLEET_BIN ${FFRS_COORDINATOR} DIRECTORY)
find_program(FFRS_FASTDDS_CLIENT ffrs_fastdds_client
  HINTS ${FFRS_DDS_BIN}/../../ffrs_fastdds_client/bin ${FFRS_DDS_BIN})

# Every test keeps DDS on loopback and uses its own domain id.
set(FFRS_ENV
  "CYCLONEDDS_URI=file://${FFRS_REPO}/config/cyclonedds-loopback.xml"
  "FASTRTPS_DEFAULT_PROFILES_FILE=${FFRS_REPO}/config/fastdds-loopback.xml")

add_executable(test_planner_input test_planner_input.cpp)
target_compile_definitions(test_planner_input PRIVATE
  FFRS_PLANNER_EXE="${FFRS_PLANNER}" FFRS_REPO_DIR="${FFRS_REPO}")
target_link_libraries(test_planner_input PRIVATE ffrs_dds::ffrs_dds GTest::gtest_main)
ffrs_warnings(test_planner_input)
add_test(NAME planner_input COMMAND test_planner_input)
set_tests_properties(planner_input PROPERTIES ENVIRONMENT "${FFRS_ENV};FFRS_TEST_DOMAIN=41" TIMEOUT 180)

add_test(NAME planner_processes
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_processes.py
    --bin ${FFRS_DDS_BIN} --repo ${FFRS_REPO} --fastdds-client "${FFRS_FASTDDS_CLIENT}"
    --work ${CMAKE_CURRENT_BINARY_DIR}/processes --domain 42)
set_tests_properties(planner_processes PROPERTIES ENVIRONMENT "${FFRS_ENV}" TIMEOUT 300)

# The README's topic table is the code's (ffrs_topics): names, DDS types and QoS.
add_test(NAME topic_table
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_topic_table.py
    --dds-bin ${FFRS_DDS_BIN} --readme ${FFRS_REPO}/README.md)
set_tests_properties(topic_table PROPERTIES TIMEOUT 60)

add_test(NAME coordinator_mission
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_mission.py
    --bin ${FFRS_FLEET_BIN} --dds-bin ${FFRS_DDS_BIN} --repo ${FFRS_REPO}
    --work ${CMAKE_CURRENT_BINARY_DIR}/mission --domain 43)
set_tests_properties(coordinator_mission PROPERTIES ENVIRONMENT "${FFRS_ENV}" TIMEOUT 300)

# Further system tests, one file per topic (security, faults, load, containers, ...).
file(GLOB FFRS_EXTRA_TEST_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests_*.cmake)
list(SORT FFRS_EXTRA_TEST_FILES)
foreach(f ${FFRS_EXTRA_TEST_FILES})
  include(${f})
endforeach()

# `ctest -j` (scripts/test.sh runs two tests at a time) starts the tests with the highest COST
# first when it has no timings of an earlier run (a clean build): the longest tests [s, Release
# and sanitizer builds], so that none of them starts last and runs on alone.
foreach(entry load_and_limits:90 zones_planner:60 faults_coordinator_kills:60 security:55
        fire_mission_rules:50 containers_entrypoint:25 bridge_foxglove:20 bridge_security:20)
  string(REPLACE ":" ";" kv ${entry})
  list(GET kv 0 name)
  list(GET kv 1 cost)
  if(TEST ${name})
    set_tests_properties(${name} PROPERTIES COST ${cost})
  endif()
endforeach()
