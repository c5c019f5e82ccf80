// The library's version: the one place it is written. CMakeLists.txt reads it from here for
// project(VERSION), the CLI prints it (--version), and the Python package's __version__ is it.
#pragma once

#define DGTEX_VERSION_MAJOR 0
#define DGTEX_VERSION_MINOR 2
#define DGTEX_VERSION_PATCH 0
#define DGTEX_VERSION_STRING "0.2.0"

namespace dgtex {
inline constexpr const char* version = DGTEX_VERSION_STRING;
}  // namespace dgtex
