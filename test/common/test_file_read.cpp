// readRegularFile: only regular files within the limit are read; anything else is a quick error.
#include "marsupial_explorer/common/file_read.h"

#include "temp_dir.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

namespace me {
namespace {

using test::TempDir;

TEST(FileRead, ReadsARegularFile) {
  TempDir dir;
  test::writeText(dir.file("a"), "hello");
  std::vector<std::uint8_t> bytes;
  ASSERT_EQ(readRegularFile(dir.file("a"), 100, &bytes), "");
  EXPECT_EQ(std::string(bytes.begin(), bytes.end()), "hello");
  test::writeText(dir.file("empty"), "");
  ASSERT_EQ(readRegularFile(dir.file("empty"), 100, &bytes), "");
  EXPECT_TRUE(bytes.empty());
}

TEST(FileRead, RefusesDevicesDirectoriesPipesAndMissingFilesLeavingTheOutputAlone) {
  TempDir dir;
  const std::vector<std::uint8_t> before = {1, 2, 3};
  std::vector<std::uint8_t> bytes = before;
  auto expectRefused = [&](const std::string& path, const std::string& why) {
    const std::string error = readRegularFile(path, 1 << 20, &bytes);
    EXPECT_NE(error.find(why), std::string::npos) << path << ": " << error;
    EXPECT_EQ(bytes, before);
  };
  expectRefused("/dev/zero", "is a device, not a regular file");
  expectRefused(dir.path(), "is a directory, not a regular file");
  expectRefused(dir.file("missing"), "cannot open");
  expectRefused("", "empty path");
  ASSERT_EQ(::mkfifo(dir.file("fifo").c_str(), 0600), 0);
  expectRefused(dir.file("fifo"), "is a pipe");  // and does not wait for a writer
}

TEST(FileRead, RefusesAFileLargerThanTheLimit) {
  TempDir dir;
  test::writeText(dir.file("big"), std::string(101, 'x'));
  std::vector<std::uint8_t> bytes;
  const std::string error = readRegularFile(dir.file("big"), 100, &bytes);
  EXPECT_NE(error.find("101 bytes, more than the limit of 100"), std::string::npos) << error;
  EXPECT_TRUE(bytes.empty());
}

}  // namespace
}  // namespace me
