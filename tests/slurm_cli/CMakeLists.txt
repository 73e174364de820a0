# scripts/slurm on a real single-node Slurm (slurmctld + slurmd started by the
# test on 127.0.0.1, stopped after): 4-task arrays of generate and sweep and
# the dependent merges equal single-machine runs row for row.
find_program(SQLITE3_SHELL sqlite3 REQUIRED)
add_test(NAME slurm_cli:array-merge
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:reachdb> ${SQLITE3_SHELL} ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_cli:array-merge PROPERTIES LABELS slurm TIMEOUT 120)
