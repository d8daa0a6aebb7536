// Test helpers: a fresh temporary folder per test, removed afterwards, and small file writers.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace fg::testing {

// A folder under the system temp dir, unique per process and test, deleted on destruction.
class TempFolder {
 public:
  TempFolder() {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = "facegraph-" + std::to_string(::getpid()) + "-";
    if (info) name += std::string(info->test_suite_name()) + "-" + info->name();
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

inline std::filesystem::path fixture(const std::string& name) {
  return std::filesystem::path(FACEGRAPH_SOURCE_DIR) / "tests" / "data" / name;
}

inline std::filesystem::path shared_data(const std::string& name) {
  return std::filesystem::path(FACEGRAPH_DATA_DIR) / name;
}

}  // namespace fg::testing

// Expects `statement` to throw fg::InputError whose message contains every one of the strings.
#define EXPECT_INPUT_ERROR(statement, ...)                                            \
  do {                                                                                \
    try {                                                                             \
      statement;                                                                      \
      ADD_FAILURE() << "expected fg::InputError from " #statement;                    \
    } catch (const fg::InputError& e) {                                               \
      for (const std::string& part : std::initializer_list<std::string>{__VA_ARGS__}) \
        EXPECT_NE(std::string(e.what()).find(part), std::string::npos)                \
            << "message: " << e.what() << "\nmissing: " << part;                      \
    }                                                                                 \
  } while (0)

namespace fg::testing {

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace fg::testing
