// Load Rig reads the rig description beside the rig (or the one given) and is keyed by its
// content: saving the file (the editor's Rig Description section) re-runs Load Rig and what
// follows, even for a glTF rig, whose description no parameter names, and even when the new
// text has the old size and modification time.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/io/atomic_file.hpp"
#include "core/io/gltf.hpp"
#include "core/io/rig.hpp"
#include "core/io/rig_description.hpp"
#include "graph/cache.hpp"
#include "graph/evaluator.hpp"
#include "nodes/face_nodes.hpp"
#include "nodes/face_values.hpp"
#include "tests/support/temp_folder.hpp"
#include "tests/support/test_rigs.hpp"

namespace fg {
namespace {

namespace fs = std::filesystem;

struct LoadRigGraph {
  explicit LoadRigGraph(const fs::path& rig_path) {
    id = graph.add_node("Load Rig", "Rig");
    graph.set_param(id, "path", rig_path.string());
  }
  RigDescription description() {
    const graph::EvalResult r = evaluator.evaluate(graph.plug("Rig.rig"));
    EXPECT_TRUE(r.ok()) << r.error;
    if (!r.ok()) return {};
    return graph::value_if<Rig>(*r.value)->description;
  }
  graph::Graph graph{nodes::face_registry()};
  graph::Cache cache;
  graph::Evaluator evaluator{graph, cache};
  graph::NodeId id;
};

// Writes `text` to `file` and gives it back the modification time it had: only the content
// tells the two versions apart.
void rewrite_keeping_stamp(const fs::path& file, const std::string& text) {
  const auto time = fs::last_write_time(file);
  ASSERT_EQ(fs::file_size(file), text.size());
  write_file_atomically(file, text);
  fs::last_write_time(file, time);
}

TEST(LoadRig, TheDescriptionBesideAGltfRigKeysTheNodeByContent) {
  testing::TempFolder dir;
  const fs::path rig_file = dir / "face.glb";
  write_gltf(rig_file, testing::grid_rig());
  const fs::path beside = rig_description_path(rig_file);
  ASSERT_EQ(beside, dir / "face.rig.json");

  LoadRigGraph g(rig_file);
  EXPECT_EQ(g.description(), RigDescription{});  // no file: no description

  RigDescription d;
  d.shapes["jawOpen"] = {0.0, 1.2, 1.0, 0.0};
  write_rig_description(beside, d);
  g.graph.refresh_files();
  EXPECT_EQ(g.description(), d);

  // Same size, same mtime: a stamp would keep the old value in the cache.
  RigDescription e;
  e.shapes["jawOpen"] = {0.0, 1.3, 1.0, 0.0};
  rewrite_keeping_stamp(beside, rig_description_text(e));
  g.graph.refresh_files();
  EXPECT_EQ(g.description(), e);

  // Back to the first text: a cache hit under the first key, with the first description.
  rewrite_keeping_stamp(beside, rig_description_text(d));
  g.graph.refresh_files();
  EXPECT_EQ(g.description(), d);
  EXPECT_TRUE(g.graph.cook_stats(g.id).cached);

  fs::remove(beside);
  g.graph.refresh_files();
  EXPECT_EQ(g.description(), RigDescription{});
}

TEST(LoadRig, AGivenDescriptionIsReadInsteadOfTheOneBeside) {
  testing::TempFolder dir;
  Rig rig = testing::grid_rig();
  write_rig_obj_folder(dir / "rig", rig);
  // A broken file beside the rig does not matter once another is given.
  write_file_atomically(dir / "rig" / "rig.json", std::string("{not json"));
  LoadRigGraph g(dir / "rig");
  EXPECT_FALSE(g.evaluator.evaluate(g.graph.plug("Rig.rig")).ok());

  RigDescription d;
  d.inactive = {"browInnerUp"};
  write_rig_description(dir / "given.json", d);
  g.graph.set_param(g.id, "description", (dir / "given.json").string());
  EXPECT_EQ(g.description(), d);

  // A description given but missing is an error naming it.
  g.graph.set_param(g.id, "description", (dir / "missing.json").string());
  const graph::EvalResult r = g.evaluator.evaluate(g.graph.plug("Rig.rig"));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.cause.find("missing.json"), std::string::npos) << r.cause;
}

}  // namespace
}  // namespace fg
