# Runs a short Monte Carlo with EXE into a fresh WORK directory (montecarlo refuses one that holds a
# run) and requires every episode to succeed (montecarlo exits 0 only then).
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${EXE} montecarlo --episodes ${EPISODES} --seed ${SEED} --jobs 2 --quiet --no-failures --out ${WORK}
                RESULT_VARIABLE r)
if(NOT r EQUAL 0)
  message(FATAL_ERROR "surgauto montecarlo --episodes ${EPISODES} --seed ${SEED}: not every episode succeeded (exit ${r}); see ${WORK}/summary.json")
endif()
