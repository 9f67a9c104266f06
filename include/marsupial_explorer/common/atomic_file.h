// Writing a file so that the target holds either its old bytes or all of the new ones, never a
// partial file: the bytes go to a unique temp file in the target's directory (mkstemp), every
// write is checked, the file is fsynced, renamed over the target, and the directory fsynced. On
// any failure the temp file is removed and the target is untouched. Thread-safe (no shared state).
#pragma once

#include <cstddef>
#include <functional>
#include <string>

namespace me {

/// Writes `size` bytes to `path` atomically. Returns an empty string on success, else why not
/// (naming the path). Refuses an empty path and a path that is a directory.
std::string writeFileAtomically(const std::string& path, const void* data, std::size_t size);

/// Writes into a temp file through a library's own writer, then commits it over the target.
/// `write_temp` gets the temp path (an empty file, closed, with the target's extension so
/// format-by-extension writers such as cv::imwrite pick the same format) and returns an empty
/// string on success, else why not; an exception it throws counts as a failure. Returns an empty
/// string on success, else why not (naming the path).
using TempFileWriter = std::function<std::string(const std::string& temp_path)>;
std::string writeFileAtomically(const std::string& path, const TempFileWriter& write_temp);

}  // namespace me
