# Runs SCENARIO closed loop with EXE (surgauto run --task TASK --out WORK --quiet) and compares the session and
# outputs it writes byte for byte with the golden GOLDEN.session.txt.zst and GOLDEN.outputs.txt.zst
# (decompressed with ZSTD: the texts are compared, not the compressor's bytes).
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${EXE} run ${SCENARIO} --task ${TASK} --out ${WORK} --quiet RESULT_VARIABLE r)
if(NOT r EQUAL 0)
  message(FATAL_ERROR "surgauto run ${SCENARIO} failed (${r})")
endif()
foreach(part session outputs)
  execute_process(COMMAND ${ZSTD} -q -d -c ${GOLDEN}.${part}.txt.zst OUTPUT_FILE ${WORK}/golden.${part}.txt RESULT_VARIABLE r)
  if(NOT r EQUAL 0)
    message(FATAL_ERROR "cannot decompress ${GOLDEN}.${part}.txt.zst (${r})")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK}/${part}.txt ${WORK}/golden.${part}.txt RESULT_VARIABLE r)
  if(NOT r EQUAL 0)
    message(FATAL_ERROR "${WORK}/${part}.txt differs from ${GOLDEN}.${part}.txt.zst (this compiler's run is not the recorded one)")
  endif()
endforeach()
