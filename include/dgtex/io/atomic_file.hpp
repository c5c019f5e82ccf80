// Every file dgtex writes is written atomically: to a temporary sibling of the target (same
// directory, same extension, so that a writer that picks the format by extension still sees it),
// flushed to the disk (fsync), then renamed over the target, and the directory entry flushed
// too. A failed or interrupted write — or a crash of the machine just after — never leaves a
// half-written file under the target's name, and never destroys what was there.
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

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

/// Flushes the finished `tmp` to the disk and renames it over `path`; on failure removes `tmp`.
/// An error message, or empty.
inline std::string commit_file(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  const int fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    const std::string why = std::strerror(errno);
    if (fd >= 0) ::close(fd);
    std::filesystem::remove(tmp, ec);
    return path + ": cannot write (flushing to the disk failed: " + why + ")";
  }
  ::close(fd);
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return path + ": cannot write (rename failed)";
  }
  // The rename itself reaches the disk with the directory (best effort: the file is in place
  // either way, and some file systems refuse fsync on a directory).
  std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (dir.empty()) dir = ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  return {};
}

/// Writes `text` to `path` atomically, every write checked. An error message, or empty.
inline std::string write_text_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = temporary_sibling(path);
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) return path + ": cannot write";
    out << text;
    out.close();  // flushes; a failed write or close leaves the stream failed
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      return path + ": write failed";
    }
  }
  return commit_file(tmp, path);
}

}  // namespace dgtex
