# A command whose output goes into a directory it may not write (issue #26): it must exit 1
# naming the output (a path in that directory), leave the file already there byte for byte, and leave no temporary beside
# it. Root may write anywhere, so as root the command runs as user `nobody` (setpriv), from a
# copy of the binary in a fresh world-readable directory (the build tree may not be reachable
# for that user). Inputs must be readable by anyone.
#   CMD      the dgtex binary
#   ARGS     its arguments (space-separated): @DIR@ stands for the read-only directory, @WORK@
#            for the world-readable one beside it (inputs)
#   OUTPUT   the previous output's file name in @DIR@
#   PREPARE  optional: arguments of a first run, as the current user, that writes the inputs
#            into @WORK@ (merge's crops)
separate_arguments(ARGS UNIX_COMMAND "${ARGS}")
separate_arguments(PREPARE UNIX_COMMAND "${PREPARE}")
string(RANDOM LENGTH 8 tag)
set(work "/tmp/dgtex-read-only-${tag}")
set(dir "${work}/out")
file(MAKE_DIRECTORY "${dir}")
file(COPY "${CMD}" DESTINATION "${work}")
get_filename_component(exe_name "${CMD}" NAME)
foreach(sub ARGS PREPARE)
  string(REPLACE "@DIR@" "${dir}" ${sub} "${${sub}}")
  string(REPLACE "@WORK@" "${work}" ${sub} "${${sub}}")
endforeach()
if(PREPARE)
  execute_process(COMMAND "${CMD}" ${PREPARE} RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    file(REMOVE_RECURSE "${work}")
    message(FATAL_ERROR "${exe_name} ${PREPARE}: exit ${rc}\n${err}")
  endif()
endif()
set(old "${dir}/${OUTPUT}")
file(WRITE "${old}" "the previous output, which must survive\n")
file(MD5 "${old}" old_md5)
file(CHMOD_RECURSE "${work}" PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ
                   GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
file(CHMOD_RECURSE "${dir}" PERMISSIONS OWNER_READ OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                   WORLD_READ WORLD_EXECUTE)

execute_process(COMMAND id -u OUTPUT_VARIABLE uid OUTPUT_STRIP_TRAILING_WHITESPACE)
set(prefix)
if(uid STREQUAL "0")
  find_program(SETPRIV setpriv REQUIRED)
  set(prefix ${SETPRIV} --reuid=65534 --regid=65534 --clear-groups)
endif()
execute_process(COMMAND ${prefix} "${work}/${exe_name}" ${ARGS} RESULT_VARIABLE rc
                OUTPUT_QUIET ERROR_VARIABLE err)

file(GLOB left RELATIVE "${dir}" "${dir}/*" "${dir}/.*")
file(MD5 "${old}" new_md5)
file(CHMOD_RECURSE "${work}" PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE)
file(REMOVE_RECURSE "${work}")

if(NOT rc EQUAL 1)
  message(FATAL_ERROR "${exe_name} ${ARGS}: exit ${rc}, expected 1\n${err}")
endif()
string(FIND "${err}" "${dir}/" named)
if(named LESS 0)
  message(FATAL_ERROR "${exe_name} ${ARGS}: stderr does not name the output in ${dir}:\n${err}")
endif()
if(NOT new_md5 STREQUAL old_md5)
  message(FATAL_ERROR "${exe_name} ${ARGS}: the previous ${OUTPUT} was changed")
endif()
if(NOT left STREQUAL "${OUTPUT}")
  message(FATAL_ERROR "${exe_name} ${ARGS}: the directory holds '${left}', not only ${OUTPUT}")
endif()
