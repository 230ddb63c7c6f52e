# One library, one folder per layer (c3d -> trial -> kinematics -> gait -> compare -> report).
file(GLOB_RECURSE GAITCMP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(gaitcmp ${GAITCMP_SOURCES})
add_library(gaitcmp::gaitcmp ALIAS gaitcmp)
target_include_directories(gaitcmp PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(gaitcmp
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt tomlplusplus::tomlplusplus Boost::headers PkgConfig::PLPLOT $<BUILD_INTERFACE:gaitcmp_warnings>)
target_compile_definitions(gaitcmp PRIVATE GAITCMP_MARKERSET_DIR="${PROJECT_SOURCE_DIR}/markersets"
                                           GAITCMP_INSTALLED_MARKERSET_DIR="${CMAKE_INSTALL_FULL_DATADIR}/gaitcmp/markersets")
