cmake_minimum_required(VERSION 3.16)
project(ffrs_io VERSION 0.1.0 LANGUAGES CXX)

# File formats of the ffrs benchmark: map_server maps, problems, path CSVs and SVG plots.

find_package(ffrs_cmake REQUIRED)
ffrs_package(DEPENDS yaml-cpp)
find_package(ffrs_core REQUIRED)

add_library(ffrs_io
  src/csv_io.cpp
  src/map_io.cpp
  src/pose_text.cpp
  src/problem_io.cpp
  src/svg_plot.cpp
  src/vehicle_profile.cpp
  src/yaml_fields.cpp
)
add_library(ffrs_io::ffrs_io ALIAS ffrs_io)
target_include_directories(ffrs_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
)
target_compile_features(ffrs_io PUBLIC cxx_std_17)
target_link_libraries(ffrs_io
  PUBLIC ffrs_core::ffrs_core ${FFRS_YAML}
)
ffrs_warnings(ffrs_io)
set_target_properties(ffrs_io PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ---- install + exported CMake package (find_package(ffrs_io) -> ffrs_io::ffrs_io)
# yaml-cpp is a public dependency: ffrs_io/yaml_fields.hpp includes it.
ffrs_export_package(TARGETS ffrs_io INCLUDE_DIR include DEPENDENCIES ffrs_core yaml-cpp)

# ---- tests
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(ffrs_io_tests
    test/test_csv_io.cpp
    test/test_default_map_planning.cpp
    test/test_map_io.cpp
    test/test_problem_io.cpp
    test/test_svg_plot.cpp
    test/test_vehicle_profile.cpp
  )
  target_compile_definitions(ffrs_io_tests PRIVATE
    FFRS_IO_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
    FFRS_IO_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/test_tmp"
    FFRS_IO_PROFILE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../config/profiles"
    FFRS_IO_BENCH_MAP="/work/shared/bench/public-petrochem/field.yaml"
    FFRS_IO_DEFAULT_MAP="${CMAKE_CURRENT_SOURCE_DIR}/../../config/maps/petrochem.yaml"
  )
  target_link_libraries(ffrs_io_tests PRIVATE ffrs_io::ffrs_io GTest::gtest_main)
  ffrs_warnings(ffrs_io_tests)
  gtest_discover_tests(ffrs_io_tests)
endif()
