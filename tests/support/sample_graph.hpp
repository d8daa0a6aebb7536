// Test helpers: the procedural sample case written once per test program, and the sample
// presets loaded so that their default paths (../out/sample) point at it.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include "core/io/atomic_file.hpp"
#include "graph/evaluator.hpp"
#include "graph/preset.hpp"
#include "nodes/face_nodes.hpp"
#include "samples/sample_case.hpp"

namespace fg::testing {

namespace fs = std::filesystem;

inline constexpr int kSampleFrames = 40;

// Writes a `frames`-frame sample case to <root>/out/sample, root = tests/<tag>_<pid> of the build,
// with an empty <root>/samples for presets to load from (their ../out/sample then reads it).
inline fs::path write_sample_root(const std::string& tag, int frames) {
  const fs::path dir =
      fs::path(FACEGRAPH_BINARY_DIR) / "tests" / (tag + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  samples::SampleOptions o;
  o.frames = frames;
  samples::write_sample_case(dir / "out" / "sample", samples::make_sample_case(o));
  fs::create_directories(dir / "samples");
  return dir;
}

// The test program's 40-frame sample root.
inline const fs::path& sample_root() {
  static const fs::path root = write_sample_root("nodes_sample", kSampleFrames);
  return root;
}

inline const graph::Registry& face_registry() {
  static const graph::Registry* r = [] {
    auto* registry = new graph::Registry();
    nodes::register_face_nodes(*registry);
    return registry;
  }();
  return *r;
}

// A sample preset (samples/NAME) reading the sample case under `root`.
inline std::unique_ptr<graph::Graph> load_sample_preset(const std::string& name,
                                                        const fs::path& root = sample_root()) {
  const fs::path file = fs::path(FACEGRAPH_SOURCE_DIR) / "samples" / name;
  return graph::load_preset(face_registry(), read_file(file), file.string(),
                            (root / "samples").string());
}

// Removes the test's sample case folder when the program ends.
class SampleCaseCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(sample_root(), ec);
  }
};

}  // namespace fg::testing
