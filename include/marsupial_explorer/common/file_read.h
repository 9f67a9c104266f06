// Reading a whole file with a bound: only a regular file (not a directory, FIFO or device such as
// /dev/zero) no larger than a limit is read, so a bad path is a quick, clear error and never an
// unbounded allocation. Thread-safe (no shared state).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace me {

/// Reads all of `path` into *bytes when it is a regular file of at most `max_bytes` bytes.
/// Returns an empty string on success, else why not (naming the path); *bytes is then unchanged.
std::string readRegularFile(const std::string& path, std::size_t max_bytes,
                            std::vector<std::uint8_t>* bytes);

}  // namespace me
