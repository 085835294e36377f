cmake_minimum_required(VERSION 3.16)
project(ffrs_core VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(CTest)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Warnings in one interface target, shared by every target of this package.
add_library(ffrs_core_warnings INTERFACE)
target_compile_options(ffrs_core_warnings INTERFACE -Wall -Wextra -Wpedantic)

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
  src/reachability_certificate.cpp
  src/robot.cpp
  src/smoother.cpp
  src/validation.cpp
)
add_library(ffrs_core::ffrs_core ALIAS ffrs_core)
target_compile_features(ffrs_core PUBLIC cxx_std_17)
set_target_properties(ffrs_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(ffrs_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Eigen (header-only) is used inside the smoother's implementation only.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
target_link_libraries(ffrs_core PRIVATE $<BUILD_INTERFACE:ffrs_core_warnings>
  $<BUILD_INTERFACE:Eigen3::Eigen>)

install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS ffrs_core EXPORT ffrs_coreTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT ffrs_coreTargets NAMESPACE ffrs_core::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ffrs_core)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/ffrs_coreConfig.cmake.in
  "@PACKAGE_INIT@\ninclude(\"\${CMAKE_CURRENT_LIST_DIR}/ffrs_coreTargets.cmake\")\n")
configure_package_config_file(${CMAKE_CURRENT_BINARY_DIR}/ffrs_coreConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/ffrs_coreConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ffrs_core)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ffrs_coreConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ffrs_coreConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/ffrs_coreConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ffrs_core)

# Development tool, not installed: wall time of the smoother's CG iterations.
add_executable(ffrs_smoother_bench bench/smoother_bench.cpp)
target_link_libraries(ffrs_smoother_bench PRIVATE ffrs_core ffrs_core_warnings)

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
    test/test_reachability_certificate.cpp
    test/test_smoother.cpp
  )
  target_link_libraries(ffrs_core_tests PRIVATE ffrs_core GTest::gtest_main ffrs_core_warnings)
  gtest_discover_tests(ffrs_core_tests DISCOVERY_TIMEOUT 60)
endif()
