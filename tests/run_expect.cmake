# Run EXE with ARGS (a ;-list); fail unless it exits with EXPECTED and, when
# REGEX is given, its stdout + stderr match it.
execute_process(COMMAND ${EXE} ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL EXPECTED)
  message(FATAL_ERROR "${EXE} ${ARGS}: exit code ${rc}, expected ${EXPECTED}\n${out}${err}")
endif()
if(DEFINED REGEX AND NOT "${out}${err}" MATCHES "${REGEX}")
  message(FATAL_ERROR "${EXE} ${ARGS}: output does not match '${REGEX}':\n${out}${err}")
endif()
