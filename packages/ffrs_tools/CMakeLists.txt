cmake_minimum_required(VERSION 3.16)
project(ffrs_tools VERSION 0.1.0 LANGUAGES CXX)

find_package(ffrs_cmake REQUIRED)
ffrs_package(DEPENDS CLI11 Threads)
find_package(ffrs_core REQUIRED)
find_package(ffrs_io REQUIRED)

# The default map ships in the repository's config/ and is installed with the tools.
get_filename_component(FFRS_REPO_CONFIG ${CMAKE_CURRENT_SOURCE_DIR}/../../config ABSOLUTE)
set(FFRS_SHARE ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATAROOTDIR}/ffrs_tools)
install(DIRECTORY ${FFRS_REPO_CONFIG}/maps DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/ffrs_tools)

add_executable(ffrs_plan src/ffrs_plan.cpp)
target_compile_definitions(ffrs_plan PRIVATE FFRS_DEFAULT_MAP="${FFRS_SHARE}/maps/petrochem.yaml")
target_link_libraries(ffrs_plan PRIVATE ffrs_core::ffrs_core ffrs_io::ffrs_io CLI11::CLI11)

add_executable(ffrs_bench src/ffrs_bench.cpp)
target_link_libraries(ffrs_bench PRIVATE ffrs_core::ffrs_core ffrs_io::ffrs_io CLI11::CLI11
  Threads::Threads)

add_executable(ffrs_certify src/ffrs_certify.cpp)
target_link_libraries(ffrs_certify PRIVATE ffrs_core::ffrs_core ffrs_io::ffrs_io CLI11::CLI11)
ffrs_warnings(ffrs_plan ffrs_bench ffrs_certify)

install(TARGETS ffrs_plan ffrs_bench ffrs_certify RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS scripts/ffrs_sitegen.py scripts/ffrs_bench_compare.py DESTINATION ${CMAKE_INSTALL_BINDIR})

if(BUILD_TESTING)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  set(FFRS_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/test/data)
  # End-to-end: the tools on a small problem; the checker re-evaluates their output files.
  add_test(NAME ffrs_tools_cli
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/test_cli.py
      --plan $<TARGET_FILE:ffrs_plan> --bench $<TARGET_FILE:ffrs_bench>
      --certify $<TARGET_FILE:ffrs_certify>
      --sitegen ${CMAKE_CURRENT_SOURCE_DIR}/scripts/ffrs_sitegen.py
      --map ${FFRS_REPO_CONFIG}/maps/petrochem.yaml --data ${FFRS_TEST_DATA}
      --work ${CMAKE_CURRENT_BINARY_DIR}/cli_test --profiles ${FFRS_REPO_CONFIG}/profiles)
  set_tests_properties(ffrs_tools_cli PROPERTIES TIMEOUT 300)
  # The run comparison on hand-made summaries with known figures.
  add_test(NAME ffrs_bench_compare
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/test_bench_compare.py
      ${CMAKE_CURRENT_SOURCE_DIR}/scripts/ffrs_bench_compare.py)
  set_tests_properties(ffrs_bench_compare PROPERTIES TIMEOUT 60)
endif()
