// Every file dgtex writes is written atomically: to a temporary sibling of the target (same
// directory, same extension, so that a writer that picks the format by extension still sees it),
// then renamed over the target. A failed or interrupted write never leaves a half-written file
// under the target's name, and never destroys what was there.
#pragma once

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace dgtex {

/// "dir/.name.tmp<pid>-<n>.ext" for "dir/name.ext".
inline std::string temporary_sibling(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path p(path);
  // Appended piece by piece: GCC 12's -Wrestrict misfires on a chain of operator+ here.
  std::string name(1, '.');
  name.append(p.stem().string());
  name.append(".tmp");
  name.append(std::to_string(::getpid()));
  name.push_back('-');
  name.append(std::to_string(counter++));
  name.append(p.extension().string());
  return (p.parent_path() / name).string();
}

/// Renames `tmp` over `path`; on failure removes `tmp`. An error message, or empty.
inline std::string commit_file(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (!ec) return {};
  std::filesystem::remove(tmp, ec);
  return path + ": cannot write (rename failed)";
}

/// Writes `text` to `path` atomically, every write checked. An error message, or empty.
inline std::string write_text_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = temporary_sibling(path);
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) return path + ": cannot write";
    out << text;
    out.flush();
    if (!out) {
      out.close();
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      return path + ": write failed";
    }
  }
  return commit_file(tmp, path);
}

}  // namespace dgtex
