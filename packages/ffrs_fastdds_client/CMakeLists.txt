cmake_minimum_required(VERSION 3.16)
project(ffrs_fastdds_client VERSION 0.1.0 LANGUAGES C CXX)

# ffrs_fastdds_client: talks to the ffrs planner over Fast DDS as a ROS 2 node would (map on
# rt/map, PlanRequest or initialpose/goal_pose, PlanStatus and Path back), and to the fleet
# coordinator (--mission: poses and Mission, MissionStatus and the four routes back).

find_package(ffrs_cmake REQUIRED)
ffrs_package()
find_package(ffrs_core REQUIRED)
find_package(ffrs_io REQUIRED)
find_package(ffrs_interfaces REQUIRED)

# Everything but main(), shared by the executable and the unit tests.
add_library(ffrs_fastdds_client_lib STATIC
  src/client.cpp
  src/conversions.cpp
  src/mission.cpp
  src/options.cpp
  src/session.cpp
)
target_include_directories(ffrs_fastdds_client_lib PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(ffrs_fastdds_client_lib PUBLIC cxx_std_17)
target_link_libraries(ffrs_fastdds_client_lib
  PUBLIC ffrs_interfaces::fastdds_types ffrs_io::ffrs_io ffrs_core::ffrs_core)
ffrs_warnings(ffrs_fastdds_client_lib)

add_executable(ffrs_fastdds_client src/main.cpp)
target_link_libraries(ffrs_fastdds_client PRIVATE ffrs_fastdds_client_lib)
ffrs_warnings(ffrs_fastdds_client)
# The installed binary finds libffrs_interfaces_fastdds.so in the workspace install tree.
set_target_properties(ffrs_fastdds_client PROPERTIES INSTALL_RPATH_USE_LINK_PATH ON)

install(TARGETS ffrs_fastdds_client RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/ffrs_fastdds_client)

# ---- tests (all DDS traffic on loopback, one domain id per test)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  get_filename_component(FFRS_CONFIG_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../../config" REALPATH)
  set(FFRS_CYCLONE_XML "${FFRS_CONFIG_DIR}/cyclonedds-loopback.xml")
  set(FFRS_FASTDDS_XML "${FFRS_CONFIG_DIR}/fastdds-loopback.xml")

  # Conversions and option parsing, no DDS traffic.
  add_executable(ffrs_fastdds_client_unit_tests test/test_conversions.cpp test/test_options.cpp)
  target_link_libraries(ffrs_fastdds_client_unit_tests PRIVATE
    ffrs_fastdds_client_lib GTest::gtest_main)

  # The client binary against a fake planner written with the Cyclone DDS C API.
  add_executable(ffrs_fastdds_client_integration_tests
    test/fake_planner.cpp
    test/test_client.cpp)
  target_compile_definitions(ffrs_fastdds_client_integration_tests PRIVATE
    FFRS_CLIENT_BIN="$<TARGET_FILE:ffrs_fastdds_client>"
    FFRS_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/test_tmp"
    FFRS_CYCLONE_XML="${FFRS_CYCLONE_XML}"
    FFRS_FASTDDS_XML="${FFRS_FASTDDS_XML}")
  target_link_libraries(ffrs_fastdds_client_integration_tests PRIVATE
    ffrs_interfaces::c_types ffrs_io::ffrs_io ffrs_core::ffrs_core GTest::gtest_main)
  add_dependencies(ffrs_fastdds_client_integration_tests ffrs_fastdds_client)

  # Interoperability: the client's Fast DDS session writes a map that a late Cyclone DDS reader
  # receives unchanged.
  add_executable(ffrs_fastdds_client_interop_tests test/test_interop.cpp)
  target_include_directories(ffrs_fastdds_client_interop_tests PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_definitions(ffrs_fastdds_client_interop_tests PRIVATE
    FFRS_CYCLONE_XML="${FFRS_CYCLONE_XML}"
    FFRS_FASTDDS_XML="${FFRS_FASTDDS_XML}")
  target_link_libraries(ffrs_fastdds_client_interop_tests PRIVATE
    ffrs_fastdds_client_lib ffrs_interfaces::c_types GTest::gtest_main)

  foreach(t ffrs_fastdds_client_unit_tests ffrs_fastdds_client_integration_tests
            ffrs_fastdds_client_interop_tests)
    ffrs_warnings(${t})
    gtest_discover_tests(${t} TEST_LIST ${t}_TESTS)
    # gtest_discover_tests(PROPERTIES) splits a two-entry ENVIRONMENT list at the ';': set the
    # loopback configurations from a ctest include file read after the discovered tests.
    set(env_file "${CMAKE_CURRENT_BINARY_DIR}/${t}_loopback_env.cmake")
    file(WRITE "${env_file}"
      "set_tests_properties(\${${t}_TESTS} PROPERTIES\n"
      "  ENVIRONMENT \"CYCLONEDDS_URI=file://${FFRS_CYCLONE_XML};"
      "FASTRTPS_DEFAULT_PROFILES_FILE=${FFRS_FASTDDS_XML}\"\n"
      "  TIMEOUT 30)\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${env_file}")
  endforeach()
endif()
