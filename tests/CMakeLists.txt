find_package(GTest REQUIRED)
include(GoogleTest)

set(GAITCMP_SHARED_DATA_DEFAULT "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Default shared C3D data folder")

# gaitcmp_add_test(NAME SOURCES...): one GoogleTest executable; each test is its own ctest entry.
# Tests that need ../shared/data call GTEST_SKIP() with a message when it is absent; ctest reports
# them as skipped, never as passed.
function(gaitcmp_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE gaitcmp::gaitcmp gaitcmp_test_support GTest::gtest_main fmt::fmt gaitcmp_warnings)
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
    PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
               ENVIRONMENT "GAITCMP_BIN=$<TARGET_FILE:gaitcmp_cli>"
    DISCOVERY_TIMEOUT 60)
endfunction()

add_library(gaitcmp_test_support STATIC support/test_support.cpp)
target_include_directories(gaitcmp_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(gaitcmp_test_support PUBLIC gaitcmp::gaitcmp GTest::gtest fmt::fmt)
target_compile_definitions(gaitcmp_test_support PRIVATE GAITCMP_SHARED_DATA_DEFAULT="${GAITCMP_SHARED_DATA_DEFAULT}")
target_compile_definitions(gaitcmp_test_support PUBLIC GAITCMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           PRIVATE GAITCMP_DEFAULT_BIN="$<TARGET_FILE:gaitcmp_cli>")

# One test executable per folder: tests/<layer>/*.cpp -> test_<layer>.
file(GLOB GAITCMP_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${GAITCMP_TEST_DIRS})
  get_filename_component(layer ${dir} NAME)
  # support: shared helpers; data: test inputs; install_consumer: a separate project (scripts/test.sh);
  # layering: the build's own layer checks (below)
  if(IS_DIRECTORY ${dir} AND NOT layer MATCHES "^(support|data|install_consumer|layering)$")
    file(GLOB layer_sources CONFIGURE_DEPENDS ${dir}/*.cpp)
    if(layer_sources)
      gaitcmp_add_test(test_${layer} ${layer_sources})
    endif()
  endif()
endforeach()

add_subdirectory(layering)
