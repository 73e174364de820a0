# scripts/slurm on a real single-node Slurm (scripts/slurm/local-cluster:
# slurmctld + slurmd started for the test on 127.0.0.1, stopped after): 4-task
# arrays of generate and sweep and the dependent merges equal single-machine
# runs row for row. Label slurm: `ctest -L slurm`.
find_program(SQLITE3_SHELL sqlite3 REQUIRED)
add_test(NAME slurm_cli:array-merge
  COMMAND sh ${PROJECT_SOURCE_DIR}/scripts/slurm/local-cluster
          sh ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:reachdb> ${SQLITE3_SHELL}
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/out)
set_tests_properties(slurm_cli:array-merge PROPERTIES LABELS slurm TIMEOUT 120)
