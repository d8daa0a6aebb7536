// The Khronos glTF validator (npm package gltf-validator, installed by scripts/test.sh with
// `npm ci --prefix tests/gltf_validator`), run by the tests over the glTF files they write.
// FACEGRAPH_GLTF_VALIDATOR may name another node script; FACEGRAPH_REQUIRE_GLTF_VALIDATOR=1 (set
// by CI) turns "not installed" from a skip into a failure.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace fg::testing {

// The validator script to run, or "" when it is not installed (the reason in `why`).
inline std::string gltf_validator_script(std::string& why) {
  namespace fs = std::filesystem;
  if (const char* script = std::getenv("FACEGRAPH_GLTF_VALIDATOR"); script && *script)
    return script;
  const fs::path folder = fs::path(FACEGRAPH_SOURCE_DIR) / "tests" / "gltf_validator";
  if (!fs::exists(folder / "node_modules" / "gltf-validator")) {
    why = "the Khronos glTF validator is not installed: npm ci --prefix " + folder.string();
    return "";
  }
  if (std::system("node --version >/dev/null 2>&1") != 0) {
    why = "node is not on PATH (the Khronos glTF validator runs on Node.js)";
    return "";
  }
  return (folder / "validate.js").string();
}

inline bool gltf_validator_required() {
  const char* required = std::getenv("FACEGRAPH_REQUIRE_GLTF_VALIDATOR");
  return required && std::string(required) == "1";
}

// Runs the validator over `files`: a failure (with its report) on any error; a skip (or a
// failure where required) when the validator is not installed. Use as
// `FG_EXPECT_GLTF_VALID({...})`; it may return from the test.
#define FG_EXPECT_GLTF_VALID(...)                                                             \
  do {                                                                                        \
    std::string why_;                                                                         \
    const std::string script_ = ::fg::testing::gltf_validator_script(why_);                   \
    if (script_.empty()) {                                                                    \
      if (::fg::testing::gltf_validator_required()) FAIL() << why_;                           \
      GTEST_SKIP() << why_;                                                                   \
    }                                                                                         \
    std::string command_ = "node '" + script_ + "'";                                          \
    for (const std::filesystem::path& file_ : std::vector<std::filesystem::path> __VA_ARGS__) \
      command_ += " '" + file_.string() + "'";                                                \
    EXPECT_EQ(std::system(command_.c_str()), 0) << command_;                                  \
  } while (0)

}  // namespace fg::testing
