cmake_minimum_required(VERSION 3.16)
project(ffrs_dds VERSION 0.1.0 LANGUAGES CXX)

find_package(ffrs_cmake REQUIRED)
# OpenSSL: keystore checks before DDS Security starts (security.cpp).
ffrs_package(DEPENDS CycloneDDS yaml-cpp CLI11 OpenSSL)
find_package(ffrs_core REQUIRED)
find_package(ffrs_io REQUIRED)
find_package(ffrs_interfaces REQUIRED)

# The adapter library: RAII over the Cyclone C API, QoS profiles, conversions, configuration,
# and the planner component itself.
add_library(ffrs_dds
  src/convert.cpp
  src/zones_msg.cpp
  src/dds.cpp
  src/planner_config.cpp
  src/planner_client.cpp
  src/planner_node.cpp
  src/security.cpp
  src/yaml_fields.cpp
)
add_library(ffrs_dds::ffrs_dds ALIAS ffrs_dds)
target_compile_features(ffrs_dds PUBLIC cxx_std_17)
target_include_directories(ffrs_dds PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ffrs_dds
  PUBLIC ffrs_core::ffrs_core ffrs_io::ffrs_io ffrs_interfaces::c_types CycloneDDS::ddsc
  PRIVATE OpenSSL::Crypto)
target_link_libraries(ffrs_dds PUBLIC ${FFRS_YAML})
ffrs_warnings(ffrs_dds)

foreach(tool ffrs_planner ffrs_map_pub ffrs_goal ffrs_echo ffrs_dds_bench ffrs_load ffrs_zones
    ffrs_topics)
  add_executable(${tool} src/${tool}.cpp)
  target_link_libraries(${tool} PRIVATE ffrs_dds ffrs_io::ffrs_io CLI11::CLI11)
  ffrs_warnings(${tool})
  set_target_properties(${tool} PROPERTIES INSTALL_RPATH_USE_LINK_PATH ON)
endforeach()

install(TARGETS ffrs_planner ffrs_map_pub ffrs_goal ffrs_echo ffrs_dds_bench ffrs_load ffrs_zones
  ffrs_topics
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# ---- install + exported CMake package (find_package(ffrs_dds) -> ffrs_dds::ffrs_dds); OpenSSL
# is private but the static library's users link it.
ffrs_export_package(TARGETS ffrs_dds INCLUDE_DIR include
  DEPENDENCIES ffrs_core ffrs_io ffrs_interfaces CycloneDDS yaml-cpp OpenSSL)

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(ffrs_dds_tests test/test_convert.cpp test/test_config.cpp test/test_zones_msg.cpp)
  target_compile_definitions(ffrs_dds_tests PRIVATE
    FFRS_DEFAULT_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/../../config/planner.yaml")
  target_link_libraries(ffrs_dds_tests PRIVATE ffrs_dds GTest::gtest_main)
  ffrs_warnings(ffrs_dds_tests)
  gtest_discover_tests(ffrs_dds_tests DISCOVERY_TIMEOUT 60)
endif()
