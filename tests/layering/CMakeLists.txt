# The layers are enforced by the build: a source of a layer that includes the public header of a
# layer above it must not compile. Each probe below is a one-line source compiled with exactly the
# include paths and links of one layer (it links gaitcmp_<layer> and nothing else).
# - layering_allowed_<layer>: includes a header of its own layer and one of a lower layer; built
#   with everything, so a broken layer graph fails the build.
# - layering_refused_<layer>: includes a header of a higher layer; excluded from the normal build.
#   The ctest entry builds it and passes only when the compiler reports that header as not found.
function(gaitcmp_layer_probe layer own lower higher)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/${layer})
  file(WRITE ${dir}/allowed.cpp "#include \"gaitcmp/${own}\"\n#include \"gaitcmp/${lower}\"\nint layering_probe_${layer}() { return 0; }\n")
  file(WRITE ${dir}/refused.cpp "#include \"gaitcmp/${higher}\"\nint layering_probe_${layer}() { return 0; }\n")
  add_library(layering_allowed_${layer} OBJECT ${dir}/allowed.cpp)
  target_link_libraries(layering_allowed_${layer} PRIVATE gaitcmp_${layer})
  add_library(layering_refused_${layer} OBJECT EXCLUDE_FROM_ALL ${dir}/refused.cpp)
  target_link_libraries(layering_refused_${layer} PRIVATE gaitcmp_${layer})
  add_test(NAME Layering.${layer}RefusesInclude_${higher}
           COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target layering_refused_${layer})
  string(REPLACE "." "\\." higher_re ${higher})
  set_tests_properties(Layering.${layer}RefusesInclude_${higher} PROPERTIES
                       PASS_REGULAR_EXPRESSION "gaitcmp/${higher_re}: No such file or directory"
                       RUN_SERIAL TRUE)
endfunction()

# layer       own header    lower header   higher header (must be refused)
gaitcmp_layer_probe(trial      trial.hpp     text.hpp      c3d.hpp)
gaitcmp_layer_probe(c3d        c3d.hpp       trial.hpp     angles.hpp)
gaitcmp_layer_probe(kinematics angles.hpp    trial.hpp     export.hpp)
gaitcmp_layer_probe(gait       events.hpp    markerset.hpp compare.hpp)
gaitcmp_layer_probe(compare    compare.hpp   cycles.hpp    report.hpp)
