// SPDX-License-Identifier: MIT
#include "output.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "araplus/error.h"

namespace ara {
namespace {

// False with errno set when a write fails.
bool write_all(int fd, std::string_view text) {
  while (!text.empty()) {
    const ssize_t n = ::write(fd, text.data(), text.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    text.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

}  // namespace

void write_stdout(std::string_view text) {
  if (!write_all(STDOUT_FILENO, text)) {
    throw WriteError(
        fmt::format("cannot write the answer to standard output: {}", std::strerror(errno)));
  }
}

void write_file(const std::string& path, std::string_view text) {
  const auto fail = [&](int error) {
    return araplus::Error(fmt::format("cannot write {}: {}", path, std::strerror(error)));
  };
  // A device or a pipe (/dev/stdout, a FIFO) is written in place: renaming a
  // file over it would replace it.
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_TRUNC);
    if (fd < 0) throw fail(errno);
    const bool ok = write_all(fd, text);
    const int error = errno;
    if (::close(fd) != 0 && ok) throw fail(errno);
    if (!ok) throw fail(error);
    return;
  }
  std::string pattern = path + ".XXXXXX";
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) throw fail(errno);
  // mkstemp makes the file private; a picture is read like any other file.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  bool ok = ::fchmod(fd, 0666 & ~mask) == 0 && write_all(fd, text) && ::fsync(fd) == 0;
  int error = errno;
  if (::close(fd) != 0 && ok) {
    ok = false;
    error = errno;
  }
  if (ok && ::rename(name.data(), path.c_str()) != 0) {
    ok = false;
    error = errno;
  }
  if (!ok) {
    ::unlink(name.data());
    throw fail(error);
  }
}

}  // namespace ara
