// common/file_util.h: IsDir / IsFile answer without throwing.
#include "common/file_util.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace brhpo {
namespace {

namespace fs = std::filesystem;

TEST(FileUtil, TellsFoldersFromFilesAndMissingPaths) {
  const fs::path dir =
      fs::temp_directory_path() / ("brhpo_file_util_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "a.txt";
  std::ofstream(file) << "x";
  EXPECT_TRUE(IsDir(dir));
  EXPECT_FALSE(IsFile(dir));
  EXPECT_TRUE(IsFile(file));
  EXPECT_FALSE(IsDir(file));
  EXPECT_FALSE(IsDir(dir / "missing"));
  EXPECT_FALSE(IsFile(dir / "missing"));
  EXPECT_FALSE(IsDir(file / "below_a_file"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace brhpo
