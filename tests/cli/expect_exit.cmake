# Run EXE with ARGS (a ;-list) and fail unless it exits with EXPECTED.
execute_process(COMMAND ${EXE} ${ARGS} RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
if(NOT rc EQUAL EXPECTED)
  message(FATAL_ERROR "${EXE} ${ARGS}: exit code ${rc}, expected ${EXPECTED}")
endif()
