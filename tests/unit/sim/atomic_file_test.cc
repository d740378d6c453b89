#include "levyswarm/sim/atomic_file.h"

#include <unistd.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace levyswarm::sim {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir() {
  const fs::path dir = fs::temp_directory_path() / ("atomic_file_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

TEST(ReadFile, ReadsBackWhatWasWrittenByteForByte) {
  const fs::path dir = temp_dir();
  const std::string bytes = std::string("line 1\r\nnul \0 here\n\xff", 21);
  write_file_atomically(dir / "f.bin", bytes);
  const auto back = read_file(dir / "f.bin");
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(*back, bytes);
  write_file_atomically(dir / "empty", "");
  EXPECT_EQ(read_file(dir / "empty"), std::string());
  fs::remove_all(dir);
}

TEST(ReadFile, NoneWhereTheFileCannotBeOpened) {
  const fs::path dir = temp_dir();
  EXPECT_FALSE(read_file(dir / "missing").has_value());
  fs::remove_all(dir);
}

TEST(WriteFileAtomically, ReplacesTheOldFileAndLeavesNoTemporary) {
  const fs::path dir = temp_dir();
  write_file_atomically(dir / "f", "old");
  write_file_atomically(dir / "f", "new");
  EXPECT_EQ(read_file(dir / "f"), "new");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace levyswarm::sim
