cmake_minimum_required(VERSION 3.25)
project(gaitcmp VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GAITCMP_WERROR "Treat warnings as errors" ON)
option(GAITCMP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GAITCMP_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(GAITCMP_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(GAITCMP_PYTHON "Build the Python module (pybind11; skipped with a message when pybind11 is missing or under GAITCMP_SANITIZE)" ON)
# The demo's build: compiled for build time rather than run time (-O1, and the command-line tool's
# sources compiled together as a unity build, which parses CLI11, fmt and nlohmann-json once rather
# than per command). Measured on 2 cores: 2.0 min instead of 3.1 min for the library and the CLI.
option(GAITCMP_QUICK_BUILD "Build for compile time (-O1, unity build of the CLI), as scripts/demo.sh does" OFF)
if(GAITCMP_QUICK_BUILD)
  string(REPLACE "-O3" "-O1" CMAKE_CXX_FLAGS_RELEASE "${CMAKE_CXX_FLAGS_RELEASE}")
endif()
set(GAITCMP_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")

include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(PkgConfig REQUIRED)
# PLplot's own CMake config is broken on Debian 12 (it names a missing libtclmatrix): use pkg-config.
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot-c++ plplot)

add_library(gaitcmp_warnings INTERFACE)
target_compile_options(gaitcmp_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion $<$<BOOL:${GAITCMP_WERROR}>:-Werror>
                       # GCC 12 false positive on std::string operator+ (GCC bug 105329)
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

if(GAITCMP_SANITIZE)
  add_compile_options(-fsanitize=${GAITCMP_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${GAITCMP_SANITIZE})
endif()

add_subdirectory(src)
add_subdirectory(app)

if(GAITCMP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GAITCMP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(GAITCMP_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
if(GAITCMP_PYTHON)
  add_subdirectory(python)
endif()

# Installation and the CMake package, so another project can call find_package(gaitcmp).
include(CMakePackageConfigHelpers)
install(TARGETS gaitcmp ${GAITCMP_LAYER_TARGETS} gaitcmp_cli EXPORT gaitcmpTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/gaitcmp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY markersets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/gaitcmp/markersets)
install(EXPORT gaitcmpTargets NAMESPACE gaitcmp:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gaitcmp)
configure_package_config_file(cmake/gaitcmpConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/gaitcmpConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gaitcmp)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/gaitcmpConfigVersion.cmake
                                 COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/gaitcmpConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/gaitcmpConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gaitcmp)
