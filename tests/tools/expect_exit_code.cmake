# Runs CMD with ARGS (space-separated) and fails unless it exits with EXPECTED and, when MESSAGE
# is given, its stderr matches that regular expression. STDOUT, when given, is the file standard
# output goes to (/dev/full: every write to it fails).
separate_arguments(ARGS UNIX_COMMAND "${ARGS}")
if(DEFINED STDOUT)
  execute_process(COMMAND ${CMD} ${ARGS} RESULT_VARIABLE rc OUTPUT_FILE "${STDOUT}"
                  ERROR_VARIABLE err)
else()
  execute_process(COMMAND ${CMD} ${ARGS} RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
endif()
if(NOT rc EQUAL EXPECTED)
  message(FATAL_ERROR "${CMD} ${ARGS}: exit ${rc}, expected ${EXPECTED}\n${err}")
endif()
if(DEFINED MESSAGE AND NOT err MATCHES "${MESSAGE}")
  message(FATAL_ERROR "${CMD} ${ARGS}: stderr does not match '${MESSAGE}':\n${err}")
endif()
