# Rewrites the includes of generated <pkg>/msg/<Name>.h headers in generated files to paths
# relative to the including file ("std_msgs/msg/Header.h" -> "../../std_msgs/msg/Header.h"), so
# that the Cyclone and the Fast DDS trees, which use the same header names, each resolve to their
# own headers whatever the include-path order of a target that uses both.
# Usage: cmake -P ffrs_rewrite_includes.cmake FILE...   (every FILE lies in <root>/<pkg>/msg/)
set(first_arg 0)
foreach(i RANGE ${CMAKE_ARGC})
  if("${CMAKE_ARGV${i}}" STREQUAL "-P")
    math(EXPR first_arg "${i} + 2")
    break()
  endif()
endforeach()
math(EXPR last_arg "${CMAKE_ARGC} - 1")
if(first_arg GREATER last_arg)
  return()
endif()
foreach(i RANGE ${first_arg} ${last_arg})
  set(f "${CMAKE_ARGV${i}}")
  file(READ "${f}" text)
  string(REGEX REPLACE "#include \"([A-Za-z0-9_]+/msg/[A-Za-z0-9_]+\\.h)\""
         "#include \"../../\\1\"" new_text "${text}")
  if(NOT new_text STREQUAL text)
    file(WRITE "${f}" "${new_text}")
  endif()
endforeach()
