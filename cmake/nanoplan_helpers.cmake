# nanoplan_library(NAME module SOURCES ... ) declares nanoplan_<module> with its public include
# folder, the project's warning flags, and the alias/export name nanoplan::<module>.
function(nanoplan_library module)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  set(target nanoplan_${module})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(nanoplan::${module} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${module} OUTPUT_NAME nanoplan_${module})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} PUBLIC cxx_std_17)
  nanoplan_warnings(${target})
endfunction()

# The project's warnings on its own targets only (never exported to consumers); errors with
# NANOPLAN_WERROR, which CI turns on. GCC's maybe-uninitialized stays a warning: under the
# sanitizers' instrumentation it fires inside CGAL's headers on values that are initialised.
function(nanoplan_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
    $<$<BOOL:${NANOPLAN_WERROR}>:-Werror>
    $<$<AND:$<BOOL:${NANOPLAN_WERROR}>,$<CXX_COMPILER_ID:GNU>>:-Wno-error=maybe-uninitialized>)
endfunction()

# Sanitizers for every target of this build, as directory options: they reach the project's own
# executables and tests but are no part of the exported targets' interface.
function(nanoplan_sanitizers)
  if(NOT NANOPLAN_SANITIZE)
    return()
  endif()
  # UBSan's vptr check misfires on CGAL's intrusive arrangement lists (they cast list nodes to
  # the derived face type); every other undefined-behaviour check stays on.
  set(no_vptr "")
  if(NANOPLAN_SANITIZE MATCHES "undefined")
    set(no_vptr -fno-sanitize=vptr)
  endif()
  add_compile_options(-fsanitize=${NANOPLAN_SANITIZE} ${no_vptr} -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${NANOPLAN_SANITIZE} ${no_vptr})
endfunction()
