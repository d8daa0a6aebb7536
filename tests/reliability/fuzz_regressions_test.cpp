// Every input a fuzz target once crashed on (tests/data/fuzz_regressions/<target>/) goes through
// the same reader calls as the fuzz target (fuzz/fuzz_readers.hpp), in this build: each must
// give a clean InputError / PresetError or succeed.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "core/io/atomic_file.hpp"
#include "fuzz/fuzz_readers.hpp"

namespace {

namespace fs = std::filesystem;
using ReadInput = void (*)(const uint8_t*, size_t);

const std::map<std::string, ReadInput>& fuzz_targets() {
  static const std::map<std::string, ReadInput> targets = {
      {"marker_csv", fg::fuzz::read_marker_csv_input},
      {"trc", fg::fuzz::read_trc_input},
      {"weights_csv", fg::fuzz::read_weights_csv_input},
      {"case_json", fg::fuzz::read_case_json_input},
      {"obj", fg::fuzz::read_obj_input},
      {"gltf", fg::fuzz::read_gltf_input},
      {"preset", fg::fuzz::read_preset_input},
      {"preset_structure", fg::fuzz::read_structured_preset_input}};
  return targets;
}

const fs::path kRegressions =
    fs::path(FACEGRAPH_SOURCE_DIR) / "tests" / "data" / "fuzz_regressions";

void run_folder(const fs::path& folder, ReadInput read, int& count) {
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    if (!entry.is_regular_file() || entry.path().filename() == "README.md") continue;
    SCOPED_TRACE(entry.path().string());
    const std::string bytes = fg::read_file(entry.path());
    EXPECT_NO_THROW(read(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
    ++count;
  }
}

TEST(FuzzRegressions, EveryKeptInputReadsOrFailsCleanly) {
  int count = 0;
  for (const auto& [target, read] : fuzz_targets())
    if (fs::is_directory(kRegressions / target)) run_folder(kRegressions / target, read, count);
  RecordProperty("inputs", count);
}

TEST(FuzzRegressions, EveryFolderNamesAFuzzTarget) {
  for (const fs::directory_entry& entry : fs::directory_iterator(kRegressions)) {
    if (entry.is_directory()) {
      EXPECT_TRUE(fuzz_targets().count(entry.path().filename().string()))
          << entry.path() << " is not the name of a fuzz target";
    }
  }
}

// The seed corpora must also pass: they are real files each reader accepts or rejects cleanly.
TEST(FuzzRegressions, SeedCorporaReadOrFailCleanly) {
  const fs::path corpus = fs::path(FACEGRAPH_SOURCE_DIR) / "fuzz" / "corpus";
  int count = 0;
  for (const auto& [target, read] : fuzz_targets()) {
    ASSERT_TRUE(fs::is_directory(corpus / target)) << corpus / target;
    run_folder(corpus / target, read, count);
  }
  EXPECT_GT(count, 10);
}

}  // namespace
