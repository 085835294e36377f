cmake_minimum_required(VERSION 3.16)
project(ffrs_interfaces VERSION 0.1.0 LANGUAGES C CXX)

# ROS 2 wire-compatible message types generated from every IDL file under <repo>/idl:
#  - ffrs_interfaces::c_types       Cyclone DDS C types (idlc), headers "<pkg>/msg/<Name>.h"
#  - ffrs_interfaces::fastdds_types Fast DDS C++ types (fastddsgen), headers "<pkg>/msg/<Name>.h"
#                                   and "<pkg>/msg/<Name>PubSubTypes.h"
# The two generators emit headers of the same names, so they live in separate include trees.

find_package(ffrs_cmake REQUIRED)
ffrs_package(DEPENDS CycloneDDS fastcdr fastrtps)
find_program(FFRS_IDLC idlc REQUIRED)
find_program(FFRS_FASTDDSGEN fastddsgen REQUIRED)

set(FFRS_IDL_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../../idl" CACHE PATH "Root of the IDL tree")
get_filename_component(FFRS_IDL_ROOT_ABS "${FFRS_IDL_ROOT}" REALPATH)
file(GLOB_RECURSE FFRS_IDL_FILES CONFIGURE_DEPENDS "${FFRS_IDL_ROOT_ABS}/*.idl")
list(SORT FFRS_IDL_FILES)
if(NOT FFRS_IDL_FILES)
  message(FATAL_ERROR "ffrs_interfaces: no .idl files under ${FFRS_IDL_ROOT_ABS}")
endif()

# Generated trees: <build>/include/ffrs_interfaces/{c,fastdds}/<pkg>/msg/, installed as
# include/ffrs_interfaces/{c,fastdds}/. Each target exports its own tree root, so that
# "nav_msgs/msg/OccupancyGrid.h" works, and also the common root, so that a target using both
# flavours can write the unambiguous "ffrs_interfaces/c/nav_msgs/msg/OccupancyGrid.h" or
# "ffrs_interfaces/fastdds/nav_msgs/msg/OccupancyGridPubSubTypes.h".
set(FFRS_INCLUDE_OUT "${CMAKE_CURRENT_BINARY_DIR}/include")
set(FFRS_C_OUT "${FFRS_INCLUDE_OUT}/ffrs_interfaces/c")
set(FFRS_FASTDDS_OUT "${FFRS_INCLUDE_OUT}/ffrs_interfaces/fastdds")
set(FFRS_REWRITE_INCLUDES "${CMAKE_CURRENT_SOURCE_DIR}/cmake/ffrs_rewrite_includes.cmake")
set(FFRS_FASTDDS_TMP "${CMAKE_CURRENT_BINARY_DIR}/fastddsgen_tmp")

set(FFRS_C_SOURCES "")
set(FFRS_C_HEADERS "")
set(FFRS_FASTDDS_SOURCES "")
set(FFRS_FASTDDS_HEADERS "")
foreach(idl IN LISTS FFRS_IDL_FILES)
  file(RELATIVE_PATH rel "${FFRS_IDL_ROOT_ABS}" "${idl}")  # e.g. nav_msgs/msg/Path.idl
  get_filename_component(rel_dir "${rel}" DIRECTORY)
  get_filename_component(name "${rel}" NAME_WE)
  string(REPLACE "/" "__" tag "${rel_dir}/${name}")

  # Cyclone DDS: idlc reconstructs <pkg>/msg/ below -o thanks to -b.
  set(c_h "${FFRS_C_OUT}/${rel_dir}/${name}.h")
  set(c_c "${FFRS_C_OUT}/${rel_dir}/${name}.c")
  # Any IDL may include any other: depend on all of them (the tree is small).
  add_custom_command(
    OUTPUT "${c_h}" "${c_c}"
    COMMAND "${CMAKE_COMMAND}" -E make_directory "${FFRS_C_OUT}"
    COMMAND "${FFRS_IDLC}" -x final -I "${FFRS_IDL_ROOT_ABS}" -b "${FFRS_IDL_ROOT_ABS}"
            -o "${FFRS_C_OUT}" "${idl}"
    COMMAND "${CMAKE_COMMAND}" -P "${FFRS_REWRITE_INCLUDES}" "${c_h}" "${c_c}"
    DEPENDS ${FFRS_IDL_FILES} "${FFRS_REWRITE_INCLUDES}"
    COMMENT "idlc ${rel}"
    VERBATIM)
  list(APPEND FFRS_C_SOURCES "${c_c}")
  list(APPEND FFRS_C_HEADERS "${c_h}")

  # Fast DDS: fastddsgen regenerates every included IDL into its output folder, so each file is
  # generated into a folder of its own and only its four outputs are copied.
  set(tmp "${FFRS_FASTDDS_TMP}/${tag}")
  set(dst "${FFRS_FASTDDS_OUT}/${rel_dir}")
  set(f_outputs
    "${dst}/${name}.h" "${dst}/${name}.cxx"
    "${dst}/${name}PubSubTypes.h" "${dst}/${name}PubSubTypes.cxx")
  add_custom_command(
    OUTPUT ${f_outputs}
    COMMAND "${CMAKE_COMMAND}" -E rm -rf "${tmp}"
    COMMAND "${CMAKE_COMMAND}" -E make_directory "${tmp}/out" "${tmp}/t" "${dst}"
    COMMAND "${FFRS_FASTDDSGEN}" -replace -I "${FFRS_IDL_ROOT_ABS}" -d "${tmp}/out" -t "${tmp}/t"
            "${idl}"
    COMMAND "${CMAKE_COMMAND}" -E copy
            "${tmp}/out/${name}.h" "${tmp}/out/${name}.cxx"
            "${tmp}/out/${name}PubSubTypes.h" "${tmp}/out/${name}PubSubTypes.cxx"
            "${dst}"
    COMMAND "${CMAKE_COMMAND}" -P "${FFRS_REWRITE_INCLUDES}" ${f_outputs}
    COMMAND "${CMAKE_COMMAND}" -E rm -rf "${tmp}"
    DEPENDS ${FFRS_IDL_FILES} "${FFRS_REWRITE_INCLUDES}"
    COMMENT "fastddsgen ${rel}"
    VERBATIM)
  list(APPEND FFRS_FASTDDS_SOURCES "${dst}/${name}.cxx" "${dst}/${name}PubSubTypes.cxx")
  list(APPEND FFRS_FASTDDS_HEADERS "${dst}/${name}.h" "${dst}/${name}PubSubTypes.h")
endforeach()

# ---- The topic table (header only, no DDS): names, types and QoS profiles
add_library(ffrs_interfaces_topics INTERFACE)
add_library(ffrs_interfaces::topics ALIAS ffrs_interfaces_topics)
target_include_directories(ffrs_interfaces_topics INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(ffrs_interfaces_topics INTERFACE cxx_std_17)
set_target_properties(ffrs_interfaces_topics PROPERTIES EXPORT_NAME topics)

# ---- Cyclone DDS C types: one shared library
add_library(ffrs_interfaces_c SHARED ${FFRS_C_SOURCES} ${FFRS_C_HEADERS})
add_library(ffrs_interfaces::c_types ALIAS ffrs_interfaces_c)
target_include_directories(ffrs_interfaces_c PUBLIC
  $<BUILD_INTERFACE:${FFRS_C_OUT}>
  $<BUILD_INTERFACE:${FFRS_INCLUDE_OUT}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ffrs_interfaces/c>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ffrs_interfaces_c PUBLIC CycloneDDS::ddsc ffrs_interfaces_topics)
set_target_properties(ffrs_interfaces_c PROPERTIES
  EXPORT_NAME c_types
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR})

# ---- Fast DDS C++ types: one shared library
add_library(ffrs_interfaces_fastdds SHARED ${FFRS_FASTDDS_SOURCES} ${FFRS_FASTDDS_HEADERS})
add_library(ffrs_interfaces::fastdds_types ALIAS ffrs_interfaces_fastdds)
target_include_directories(ffrs_interfaces_fastdds PUBLIC
  $<BUILD_INTERFACE:${FFRS_FASTDDS_OUT}>
  $<BUILD_INTERFACE:${FFRS_INCLUDE_OUT}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ffrs_interfaces/fastdds>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(ffrs_interfaces_fastdds PUBLIC cxx_std_11)
target_link_libraries(ffrs_interfaces_fastdds PUBLIC fastrtps fastcdr ffrs_interfaces_topics)
set_target_properties(ffrs_interfaces_fastdds PROPERTIES
  EXPORT_NAME fastdds_types
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR})

# ---- install + exported CMake package: find_package(ffrs_interfaces) -> ffrs_interfaces::topics
# (the topic table), ::c_types (Cyclone DDS C types, headers "<pkg>/msg/<Name>.h") and
# ::fastdds_types (Fast DDS C++ types, headers "<pkg>/msg/<Name>.h" and
# "<pkg>/msg/<Name>PubSubTypes.h" in a separate include tree).
ffrs_export_package(TARGETS ffrs_interfaces_topics ffrs_interfaces_c ffrs_interfaces_fastdds
  INCLUDE_DIR include DEPENDENCIES CycloneDDS fastcdr fastrtps)
install(DIRECTORY "${FFRS_C_OUT}/"
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ffrs_interfaces/c
  FILES_MATCHING PATTERN "*.h")
install(DIRECTORY "${FFRS_FASTDDS_OUT}/"
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ffrs_interfaces/fastdds
  FILES_MATCHING PATTERN "*.h")
install(DIRECTORY "${FFRS_IDL_ROOT_ABS}/"
  DESTINATION ${CMAKE_INSTALL_DATADIR}/ffrs_interfaces/idl
  FILES_MATCHING PATTERN "*.idl")

# ---- tests (all DDS traffic on loopback, one domain id per test)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  get_filename_component(FFRS_CONFIG_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../../config" REALPATH)
  set(FFRS_CYCLONE_XML "${FFRS_CONFIG_DIR}/cyclonedds-loopback.xml")
  set(FFRS_FASTDDS_XML "${FFRS_CONFIG_DIR}/fastdds-loopback.xml")

  # The ROS 2 .msg twins of the ffrs_msgs types match their IDL field by field.
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME ffrs_msgs_ros2_twins
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/test_msg_twins.py
      ${FFRS_IDL_ROOT_ABS})

  add_executable(ffrs_interfaces_tests
    test/test_wire_cyclone.cpp
    test/test_wire_fastdds.cpp
  )
  target_compile_features(ffrs_interfaces_tests PRIVATE cxx_std_17)
  ffrs_warnings(ffrs_interfaces_tests)
  target_compile_definitions(ffrs_interfaces_tests PRIVATE
    FFRS_CYCLONE_XML="${FFRS_CYCLONE_XML}"
    FFRS_FASTDDS_XML="${FFRS_FASTDDS_XML}")
  target_link_libraries(ffrs_interfaces_tests PRIVATE
    ffrs_interfaces::c_types ffrs_interfaces::fastdds_types GTest::gtest_main)
  gtest_discover_tests(ffrs_interfaces_tests TEST_LIST ffrs_interfaces_tests_TESTS)
  # Loopback configurations for every discovered test. gtest_discover_tests(PROPERTIES) cannot
  # carry a two-entry ENVIRONMENT list (it splits it at the ';'), so the properties are set by a
  # ctest include file read after the discovered tests.
  set(env_file "${CMAKE_CURRENT_BINARY_DIR}/ffrs_interfaces_tests_loopback_env.cmake")
  file(WRITE "${env_file}"
    "set_tests_properties(\${ffrs_interfaces_tests_TESTS} PROPERTIES\n"
    "  ENVIRONMENT \"CYCLONEDDS_URI=file://${FFRS_CYCLONE_XML};"
    "FASTRTPS_DEFAULT_PROFILES_FILE=${FFRS_FASTDDS_XML}\"\n"
    "  TIMEOUT 30)\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${env_file}")
endif()
