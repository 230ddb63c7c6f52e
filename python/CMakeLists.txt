# The Python module `gaitcmp` (pybind11 + numpy; docs/python.md). Built into build/python/, so
# `PYTHONPATH=build/python /usr/bin/python3 -c "import gaitcmp"` works, and installed by cmake --install.
#
# Not under the sanitizers: an ASan-instrumented module cannot be loaded into a python that was not
# started with the ASan runtime, so GAITCMP_SANITIZE builds have neither the module nor its tests.
# The batch command's thread check runs in every build, the sanitizer builds included (it needs no
# Python): python/batch_check.cmake.
if(GAITCMP_BUILD_TESTS)
  add_test(NAME batch_jobs_agree
           COMMAND ${CMAKE_COMMAND} -DGAITCMP_BIN=$<TARGET_FILE:gaitcmp_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/batch_check
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/batch_check.cmake)
endif()

if(GAITCMP_SANITIZE)
  message(STATUS "gaitcmp Python module: off (GAITCMP_SANITIZE=${GAITCMP_SANITIZE}; an ASan module cannot load into python)")
  return()
endif()

# Debian's interpreter: it is the one that sees python3-numpy, python3-pytest and python3-dask. Another
# python may come first on PATH (docs/python.md), so the interpreter is named, not searched for.
set(GAITCMP_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the gaitcmp module is built for")
set(Python3_EXECUTABLE ${GAITCMP_PYTHON_EXECUTABLE} CACHE FILEPATH "" FORCE)
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 CONFIG)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "gaitcmp Python module: off (pybind11 or ${GAITCMP_PYTHON_EXECUTABLE} development files not found)")
  return()
endif()

# The layers' static libraries are position independent (src/CMakeLists.txt), so they link into the module.
file(GLOB GAITCMP_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(gaitcmp_python MODULE ${GAITCMP_PYTHON_SOURCES})
set_target_properties(gaitcmp_python PROPERTIES OUTPUT_NAME gaitcmp LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(gaitcmp_python PRIVATE gaitcmp::gaitcmp fmt::fmt nlohmann_json::nlohmann_json gaitcmp_warnings)
# pybind11 links the module with -flto; GCC then runs the link-time code generation serially, with a
# warning, unless it may use the make jobserver or the cores (-flto=auto).
target_link_options(gaitcmp_python PRIVATE $<$<CXX_COMPILER_ID:GNU>:-flto=auto>)

# Installed into Debian's site directory under the prefix (lib/python3/dist-packages): with
# --prefix /usr that is where /usr/bin/python3 looks; with another prefix, add it to PYTHONPATH.
execute_process(COMMAND ${Python3_EXECUTABLE} -c
                  "import sys, sysconfig, os; p = sysconfig.get_path('platlib', 'deb_system') if 'deb_system' in sysconfig.get_scheme_names() else sysconfig.get_path('platlib'); print(os.path.relpath(p, sys.base_prefix))"
                OUTPUT_VARIABLE gaitcmp_site OUTPUT_STRIP_TRAILING_WHITESPACE)
set(GAITCMP_PYTHON_INSTALL_DIR "${gaitcmp_site}" CACHE STRING "Where cmake --install puts the module, relative to the prefix")
install(TARGETS gaitcmp_python LIBRARY DESTINATION ${GAITCMP_PYTHON_INSTALL_DIR})

if(GAITCMP_BUILD_TESTS)
  set(GAITCMP_PYTEST_SHARED "${GAITCMP_SHARED_DATA_DEFAULT}")
  if(NOT GAITCMP_PYTEST_SHARED)
    set(GAITCMP_PYTEST_SHARED "${PROJECT_SOURCE_DIR}/../shared/data")
  endif()
  add_test(NAME python_pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  # GAITCMP_SHARED_DATA from the environment wins (conftest.py); this is the build's default.
  set_tests_properties(python_pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;GAITCMP_BIN=$<TARGET_FILE:gaitcmp_cli>;GAITCMP_SHARED_DATA_DEFAULT=${GAITCMP_PYTEST_SHARED};GAITCMP_SOURCE_DIR=${PROJECT_SOURCE_DIR};GAITCMP_BUILD_DIR=${PROJECT_BINARY_DIR};GAITCMP_PYTHON_INSTALL_DIR=${GAITCMP_PYTHON_INSTALL_DIR}"
    SKIP_RETURN_CODE 5
    TIMEOUT 900)
endif()
