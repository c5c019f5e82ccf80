# Renders a tiny image to OUT (an upper-case .EXR) with AOVs, which only an EXR can hold, and
# checks that the file is an OpenEXR (magic 76 2f 31 01), not an 8-bit image.
file(REMOVE ${OUT})
execute_process(COMMAND ${CMD} render -q --width 8 --height 8 --aov uv -o ${OUT}
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "render to ${OUT}: exit ${rc}: ${err}")
endif()
file(READ ${OUT} magic LIMIT 4 HEX)
if(NOT magic STREQUAL "762f3101")
  message(FATAL_ERROR "${OUT} starts with ${magic}, not the OpenEXR magic 762f3101")
endif()
