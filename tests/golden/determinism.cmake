# Determinism across compilers: the goldens in fixtures/tasks/*/sessions were recorded by the gcc build;
# whichever compiler built this tree (./dev test runs these in the gcc and in the clang build), its
# surgauto must replay every recorded session to the golden outputs byte for byte, and a closed-loop
# run of each protocol scenario must give the recorded session and outputs byte for byte.
if(TARGET surgauto)
  find_program(SURGAUTO_ZSTD NAMES zstd REQUIRED)
  file(GLOB _sessions ${SURGAUTO_FIXTURES_DIR}/tasks/*/sessions/*.session.txt.zst)
  foreach(s ${_sessions})
    get_filename_component(n ${s} NAME)
    string(REPLACE ".session.txt.zst" "" n ${n})
    get_filename_component(sessions ${s} DIRECTORY)
    get_filename_component(task ${sessions} DIRECTORY)
    add_test(NAME compilers.replay.${n}
             COMMAND surgauto replay ${s} --check ${sessions}/${n}.outputs.txt.zst
                     --out ${PROJECT_BINARY_DIR}/compilers-replay-${n}.txt)
    if(EXISTS ${task}/scenarios/${n}.yaml)
      add_test(NAME compilers.run.${n}
               COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:surgauto> -DZSTD=${SURGAUTO_ZSTD}
                       -DSCENARIO=${task}/scenarios/${n}.yaml -DTASK=${task}
                       -DGOLDEN=${sessions}/${n} -DWORK=${PROJECT_BINARY_DIR}/compilers-run-${n}
                       -P ${CMAKE_CURRENT_LIST_DIR}/run_matches_golden.cmake)
      set_tests_properties(compilers.run.${n} PROPERTIES TIMEOUT 1800)  # about 15 min under ASan on a loaded 2-core machine
    endif()
  endforeach()
endif()
