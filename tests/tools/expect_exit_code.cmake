# Runs CMD with ARGS (space-separated) and fails unless it exits with EXPECTED.
separate_arguments(ARGS UNIX_COMMAND "${ARGS}")
execute_process(COMMAND ${CMD} ${ARGS} RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
if(NOT rc EQUAL EXPECTED)
  message(FATAL_ERROR "${CMD} ${ARGS}: exit ${rc}, expected ${EXPECTED}")
endif()
