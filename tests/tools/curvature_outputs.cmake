# dgtex curvature's outputs (issue #26): an output that is the input is a usage error that
# leaves the input alone; the PLY and the PNG are all or nothing (a PNG that cannot be written
# leaves the old PLY as it was), and no temporary file is left behind.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
file(COPY ${MESH} DESTINATION ${WORK})
get_filename_component(name ${MESH} NAME)
set(input ${WORK}/${name})
file(SHA256 ${input} before)
execute_process(COMMAND ${CMD} curvature ${input} -o ${input} RESULT_VARIABLE rc
                OUTPUT_QUIET ERROR_VARIABLE err)
file(SHA256 ${input} after)
if(NOT err MATCHES "^dgtex curvature: an output is the input")
  message(FATAL_ERROR "curvature -o <its input>: unexpected message: ${err}")
endif()
if(NOT rc EQUAL 2 OR NOT before STREQUAL after)
  message(FATAL_ERROR "curvature -o <its input>: exit ${rc} (expected 2), input changed: "
                      "${before} -> ${after}")
endif()
file(WRITE ${WORK}/old.ply "the old file\n")
execute_process(COMMAND ${CMD} curvature ${input} -o ${WORK}/old.ply --png /nonexistent-dir/x.png
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
file(READ ${WORK}/old.ply kept)
if(NOT rc EQUAL 1 OR NOT kept STREQUAL "the old file\n")
  message(FATAL_ERROR "curvature with an unwritable --png: exit ${rc} (expected 1); old.ply now "
                      "'${kept}'")
endif()
if(NOT err MATCHES "/nonexistent-dir/x.png")
  message(FATAL_ERROR "the error does not name the PNG: ${err}")
endif()
file(GLOB left ${WORK}/.*)
if(left)
  message(FATAL_ERROR "temporary files left behind: ${left}")
endif()
# Both written when both can be.
execute_process(COMMAND ${CMD} curvature ${input} -o ${WORK}/new.ply --png ${WORK}/new.png
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
if(NOT rc EQUAL 0 OR NOT EXISTS ${WORK}/new.ply OR NOT EXISTS ${WORK}/new.png)
  message(FATAL_ERROR "curvature -o new.ply --png new.png: exit ${rc}")
endif()
