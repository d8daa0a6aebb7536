#include "core/io/atomic_file.hpp"

#include <gtest/gtest.h>

#include <ostream>
#include <stdexcept>

#include "core/error.hpp"
#include "tests/support/temp_folder.hpp"

namespace fg {
namespace {

using testing::TempFolder;

size_t files_in(const std::filesystem::path& dir) {
  size_t n = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}

TEST(AtomicFile, WritesCreatesFoldersAndReadsBack) {
  TempFolder dir;
  const std::string binary("a\0b\r\n\xff", 6);
  write_file_atomically(dir / "deep" / "er" / "x.bin", binary);
  EXPECT_EQ(read_file(dir / "deep" / "er" / "x.bin"), binary);
  write_file_atomically(dir / "deep" / "er" / "x.bin",
                        [](std::ostream& out) { out << "replaced " << 42; });
  EXPECT_EQ(read_file(dir / "deep" / "er" / "x.bin"), "replaced 42");
  EXPECT_EQ(files_in(dir / "deep" / "er"), 1u);  // no temporary left behind
}

TEST(AtomicFile, FailedWriteKeepsTheOldContentAndLeavesNoTemporary) {
  TempFolder dir;
  write_file_atomically(dir / "x.txt", std::string("old"));
  EXPECT_THROW(write_file_atomically(dir / "x.txt",
                                     [](std::ostream& out) {
                                       out << "half a fi";
                                       throw std::runtime_error("killed");
                                     }),
               std::runtime_error);
  EXPECT_EQ(read_file(dir / "x.txt"), "old");
  EXPECT_EQ(files_in(dir.path()), 1u);
}

TEST(AtomicFile, UnwritablePlacesAreInputErrorsNamingThePath) {
  TempFolder dir;
  write_file_atomically(dir / "file", std::string("x"));
  // A folder cannot be created where a file is.
  EXPECT_INPUT_ERROR(write_file_atomically(dir / "file" / "y.txt", std::string("y")), "y.txt");
  // A folder cannot be replaced by a file.
  std::filesystem::create_directories(dir / "folder" / "inner");
  EXPECT_INPUT_ERROR(write_file_atomically(dir / "folder", std::string("z")), "folder");
  EXPECT_EQ(files_in(dir.path()), 2u);
}

TEST(ReadFile, MissingFileIsNamed) {
  EXPECT_INPUT_ERROR(read_file("/nonexistent/f.txt"), "/nonexistent/f.txt", "no such file");
  TempFolder dir;
  EXPECT_INPUT_ERROR(read_file(dir.path()), dir.path().string(), "is a folder");
}

}  // namespace
}  // namespace fg
