cmake_minimum_required(VERSION 3.16)
project(ffrs_core VERSION 0.1.0 LANGUAGES CXX)

find_package(ffrs_cmake REQUIRED)
ffrs_package()

add_library(ffrs_core
  src/clearance_cost.cpp
  src/collision_checker.cpp
  src/distance_field.cpp
  src/dubins.cpp
  src/grid_map.cpp
  src/hybrid_astar.cpp
  src/obstacle_heuristic.cpp
  src/path_metrics.cpp
  src/planner.cpp
  src/polyline.cpp
  src/reachability_certificate.cpp
  src/robot.cpp
  src/smoother.cpp
  src/validation.cpp
  src/zones.cpp
)
add_library(ffrs_core::ffrs_core ALIAS ffrs_core)
target_compile_features(ffrs_core PUBLIC cxx_std_17)
set_target_properties(ffrs_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(ffrs_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Eigen (header-only) is used inside the smoother's implementation only.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
target_link_libraries(ffrs_core PRIVATE $<BUILD_INTERFACE:Eigen3::Eigen>)
ffrs_warnings(ffrs_core)

# ---- install + exported CMake package (find_package(ffrs_core) -> ffrs_core::ffrs_core)
ffrs_export_package(TARGETS ffrs_core INCLUDE_DIR include)

# Development tool, not installed: wall time of the smoother's CG iterations.
add_executable(ffrs_smoother_bench bench/smoother_bench.cpp)
target_link_libraries(ffrs_smoother_bench PRIVATE ffrs_core)
ffrs_warnings(ffrs_smoother_bench)

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(ffrs_core_tests
    test/test_clearance.cpp
    test/test_collision.cpp
    test/test_dubins.cpp
    test/test_hybrid_astar.cpp
    test/test_path_metrics.cpp
    test/test_planner.cpp
    test/test_polyline.cpp
    test/test_reachability_certificate.cpp
    test/test_smoother.cpp
    test/test_zones.cpp
  )
  target_link_libraries(ffrs_core_tests PRIVATE ffrs_core GTest::gtest_main)
  ffrs_warnings(ffrs_core_tests)
  gtest_discover_tests(ffrs_core_tests DISCOVERY_TIMEOUT 60)
endif()
