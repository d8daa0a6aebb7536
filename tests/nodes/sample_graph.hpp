// Test helpers: the procedural sample case written once per test program, and the sample
// presets loaded so that their default paths (../out/sample) point at it.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include "core/atomic_file.hpp"
#include "graph/evaluator.hpp"
#include "graph/preset.hpp"
#include "nodes/face_nodes.hpp"
#include "samples/sample_case.hpp"

namespace fg::testing {

namespace fs = std::filesystem;

inline constexpr int kSampleFrames = 40;

// <root>/out/sample holds the case; presets load with base folder <root>/samples.
inline const fs::path& sample_root() {
  static const fs::path root = [] {
    const fs::path dir =
        fs::path(FACEGRAPH_BINARY_DIR) / "tests" / ("nodes_sample_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    samples::SampleOptions o;
    o.frames = kSampleFrames;
    samples::write_sample_case(dir / "out" / "sample", samples::make_sample_case(o));
    fs::create_directories(dir / "samples");
    return dir;
  }();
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

// A sample preset (samples/NAME) reading the test's sample case.
inline std::unique_ptr<graph::Graph> load_sample_preset(const std::string& name) {
  const fs::path file = fs::path(FACEGRAPH_SOURCE_DIR) / "samples" / name;
  return graph::load_preset(face_registry(), read_file(file), file.string(),
                            (sample_root() / "samples").string());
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
