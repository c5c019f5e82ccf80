// Whether two paths name one existing file: an output that would overwrite a command's input.
#pragma once

#include <filesystem>
#include <string>
#include <system_error>

namespace dgtex::cli {

inline bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  return std::filesystem::equivalent(a, b, ec) && !ec;
}

}  // namespace dgtex::cli
