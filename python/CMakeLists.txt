# The Python package `dgtex` (docs/python.md): a pybind11 extension, dgtex._core, that binds the
# library's public stages once each, and the pure-Python package around it (python/dgtex/).
#
# The interpreter: the first of `python3` on PATH and /usr/bin/python3 that imports numpy —
# Debian's python3-numpy and python3-pytest are for /usr/bin/python3, and a python3 earlier
# on PATH without them (a pyenv build, say) could build the module but never test it. Set
# Python3_EXECUTABLE to choose another.
if(NOT DEFINED Python3_EXECUTABLE)
  find_program(dgtex_path_python3 NAMES python3 NO_CACHE)
  foreach(candidate ${dgtex_path_python3} /usr/bin/python3)
    if(EXISTS "${candidate}")
      execute_process(COMMAND "${candidate}" -c "import numpy" RESULT_VARIABLE numpy_missing
                      OUTPUT_QUIET ERROR_QUIET)
      if(numpy_missing EQUAL 0)
        set(Python3_EXECUTABLE "${candidate}" CACHE FILEPATH
            "The Python interpreter the dgtex package is built and tested for")
        break()
      endif()
    endif()
  endforeach()
endif()
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "dgtex: the Python package is not built (it needs python3-dev, "
                 "python3-numpy and pybind11-dev; scripts/install-deps installs them)")
  return()
endif()

# The package is assembled in the build tree as it is installed: PYTHONPATH=<build>/python.
set(DGTEX_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/dgtex)
# NO_EXTRAS: no link-time optimisation (the library it links is not LTO-built; GCC 12 warns
# spuriously at LTO link time) and no strip.
pybind11_add_module(dgtex_python MODULE NO_EXTRAS
  src/module.cpp
  src/arrays.cpp
  src/geometry.cpp
  src/camera.cpp
  src/footprint.cpp
  src/wavefront.cpp
  src/texture.cpp
  src/mesh.cpp
  src/render.cpp
  src/timing.cpp)
set_target_properties(dgtex_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${DGTEX_PYTHON_PACKAGE_DIR})
target_link_libraries(dgtex_python PRIVATE dgtex::dgtex dgtex::render dgtex_build_options)
# pybind11's own headers trip -Wpedantic's extra semicolons under GCC 12; they are SYSTEM.
target_include_directories(dgtex_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)

file(GLOB dgtex_python_files RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/dgtex
     CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dgtex/*)
foreach(f ${dgtex_python_files})
  configure_file(dgtex/${f} ${DGTEX_PYTHON_PACKAGE_DIR}/${f} COPYONLY)
endforeach()

# Where `cmake --install` puts the package, relative to the prefix: the site directory the
# interpreter searches under that prefix (Debian: lib/python3.X/dist-packages for /usr/local;
# elsewhere lib/python3.X/site-packages). Override with -DDGTEX_PYTHON_INSTALL_DIR=….
execute_process(
  COMMAND "${Python3_EXECUTABLE}" -c
    "import sys, sysconfig; v = f'{sys.version_info[0]}.{sys.version_info[1]}'; print(f'lib/python{v}/dist-packages' if sysconfig.get_default_scheme() == 'posix_local' else f'lib/python{v}/site-packages')"
  OUTPUT_VARIABLE dgtex_python_site OUTPUT_STRIP_TRAILING_WHITESPACE)
set(DGTEX_PYTHON_INSTALL_DIR "${dgtex_python_site}" CACHE STRING
    "Where cmake --install puts the dgtex Python package, relative to the prefix")
install(TARGETS dgtex_python LIBRARY DESTINATION ${DGTEX_PYTHON_INSTALL_DIR}/dgtex
        COMPONENT python)
foreach(f ${dgtex_python_files})
  install(FILES dgtex/${f} DESTINATION ${DGTEX_PYTHON_INSTALL_DIR}/dgtex COMPONENT python)
endforeach()

set(DGTEX_PYTHON_BUILD_DIR ${CMAKE_CURRENT_BINARY_DIR} PARENT_SCOPE)
set(DGTEX_PYTHON_TARGET dgtex_python PARENT_SCOPE)
