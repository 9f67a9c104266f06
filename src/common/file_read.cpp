#include "marsupial_explorer/common/file_read.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace me {

namespace {
const char* kindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISFIFO(mode)) return "a pipe";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}
}  // namespace

std::string readRegularFile(const std::string& path, std::size_t max_bytes,
                            std::vector<std::uint8_t>* bytes) {
  const std::string name = "'" + path + "'";
  if (path.empty()) return "empty path";
  // O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return "cannot open " + name + ": " + std::strerror(errno);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) return "cannot stat " + name + ": " + std::strerror(errno);
  if (!S_ISREG(st.st_mode)) return name + " is " + kindOf(st.st_mode) + ", not a regular file";
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size > max_bytes) {
    return name + " has " + std::to_string(size) + " bytes, more than the limit of " +
           std::to_string(max_bytes);
  }
  std::vector<std::uint8_t> out(static_cast<std::size_t>(size));
  std::size_t got = 0;
  while (got < out.size()) {
    const ssize_t n = ::read(fd, out.data() + got, out.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return "reading " + name + " failed: " + std::strerror(errno);
    if (n == 0) return name + " shrank while being read";
    got += static_cast<std::size_t>(n);
  }
  *bytes = std::move(out);
  return "";
}

}  // namespace me
