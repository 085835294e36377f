cmake_minimum_required(VERSION 3.16)
project(ffrs_coordinator VERSION 0.1.0 LANGUAGES CXX)

# DDS-free core of the fleet coordinator: paired routes, following schedule, hose
# rollback and laid-hose checks. The coordinator node links this library.

find_package(ffrs_cmake REQUIRED)
ffrs_package(DEPENDS CLI11)
find_package(ffrs_core REQUIRED)
find_package(ffrs_io REQUIRED)

add_library(ffrs_coordinator
  src/fire.cpp
  src/fire_choice.cpp
  src/fleet.cpp
  src/geometry.cpp
  src/hose.cpp
  src/hose_route.cpp
  src/mission_planner.cpp
  src/rollback.cpp
  src/schedule.cpp
)
add_library(ffrs_coordinator::ffrs_coordinator ALIAS ffrs_coordinator)
target_compile_features(ffrs_coordinator PUBLIC cxx_std_17)
set_target_properties(ffrs_coordinator PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(ffrs_coordinator PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ffrs_coordinator
  PUBLIC ffrs_core::ffrs_core ffrs_io::ffrs_io)
ffrs_warnings(ffrs_coordinator)

# ---- install + exported CMake package
#      (find_package(ffrs_coordinator) -> ffrs_coordinator::ffrs_coordinator)
ffrs_export_package(TARGETS ffrs_coordinator INCLUDE_DIR include DEPENDENCIES ffrs_core ffrs_io)

# ---- tests
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  set(FFRS_COORDINATOR_MAP "${CMAKE_CURRENT_SOURCE_DIR}/../../config/maps/petrochem.yaml")
  add_executable(ffrs_coordinator_tests
    test/test_fire.cpp
    test/test_fleet.cpp
    test/test_geometry.cpp
    test/test_hose.cpp
    test/test_mission_planner.cpp
    test/test_schedule.cpp
  )
  target_compile_definitions(ffrs_coordinator_tests PRIVATE
    FFRS_COORDINATOR_TEST_MAP="${FFRS_COORDINATOR_MAP}")
  target_link_libraries(ffrs_coordinator_tests PRIVATE ffrs_coordinator GTest::gtest_main)
  ffrs_warnings(ffrs_coordinator_tests)
  gtest_discover_tests(ffrs_coordinator_tests DISCOVERY_TIMEOUT 60)
endif()

# The mission benchmark (random missions, timing, a picture of a mission), installed.
add_executable(ffrs_mission_bench bench/mission_timing.cpp)
target_compile_definitions(ffrs_mission_bench PRIVATE
  FFRS_COORDINATOR_TEST_MAP="${CMAKE_CURRENT_SOURCE_DIR}/../../config/maps/petrochem.yaml")
target_link_libraries(ffrs_mission_bench PRIVATE ffrs_coordinator CLI11::CLI11)
ffrs_warnings(ffrs_mission_bench)
install(TARGETS ffrs_mission_bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The fire mission benchmark (random fires: choice of the shooting pose, timing, JSON of every
# mission for the independent check), installed.
add_executable(ffrs_fire_bench bench/fire_bench.cpp)
target_compile_definitions(ffrs_fire_bench PRIVATE
  FFRS_COORDINATOR_TEST_MAP="${CMAKE_CURRENT_SOURCE_DIR}/../../config/maps/petrochem.yaml")
target_link_libraries(ffrs_fire_bench PRIVATE ffrs_coordinator CLI11::CLI11)
ffrs_warnings(ffrs_fire_bench)
install(TARGETS ffrs_fire_bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
