// The batch tests' shots: one procedural sample case (a few frames, `facegraph sample`), the
// base preset over it, and manifest rows naming the case's files relative to the manifest.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/cli/process.hpp"
#include "tests/support/temp_folder.hpp"

namespace fg::testing {

inline constexpr const char* kManifestHeader =
    "shot,out,source_neutral,source_animation,target_rig,markers,regions,truth,l2\n";

inline std::filesystem::path base_preset() {
  return std::filesystem::path(FACEGRAPH_SOURCE_DIR) / "samples" / "base_retarget.json";
}

// Writes the sample case to DIR/sample (6 frames keep a shot near a second).
inline void make_sample(const std::filesystem::path& dir) {
  const ProcessResult r = run_process(
      {facegraph_binary(), "sample", "--out", (dir / "sample").string(), "--frames", "6"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
}

// A manifest row over DIR/sample; `rig` replaces the target rig folder (e.g. an empty one, for
// a shot that fails), `regions` the regions file.
inline std::string shot_row(const std::string& shot, const std::string& out, const std::string& l2,
                            const std::string& rig = "sample/target",
                            const std::string& regions = "sample/regions.json") {
  return shot + "," + out + ",sample/source/neutral.obj,sample/source/frames," + rig +
         ",sample/markers.json," + regions + ",sample/truth," + l2 + "\n";
}

inline nlohmann::json read_json(const std::filesystem::path& file) {
  return nlohmann::json::parse(read_text(file));
}

// `facegraph batch PRESET --manifest MANIFEST ARGS...`
inline ProcessResult run_batch(const std::filesystem::path& manifest,
                               const std::vector<std::string>& args = {},
                               const std::map<std::string, std::string>& env = {}) {
  std::vector<std::string> argv = {facegraph_binary(), "batch", base_preset().string(),
                                   "--manifest", manifest.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  return run_process(argv, env);
}

// Expects OUT to hold a successful shot: its outputs, log and a "done" record with a key.
inline void expect_shot_done(const std::filesystem::path& out, const std::string& job = "local") {
  for (const char* file : {"report.json", "weights.csv", "rig.glb", "facegraph.log"})
    EXPECT_TRUE(std::filesystem::is_regular_file(out / file)) << out / file;
  ASSERT_TRUE(std::filesystem::is_regular_file(out / "batch.json")) << out;
  const nlohmann::json record = read_json(out / "batch.json");
  EXPECT_EQ(record["status"], "done") << record.dump();
  EXPECT_EQ(record["exit_code"], 0);
  EXPECT_EQ(record["job"], job);
  EXPECT_EQ(record["key"].get<std::string>().size(), 32u);
  EXPECT_EQ(read_json(out / "report.json")["summary"]["frames"], 6);
}

}  // namespace fg::testing
