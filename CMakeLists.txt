cmake_minimum_required(VERSION 3.25)
# The version is written once, in include/dgtex/version.hpp.
file(STRINGS include/dgtex/version.hpp dgtex_version_line REGEX "define DGTEX_VERSION_STRING")
string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" dgtex_version "${dgtex_version_line}")
project(dgtex VERSION ${dgtex_version} LANGUAGES CXX
        DESCRIPTION "Differential geometry of texture mapping and shading")

option(DGTEX_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(DGTEX_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(DGTEX_BUILD_TOOLS "Build the dgtex command line" ${PROJECT_IS_TOP_LEVEL})
option(DGTEX_BUILD_EXAMPLES "Build the example programs (examples/)" ${PROJECT_IS_TOP_LEVEL})
option(DGTEX_WERROR "Treat warnings in dgtex's own code as errors" OFF)
option(DGTEX_BUILD_FUZZERS "Build the libFuzzer targets (Clang only)" OFF)
option(DGTEX_PYTHON "Build the Python package (import dgtex) when pybind11 and Python are found" ON)
option(DGTEX_NATIVE "Optimise for the building machine's CPU (-march=native); not portable" OFF)
if(DGTEX_NATIVE)
  add_compile_options(-march=native)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# OpenImageIO by pkg-config: Debian 12's OpenImageIOConfig.cmake references /usr/include/opencv4
# and the openimageio-tools binaries, which a plain libopenimageio-dev install lacks.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET GLOBAL OpenImageIO)
find_package(tinyobjloader REQUIRED)
find_package(TinyGLTF REQUIRED)

# Options for dgtex's own targets only; dependencies come in as SYSTEM includes. Warnings; and
# -fno-math-errno: nothing here reads errno, and without it every std::sqrt carries a branch to
# the library call that would set it (the neighbourhood kernel has four square roots).
# -fno-trapping-math: nothing here reads the floating-point exception flags either, and without
# it GCC will not turn a select such as `len2 > 0 ? w / √len2 : 1` into branch-free code, so
# the batched kernels' loops over points would not vectorise.
add_library(dgtex_build_options INTERFACE)
target_compile_options(dgtex_build_options INTERFACE -Wall -Wextra -Wpedantic -fno-math-errno
                       -fno-trapping-math
                       $<$<BOOL:${DGTEX_WERROR}>:-Werror>)

# Executables link only the shared libraries they use: OpenImageIO alone brings in ~260 (OpenCV,
# GDCM, …), whose loading and relocation took 0.5–0.8 s per test process under the sanitizers
# (one per CTest test, over 300). Debian's linker does not default to it (Ubuntu's does).
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_link_options(LINKER:--as-needed)
endif()

add_subdirectory(src)

if(DGTEX_BUILD_TOOLS)
  add_subdirectory(tools/dgtex)
endif()
if(DGTEX_PYTHON)
  add_subdirectory(python)
endif()
if(DGTEX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DGTEX_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(DGTEX_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(DGTEX_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# Install: headers, the library and an exported package for find_package(dgtex CONFIG).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(DIRECTORY include/dgtex DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS dgtex dgtex_render EXPORT dgtexTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT dgtexTargets NAMESPACE dgtex:: FILE dgtexTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dgtex)
configure_package_config_file(cmake/dgtexConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/dgtexConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dgtex)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/dgtexConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dgtexConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/dgtexConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dgtex)
