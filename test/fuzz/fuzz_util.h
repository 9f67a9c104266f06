// Helpers shared by the libFuzzer harnesses (docs/fuzzing.md).
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace me_fuzz {

/// Stops the run with a message: libFuzzer reports the abort as a crash and saves the input.
[[noreturn]] inline void fail(const char* what) {
  std::fprintf(stderr, "fuzz invariant violated: %s\n", what);
  std::abort();
}
#define ME_FUZZ_CHECK(cond)              \
  do {                                   \
    if (!(cond)) ::me_fuzz::fail(#cond); \
  } while (0)

/// A per-process scratch file for the loaders that read a path (in /dev/shm when it exists, so
/// a run does not wear a disk), with the given extension.
inline const std::string& scratchPath(const char* extension) {
  static const std::string path = [extension] {
    const char* dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    return std::string(dir) + "/me_fuzz_" + std::to_string(getpid()) + extension;
  }();
  return path;
}

/// Replaces the scratch file's contents by `size` bytes.
inline void writeScratch(const std::string& path, const std::uint8_t* data, std::size_t size) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) fail("cannot create the scratch file");
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, data + done, size - done);
    if (n <= 0) fail("cannot write the scratch file");
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
}

/// Removes the scratch file when the process exits normally.
struct ScratchRemover {
  std::string path;
  ~ScratchRemover() { std::remove(path.c_str()); }
};

/// Reads little-endian integers from the front of the input; past its end they read as 0.
class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  template <typename T>
  T get() {
    T v{};
    const std::size_t n = std::min(sizeof(T), size_ - pos_);
    std::memcpy(&v, data_ + pos_, n);
    pos_ += n;
    return v;
  }
  std::string bytes(std::size_t n) {
    n = std::min(n, size_ - pos_);
    std::string s(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n;
    return s;
  }
  const std::uint8_t* rest() const { return data_ + pos_; }
  std::size_t remaining() const { return size_ - pos_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

}  // namespace me_fuzz
