# CMake helpers shared by the ffrs packages.
#
#   ffrs_package([DEPENDS <package>...])
#       The start of every ffrs package after find_package(ffrs_cmake): the default build type,
#       CTest and GNUInstallDirs, and find_package(<package> REQUIRED) for each of DEPENDS.
#       yaml-cpp among them also sets FFRS_YAML to its target (yaml-cpp::yaml-cpp from 0.8,
#       plain yaml-cpp in Debian 12's 0.7). DEPENDS is for packages from outside the workspace:
#       colcon orders the workspace by the find_package() calls it reads in each CMakeLists.txt,
#       so a package finds the ffrs packages it needs with find_package() there.
#   ffrs_default_build_type()
#       Release unless the caller chose a build type (or uses a multi-config generator).
#   ffrs_warnings(<target>...)
#       The ffrs warning flags (-Wall -Wextra -Wpedantic) on the targets' own sources only:
#       PRIVATE, so neither dependents nor the exported targets carry them.
#   ffrs_export_package(TARGETS <target>... [DEPENDENCIES <package>...] [INCLUDE_DIR <dir>])
#       Installs the targets and the CMake package of the current project, so that
#       find_package(<project>) gives <project>::<export name of each target>:
#       <libdir>/cmake/<project>/ with <project>Targets.cmake, <project>Config.cmake (which
#       finds each of DEPENDENCIES first) and <project>ConfigVersion.cmake (same major
#       version); also the headers below INCLUDE_DIR and package.xml in share/<project>/.

include_guard(GLOBAL)

macro(ffrs_default_build_type)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
endmacro()

macro(ffrs_package)
  cmake_parse_arguments(FFRS_PKG "" "" "DEPENDS" ${ARGN})
  if(FFRS_PKG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "ffrs_package: unknown arguments ${FFRS_PKG_UNPARSED_ARGUMENTS}")
  endif()
  ffrs_default_build_type()
  include(CTest)
  include(GNUInstallDirs)
  foreach(ffrs_pkg_dep IN LISTS FFRS_PKG_DEPENDS)
    find_package(${ffrs_pkg_dep} REQUIRED)
  endforeach()
  if("yaml-cpp" IN_LIST FFRS_PKG_DEPENDS)
    if(TARGET yaml-cpp::yaml-cpp)
      set(FFRS_YAML yaml-cpp::yaml-cpp)
    else()
      set(FFRS_YAML yaml-cpp)
    endif()
  endif()
endmacro()

function(ffrs_warnings)
  foreach(target IN LISTS ARGN)
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  endforeach()
endfunction()

function(ffrs_export_package)
  cmake_parse_arguments(ARG "" "INCLUDE_DIR" "TARGETS;DEPENDENCIES" ${ARGN})
  if(NOT ARG_TARGETS)
    message(FATAL_ERROR "ffrs_export_package: TARGETS is required")
  endif()
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "ffrs_export_package: unknown arguments ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  set(pkg ${PROJECT_NAME})
  set(cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/${pkg})

  if(ARG_INCLUDE_DIR)
    install(DIRECTORY ${ARG_INCLUDE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
  install(TARGETS ${ARG_TARGETS} EXPORT ${pkg}Targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT ${pkg}Targets NAMESPACE ${pkg}:: DESTINATION ${cmake_dir})

  set(config "@PACKAGE_INIT@\n\ninclude(CMakeFindDependencyMacro)\n")
  foreach(dep IN LISTS ARG_DEPENDENCIES)
    string(APPEND config "find_dependency(${dep})\n")
  endforeach()
  string(APPEND config "\ninclude(\"\${CMAKE_CURRENT_LIST_DIR}/${pkg}Targets.cmake\")\n"
                       "check_required_components(${pkg})\n")
  set(config_in ${CMAKE_CURRENT_BINARY_DIR}/${pkg}Config.cmake.in)
  file(WRITE ${config_in} "${config}")
  configure_package_config_file(${config_in} ${CMAKE_CURRENT_BINARY_DIR}/${pkg}Config.cmake
    INSTALL_DESTINATION ${cmake_dir})
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/${pkg}ConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
  install(FILES
    ${CMAKE_CURRENT_BINARY_DIR}/${pkg}Config.cmake
    ${CMAKE_CURRENT_BINARY_DIR}/${pkg}ConfigVersion.cmake
    DESTINATION ${cmake_dir})
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/${pkg})
endfunction()
