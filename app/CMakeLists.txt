file(GLOB GAITCMP_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(gaitcmp_cli ${GAITCMP_CLI_SOURCES})
set_target_properties(gaitcmp_cli PROPERTIES OUTPUT_NAME gaitcmp RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(gaitcmp_cli PRIVATE gaitcmp::gaitcmp CLI11::CLI11 fmt::fmt gaitcmp_warnings)
# CLI11 is header-only and every command includes it: parsing it once (a precompiled header) instead
# of in each of the eleven sources saves about 3 s per source.
target_precompile_headers(gaitcmp_cli PRIVATE <CLI/CLI.hpp> <fmt/format.h> <nlohmann/json.hpp>)
# Not by default: at -O3, GCC 12 reports a false stringop-overflow in std::string (GCC bug 105329)
# when several commands share one translation unit.
if(GAITCMP_QUICK_BUILD)
  set_target_properties(gaitcmp_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)
endif()
