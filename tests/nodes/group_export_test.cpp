// Export nodes inside a Group write where the graph's output folder says (the editor's
// per-document folder, Graph::set_output_dir), never into the process's current folder; a new
// output folder dirties the group and writes there.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>

#include "core/io/weights.hpp"
#include "graph/builtin_nodes.hpp"
#include "graph/cache.hpp"
#include "graph/evaluator.hpp"
#include "graph/executor.hpp"
#include "nodes/face_nodes.hpp"
#include "nodes/face_values.hpp"
#include "tests/support/sample_graph.hpp"

namespace fg {
namespace {

namespace fs = std::filesystem;

// Shot (Group): weights (Input) -> ExportWeights (csv, a relative path) -> written (Output).
std::unique_ptr<graph::GroupNode> export_group(const graph::Registry& registry) {
  auto inner = std::make_unique<graph::Graph>(registry);
  const graph::NodeId in = inner->add_node(graph::kInputType, "weights");
  inner->set_param(in, "type", std::string("Weights"));
  const graph::NodeId exporter = inner->add_node(nodes::kExport, "ExportWeights");
  inner->set_param(exporter, "format", std::string("csv"));
  inner->set_param(exporter, "path", std::string("shot_weights.csv"));
  const graph::NodeId out = inner->add_node(graph::kOutputType, "written");
  inner->connect({in, "value"}, {exporter, "weights"});
  inner->connect({exporter, "path"}, {out, "value"});
  auto group = std::make_unique<graph::GroupNode>(std::move(inner));
  registry.adopt(*group, graph::kGroupType);
  return group;
}

Weights two_frames() {
  Weights w;
  w.shape_names = {"jawOpen", "mouthSmile_L"};
  w.frame_numbers = {1, 2};
  w.W.resize(2, 2);
  w.W << 0.25, 0.5, 0.75, 1.0;
  return w;
}

class CurrentFolder {
 public:
  explicit CurrentFolder(const fs::path& dir) : old_(fs::current_path()) { fs::current_path(dir); }
  ~CurrentFolder() { fs::current_path(old_); }

 private:
  fs::path old_;
};

TEST(NodesGroupExport, ExportInsideAGroupWritesUnderTheOutputFolder) {
  const graph::Registry& registry = testing::face_registry();
  const fs::path root = fs::path(::testing::TempDir()) / "nodes_group_export";
  fs::remove_all(root);
  for (const char* dir : {"cwd", "renders", "other"}) fs::create_directories(root / dir);
  const CurrentFolder cwd(root / "cwd");  // where nothing may appear

  graph::Graph g(registry);
  const graph::NodeId source = g.add_node(graph::kInputType, "W");
  g.set_external_value(source, graph::make_value(two_frames()));
  const graph::NodeId shot = g.add_node(export_group(registry), "Shot");
  g.connect({source, "value"}, {shot, "weights"});
  g.set_output_dir((root / "renders").string());
  graph::Cache cache;
  const auto executor = graph::make_serial_executor();
  graph::Evaluator evaluator(g, cache, *executor);

  graph::EvalResult r = evaluator.evaluate(g.plug("Shot.written"));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(*graph::value_if<std::string>(*r.value), (root / "renders/shot_weights.csv").string());
  EXPECT_EQ(read_weights_csv(root / "renders/shot_weights.csv").W, two_frames().W);
  EXPECT_TRUE(fs::is_empty(root / "cwd"));

  g.set_output_dir((root / "other").string());
  EXPECT_EQ(g.state(shot), graph::NodeState::Dirty);
  r = evaluator.evaluate(g.plug("Shot.written"));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(*graph::value_if<std::string>(*r.value), (root / "other/shot_weights.csv").string());
  EXPECT_TRUE(fs::exists(root / "other/shot_weights.csv"));
  EXPECT_TRUE(fs::is_empty(root / "cwd"));
}

}  // namespace
}  // namespace fg
