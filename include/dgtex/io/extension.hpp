// A file name's extension, compared without regard to case: "x.EXR" is an EXR file as much as
// "x.exr" (an 8-bit PNG written where a float EXR was asked for would lose data).
#pragma once

#include <algorithm>
#include <cctype>
#include <string_view>

namespace dgtex {

/// Whether `path` ends with `extension` (given in lower case, with its dot: ".exr"), in any case.
inline bool has_extension(std::string_view path, std::string_view extension) {
  if (path.size() < extension.size()) return false;
  const std::string_view tail = path.substr(path.size() - extension.size());
  return std::equal(tail.begin(), tail.end(), extension.begin(), [](char a, char b) {
    return std::tolower(static_cast<unsigned char>(a)) == b;
  });
}

}  // namespace dgtex
