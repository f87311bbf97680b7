# The Python module `qpath` (pybind11, lib/python/qpath_module.cpp), built into
# build/lib/python/ (PYTHONPATH=build/lib/python) and installed into the prefix's Python path
# (lib/python3/dist-packages, Debian's). Needs pybind11-dev and the Debian python3 with numpy.
option(QPATH_BUILD_PYTHON "Build the Python module qpath (pybind11)" ON)
if(QPATH_BUILD_PYTHON)
  # Debian's python3 (with python3-numpy and python3-pytest), not another one on the PATH.
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(pybind11 CONFIG REQUIRED)
  set(QPATH_PYTHON ${Python_EXECUTABLE} CACHE INTERNAL "the python3 of the module (tests)")
  # NO_EXTRAS: no link-time optimization (slow to link, nothing to gain in bindings).
  pybind11_add_module(qpath_python NO_EXTRAS ${CMAKE_CURRENT_LIST_DIR}/python/qpath_module.cpp)
  set_target_properties(qpath_python PROPERTIES OUTPUT_NAME qpath
                        LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/python)
  target_link_libraries(qpath_python PRIVATE qpath)
  # Installed next to the prefix's libqpath: lib/python3/dist-packages -> ../../ (lib).
  set(QPATH_PYTHON_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages)
  file(RELATIVE_PATH QPATH_PY_TO_LIB ${CMAKE_INSTALL_FULL_LIBDIR}/python3/dist-packages
       ${CMAKE_INSTALL_FULL_LIBDIR})
  set_target_properties(qpath_python PROPERTIES INSTALL_RPATH "$ORIGIN/${QPATH_PY_TO_LIB}")
  install(TARGETS qpath_python LIBRARY DESTINATION ${QPATH_PYTHON_DIR} COMPONENT runtime)
endif()
