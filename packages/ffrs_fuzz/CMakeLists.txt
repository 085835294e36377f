cmake_minimum_required(VERSION 3.16)
project(ffrs_fuzz VERSION 0.1.0 LANGUAGES C CXX)

# libFuzzer targets of ffrs. Each target is one LLVMFuzzerTestOneInput source in src/.
#  - clang with -DFFRS_FUZZ=ON (scripts/fuzz.sh): linked with -fsanitize=fuzzer,address,undefined;
#    the whole workspace is then built with ASan+UBSan and coverage instrumentation.
#  - otherwise (the normal gcc build): each target gets a replay main() and a ctest that runs it
#    over its seed corpus test/fuzz/<target>/ (regression test of every seed and reproducer).

find_package(ffrs_cmake REQUIRED)
ffrs_package(DEPENDS CycloneDDS)
find_package(ffrs_core REQUIRED)
find_package(ffrs_io REQUIRED)
find_package(ffrs_interfaces REQUIRED)
find_package(ffrs_dds REQUIRED)
find_package(ffrs_bridge REQUIRED)
option(FFRS_FUZZ "Build libFuzzer fuzzers (needs clang) instead of corpus replay programs" OFF)

set(FFRS_FUZZ_CORPUS "${CMAKE_CURRENT_SOURCE_DIR}/../../test/fuzz" CACHE PATH "Seed corpora")
get_filename_component(FFRS_FUZZ_CORPUS "${FFRS_FUZZ_CORPUS}" REALPATH)

if(FFRS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ffrs_fuzz: FFRS_FUZZ=ON needs clang (CC=clang CXX=clang++)")
  endif()
  set(FFRS_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
      -fno-omit-frame-pointer -gline-tables-only)
endif()

# name -> extra libraries
set(FFRS_FUZZ_TARGETS map_yaml pgm occupancy_grid pose cdr planner planner_config bridge)
set(FFRS_FUZZ_LIBS_map_yaml ffrs_io::ffrs_io)
set(FFRS_FUZZ_LIBS_pgm ffrs_io::ffrs_io)
set(FFRS_FUZZ_LIBS_occupancy_grid ffrs_dds::ffrs_dds)
set(FFRS_FUZZ_LIBS_pose ffrs_dds::ffrs_dds)
set(FFRS_FUZZ_LIBS_cdr ffrs_dds::ffrs_dds CycloneDDS::ddsc)
set(FFRS_FUZZ_LIBS_planner ffrs_core::ffrs_core)
set(FFRS_FUZZ_LIBS_planner_config ffrs_dds::ffrs_dds)
set(FFRS_FUZZ_LIBS_bridge ffrs_bridge::ffrs_bridge_protocol)

foreach(t IN LISTS FFRS_FUZZ_TARGETS)
  set(exe fuzz_${t})
  if(FFRS_FUZZ)
    add_executable(${exe} src/fuzz_${t}.cpp)
    target_compile_options(${exe} PRIVATE ${FFRS_FUZZ_FLAGS})
    target_link_options(${exe} PRIVATE ${FFRS_FUZZ_FLAGS})
  else()
    add_executable(${exe} src/fuzz_${t}.cpp src/replay_main.cpp)
  endif()
  target_compile_features(${exe} PRIVATE cxx_std_17)
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(${exe} PRIVATE ${FFRS_FUZZ_LIBS_${t}})
  ffrs_warnings(${exe})
  set_target_properties(${exe} PROPERTIES INSTALL_RPATH_USE_LINK_PATH ON)
  install(TARGETS ${exe} RUNTIME DESTINATION lib/ffrs_fuzz)
  if(BUILD_TESTING)
    if(FFRS_FUZZ)
      # libFuzzer replays the corpus without mutating it (-runs=0).
      add_test(NAME fuzz_${t}_corpus COMMAND ${exe} -runs=0 ${FFRS_FUZZ_CORPUS}/${t})
    else()
      add_test(NAME fuzz_${t}_corpus COMMAND ${exe} ${FFRS_FUZZ_CORPUS}/${t})
    endif()
    set_tests_properties(fuzz_${t}_corpus PROPERTIES TIMEOUT 120)
  endif()
endforeach()
