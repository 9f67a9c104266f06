// writeFileAtomically: the target holds its old bytes or all the new ones; no temp file survives.
#include "marsupial_explorer/common/atomic_file.h"

#include "temp_dir.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

namespace me {
namespace {

using test::readText;
using test::TempDir;
using test::writeText;

TEST(AtomicFile, WritesANewFileAndReplacesAnOldOne) {
  TempDir dir;
  const std::string path = dir.file("map.bin");
  EXPECT_EQ(writeFileAtomically(path, "first", 5), "");
  EXPECT_EQ(readText(path), "first");
  EXPECT_EQ(writeFileAtomically(path, "second!", 7), "");
  EXPECT_EQ(readText(path), "second!");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"map.bin"});
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);  // not mkstemp's 0600
}

TEST(AtomicFile, KeepsTheTargetsPermissions) {
  TempDir dir;
  const std::string path = dir.file("map.bin");
  writeText(path, "old");
  ASSERT_EQ(::chmod(path.c_str(), 0640), 0);
  ASSERT_EQ(writeFileAtomically(path, "new", 3), "");
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
}

TEST(AtomicFile, AFailedWriteLeavesTheOldFileByteIdenticalAndNoTempFile) {
  TempDir dir;
  const std::string path = dir.file("map.bin");
  const std::string old_bytes(3000, 'o');
  writeText(path, old_bytes);
  const std::string big(100000, 'n');
  std::string error;
  {
    test::FileSizeLimit full_disk(8192);  // the temp file's writes fail past 8 KiB
    error = writeFileAtomically(path, big.data(), big.size());
  }
  EXPECT_NE(error.find("failed"), std::string::npos) << error;
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_EQ(readText(path), old_bytes);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"map.bin"});
}

TEST(AtomicFile, AFailingWriterCallbackLeavesTheOldFileAndNoTempFile) {
  TempDir dir;
  const std::string path = dir.file("grid.png");
  writeText(path, "old png");
  std::string seen_temp;
  const std::string error = writeFileAtomically(path, [&](const std::string& temp) {
    seen_temp = temp;
    writeText(temp, "half a");  // a partial write, then the library reports a failure
    return std::string("disk full");
  });
  EXPECT_NE(error.find("disk full"), std::string::npos) << error;
  EXPECT_EQ(readText(path), "old png");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"grid.png"});
  // The temp file sits beside the target and keeps its extension (cv::imwrite picks by it).
  EXPECT_EQ(seen_temp.substr(0, dir.path().size()), dir.path());
  EXPECT_EQ(seen_temp.substr(seen_temp.size() - 4), ".png");
}

TEST(AtomicFile, AThrowingWriterCallbackIsAFailure) {
  TempDir dir;
  const std::string path = dir.file("cloud.pcd");
  writeText(path, "old");
  const std::string error = writeFileAtomically(path, [](const std::string&) -> std::string {
    throw std::runtime_error("[pcl::PCDWriter::writeBinary] Error during open!");
  });
  EXPECT_NE(error.find("Error during open"), std::string::npos) << error;
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_EQ(readText(path), "old");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"cloud.pcd"});
}

TEST(AtomicFile, AWriterCallbackCommitsWhatItWrote) {
  TempDir dir;
  const std::string path = dir.file("cloud.pcd");
  writeText(path, "old");
  EXPECT_EQ(writeFileAtomically(path,
                                [](const std::string& temp) {
                                  writeText(temp, "new cloud");
                                  return std::string();
                                }),
            "");
  EXPECT_EQ(readText(path), "new cloud");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"cloud.pcd"});
}

TEST(AtomicFile, RefusesAnEmptyPathAndADirectory) {
  TempDir dir;
  EXPECT_EQ(writeFileAtomically("", "x", 1), "empty output path");
  const std::string error = writeFileAtomically(dir.path(), "x", 1);
  EXPECT_NE(error.find("is a directory"), std::string::npos) << error;
  EXPECT_NE(writeFileAtomically(dir.path() + "/", "x", 1).find("is a directory"),
            std::string::npos);
  bool called = false;
  EXPECT_EQ(writeFileAtomically("",
                                [&](const std::string&) {
                                  called = true;
                                  return std::string();
                                }),
            "empty output path");
  EXPECT_FALSE(called);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(AtomicFile, AMissingDirectoryIsAClearError) {
  TempDir dir;
  const std::string error = writeFileAtomically(dir.file("no/such/dir/map.bin"), "x", 1);
  EXPECT_NE(error.find("cannot create a temp file"), std::string::npos) << error;
  EXPECT_TRUE(dir.entries().empty());
}

}  // namespace
}  // namespace me
