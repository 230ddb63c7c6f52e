file(GLOB GAITCMP_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(gaitcmp_cli ${GAITCMP_CLI_SOURCES})
set_target_properties(gaitcmp_cli PROPERTIES OUTPUT_NAME gaitcmp RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(gaitcmp_cli PRIVATE gaitcmp::gaitcmp CLI11::CLI11 fmt::fmt gaitcmp_warnings)
