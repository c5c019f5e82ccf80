# cmake --install --component python into an empty prefix; the installed package must import
# (with only that prefix's site directory on PYTHONPATH) and report the library's version.
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX}
                        --component python
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install --component python failed (${rc})")
endif()
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PREFIX}/${SITE} PYTHONNOUSERSITE=1
          ${PYTHON} -c "import dgtex, os; print(dgtex.__version__); print(os.path.dirname(dgtex.__file__))"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "import dgtex from ${PREFIX}/${SITE} failed: ${err}")
endif()
string(REPLACE "\n" ";" lines "${out}")
list(GET lines 0 version)
list(GET lines 1 where)
if(NOT version STREQUAL VERSION)
  message(FATAL_ERROR "dgtex.__version__ is '${version}', the library is ${VERSION}")
endif()
if(NOT where STREQUAL "${PREFIX}/${SITE}/dgtex")
  message(FATAL_ERROR "imported from ${where}, not the installed ${PREFIX}/${SITE}/dgtex")
endif()
