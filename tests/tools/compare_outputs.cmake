# Runs CMD twice — with ARGS_A writing OUT_A and with ARGS_B writing OUT_B (each must exit 0) —
# and fails unless the two files are byte-identical (EXPECT=same) or not (EXPECT=different).
foreach(side A B)
  separate_arguments(args UNIX_COMMAND "${ARGS_${side}}")
  file(REMOVE "${OUT_${side}}")
  execute_process(COMMAND ${CMD} ${args} -o ${OUT_${side}} RESULT_VARIABLE rc OUTPUT_QUIET
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${CMD} ${ARGS_${side}}: exit ${rc}: ${err}")
  endif()
  file(SHA256 "${OUT_${side}}" hash_${side})
endforeach()
if(EXPECT STREQUAL "same" AND NOT hash_A STREQUAL hash_B)
  message(FATAL_ERROR "expected identical outputs: '${ARGS_A}' and '${ARGS_B}' differ")
elseif(EXPECT STREQUAL "different" AND hash_A STREQUAL hash_B)
  message(FATAL_ERROR "expected different outputs: '${ARGS_A}' and '${ARGS_B}' are identical")
endif()
