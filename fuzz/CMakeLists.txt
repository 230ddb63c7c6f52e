# libFuzzer target over the C3D reader, built with clang: scripts/fuzz.sh configures it.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GAITCMP_BUILD_FUZZ needs clang (CMAKE_CXX_COMPILER=clang++)")
endif()
# Only the layers the reader needs: the data model and the C3D code.
file(GLOB FUZZ_READER_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/c3d/*.cpp ${PROJECT_SOURCE_DIR}/src/trial/*.cpp)
add_executable(fuzz_read_c3d fuzz_read_c3d.cpp ${FUZZ_READER_SOURCES})
target_include_directories(fuzz_read_c3d PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_compile_options(fuzz_read_c3d PRIVATE -fsanitize=fuzzer,address,undefined -g -O1)
target_link_options(fuzz_read_c3d PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_read_c3d PRIVATE Eigen3::Eigen fmt::fmt)

# libFuzzer target over the reader and every layer up to gait events and the model, for parameters
# and markers from an untrusted file. The layer libraries are the project's own targets, instrumented
# here for coverage and the sanitizers. So only the fuzz targets can link in build-fuzz (the CLI and
# the tests would lack the sanitizer runtime): scripts/fuzz.sh builds just the one it runs.
foreach(layer trial c3d kinematics kinetics model gait)
  target_compile_options(gaitcmp_${layer} PRIVATE -fsanitize=fuzzer-no-link,address,undefined -g -O1)
endforeach()
add_executable(fuzz_trial_pipeline fuzz_trial_pipeline.cpp)
target_compile_options(fuzz_trial_pipeline PRIVATE -fsanitize=fuzzer,address,undefined -g -O1)
target_link_options(fuzz_trial_pipeline PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_trial_pipeline PRIVATE gaitcmp_gait gaitcmp_c3d)
