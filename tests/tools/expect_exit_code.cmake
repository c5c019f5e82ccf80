# Runs CMD with ARGS (space-separated) and fails unless it exits with EXPECTED and, when MESSAGE
# is given, its stderr matches that regular expression.
separate_arguments(ARGS UNIX_COMMAND "${ARGS}")
execute_process(COMMAND ${CMD} ${ARGS} RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL EXPECTED)
  message(FATAL_ERROR "${CMD} ${ARGS}: exit ${rc}, expected ${EXPECTED}\n${err}")
endif()
if(DEFINED MESSAGE AND NOT err MATCHES "${MESSAGE}")
  message(FATAL_ERROR "${CMD} ${ARGS}: stderr does not match '${MESSAGE}':\n${err}")
endif()
