#include "marsupial_explorer/common/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <vector>

namespace me {

namespace {

std::string quoted(const std::string& path) { return "'" + path + "'"; }
std::string errnoText() { return std::strerror(errno); }

/// Empty when `path` may be written, else why not.
std::string checkTarget(const std::string& path) {
  if (path.empty()) return "empty output path";
  struct stat st {};
  if (path.back() == '/' || (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))) {
    return quoted(path) + " is a directory, not a file";
  }
  return "";
}

std::string directoryOf(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

std::string baseNameOf(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

/// ".png" of "grid.png"; empty for "grid", ".hidden" or an implausibly long suffix.
std::string extensionOf(const std::string& name) {
  const std::size_t dot = name.find_last_of('.');
  if (dot == std::string::npos || dot == 0 || name.size() - dot > 16) return "";
  return name.substr(dot);
}

/// A unique file beside the target, removed on destruction unless committed.
class TempFile {
 public:
  explicit TempFile(const std::string& target) : target_(target) {
    const std::string name = baseNameOf(target);
    const std::string ext = extensionOf(name);
    std::string pattern = directoryOf(target) + "/." + name + ".tmp-XXXXXX" + ext;
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    fd_ = ::mkstemps(buf.data(), static_cast<int>(ext.size()));
    if (fd_ < 0) {
      error_ = "cannot create a temp file beside " + quoted(target) + ": " + errnoText();
      return;
    }
    path_.assign(buf.data());
    // The new file gets the old one's permissions, else rw-r--r-- (mkstemp makes it rw-------).
    struct stat st {};
    const mode_t mode = ::stat(target.c_str(), &st) == 0 ? (st.st_mode & 07777) : 0644;
    if (::fchmod(fd_, mode) != 0) error_ = "cannot set the mode of " + quoted(path_);
  }
  ~TempFile() {
    closeFd();
    if (!path_.empty() && !committed_) ::unlink(path_.c_str());
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;

  const std::string& error() const { return error_; }
  const std::string& path() const { return path_; }
  int fd() const { return fd_; }
  bool closeFd() {
    if (fd_ < 0) return true;
    const bool ok = ::close(fd_) == 0;
    fd_ = -1;
    return ok;
  }
  bool reopen() {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CLOEXEC);
    return fd_ >= 0;
  }

  /// fsync, close, rename over the target, fsync the directory. Empty on success.
  std::string commit() {
    if (::fsync(fd_) != 0) return "cannot sync " + quoted(path_) + ": " + errnoText();
    if (!closeFd()) return "cannot close " + quoted(path_) + ": " + errnoText();
    if (::rename(path_.c_str(), target_.c_str()) != 0) {
      return "cannot rename " + quoted(path_) + " to " + quoted(target_) + ": " + errnoText();
    }
    committed_ = true;
    const int dir = ::open(directoryOf(target_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir < 0) return "wrote " + quoted(target_) + " but cannot open its directory to sync it";
    const bool synced = ::fsync(dir) == 0 || errno == EINVAL;  // EINVAL: no sync on this fs
    ::close(dir);
    return synced ? "" : "wrote " + quoted(target_) + " but cannot sync its directory";
  }

 private:
  std::string target_;
  std::string path_;
  std::string error_;
  int fd_ = -1;
  bool committed_ = false;
};

std::string writeAll(int fd, const char* p, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return n < 0 ? errnoText() : "no progress";
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return "";
}

}  // namespace

std::string writeFileAtomically(const std::string& path, const void* data, std::size_t size) {
  if (std::string why = checkTarget(path); !why.empty()) return why;
  TempFile temp(path);
  if (!temp.error().empty()) return temp.error();
  if (std::string why = writeAll(temp.fd(), static_cast<const char*>(data), size); !why.empty()) {
    return "writing " + quoted(path) + " failed (" + why + "); the old file is unchanged";
  }
  return temp.commit();
}

std::string writeFileAtomically(const std::string& path, const TempFileWriter& write_temp) {
  if (std::string why = checkTarget(path); !why.empty()) return why;
  TempFile temp(path);
  if (!temp.error().empty()) return temp.error();
  temp.closeFd();
  std::string why;
  try {
    why = write_temp(temp.path());
  } catch (const std::exception& e) {
    why = e.what();
    if (why.empty()) why = "the writer threw";
  }
  if (!why.empty())
    return "writing " + quoted(path) + " failed (" + why + "); the old file is unchanged";
  if (!temp.reopen()) return "the writer left no file at " + quoted(temp.path());
  return temp.commit();
}

}  // namespace me
