# The Python extension (option NANOPLAN_PYTHON): the package `nanoplan` in
# ${CMAKE_BINARY_DIR}/python, importable from the build tree with PYTHONPATH set there, and
# installed by `cmake --install` into lib/python3.X/site-packages under the install prefix.
# Debian's interpreter is the one the Debian packages (pybind11, numpy) are built for.
if(EXISTS /usr/bin/python3 AND NOT DEFINED Python_EXECUTABLE)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  # Built when pybind11 is found: tools/setup installs pybind11-dev and python3-dev.
  message(STATUS "nanoplan: Python package skipped (needs python3-dev and pybind11-dev)")
  set(NANOPLAN_PYTHON OFF PARENT_SCOPE)
  return()
endif()

set(package_dir ${CMAKE_BINARY_DIR}/python/nanoplan)
pybind11_add_module(nanoplan_python NO_EXTRAS src/module.cpp)  # no LTO: a quick link
set_target_properties(nanoplan_python PROPERTIES OUTPUT_NAME _nanoplan
                                                 LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(nanoplan_python PRIVATE nanoplan::nanoplan nlohmann_json::nlohmann_json)
nanoplan_warnings(nanoplan_python)

# The pure-Python part of the package, copied next to the extension on every build.
set(python_sources nanoplan/__init__.py)
foreach(f ${python_sources})
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/python/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${f}
                             ${CMAKE_BINARY_DIR}/python/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
  list(APPEND python_outputs ${CMAKE_BINARY_DIR}/python/${f})
endforeach()
add_custom_target(nanoplan_python_files ALL DEPENDS ${python_outputs})
add_dependencies(nanoplan_python nanoplan_python_files)

set(NANOPLAN_PYTHON_INSTALL_DIR
    ${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages
    CACHE STRING "Where cmake --install puts the Python package, under the prefix")
install(TARGETS nanoplan_python LIBRARY DESTINATION ${NANOPLAN_PYTHON_INSTALL_DIR}/nanoplan)
install(FILES ${python_sources} DESTINATION ${NANOPLAN_PYTHON_INSTALL_DIR}/nanoplan)
set(NANOPLAN_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)
