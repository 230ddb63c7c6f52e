# ctest `batch_jobs_agree` (python/CMakeLists.txt): `gaitcmp batch` on a small generated archive with
# 1 and with 4 threads gives identical tables, and an empty file is a row with its error. Written in
# CMake, not pytest, so that it also runs in the ASan + UBSan build (where the Python module is off),
# which then checks the worker threads for memory errors.
#   cmake -DGAITCMP_BIN=... -DWORK=... -P batch_check.cmake
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/in/sub)
foreach(seed 1 2 3 4 5)
  execute_process(COMMAND ${GAITCMP_BIN} synth -o ${WORK}/in/sub/walk${seed}.c3d --cycles 3 --seed ${seed} --variation 1
                  RESULT_VARIABLE rc OUTPUT_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "gaitcmp synth failed (${rc})")
  endif()
endforeach()
file(WRITE ${WORK}/in/empty.c3d "")
foreach(jobs 1 4)
  execute_process(COMMAND ${GAITCMP_BIN} batch ${WORK}/in -o ${WORK}/out${jobs} --jobs ${jobs} --events kinematic --angles
                  --markerset pig-sagittal RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT err STREQUAL "")
    message(FATAL_ERROR "gaitcmp batch --jobs ${jobs} failed (${rc}): ${err}")
  endif()
endforeach()
foreach(table cycles.csv trials.csv angles/sub/walk3.c3d.csv)
  file(READ ${WORK}/out1/${table} a)
  file(READ ${WORK}/out4/${table} b)
  if(NOT a STREQUAL b)
    message(FATAL_ERROR "${table} differs between --jobs 1 and --jobs 4")
  endif()
endforeach()
file(STRINGS ${WORK}/out1/trials.csv rows)
list(LENGTH rows n)
list(GET rows 1 empty_row)
if(NOT n EQUAL 7 OR NOT empty_row MATCHES "^empty\\.c3d,unreadable,.*empty\\.c3d: ")
  message(FATAL_ERROR "trials.csv: expected a header, empty.c3d (unreadable) and 5 trials; got:\n${rows}")
endif()
file(STRINGS ${WORK}/out1/cycles.csv cycles)
list(LENGTH cycles n)
if(n LESS 21)  # 3 cycles per walk: at least 2 complete per side, 5 walks
  message(FATAL_ERROR "cycles.csv: ${n} lines, expected at least 21")
endif()
file(REMOVE_RECURSE ${WORK})
