#include "graph/preset.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "graph/evaluator.hpp"
#include "graph/registry.hpp"
#include "tests/support/graph_test_nodes.hpp"

namespace fg::graph {
namespace {

using ::testing::HasSubstr;

class GraphPresetTest : public ::testing::Test {
 protected:
  GraphPresetTest() { testing::register_test_nodes(registry); }

  std::string load_error(const std::string& text) {
    try {
      load_preset(registry, text, "test.json");
    } catch (const PresetError& e) {
      return e.what();
    }
    return "(no error)";
  }

  Registry registry;
};

TEST_F(GraphPresetTest, SaveLoadSaveIsByteIdentical) {
  Graph g(registry);
  const NodeId c = g.add_node("Const", "C");
  const NodeId s = g.add_node("Scale", "S");
  const NodeId b = g.add_node("Blob", "B");
  g.add_node("Add", "A");
  g.set_param(c, "value", 0.1);
  g.set_param(s, "factor", -2.5);
  g.set_param(b, "size", std::int64_t{3});
  g.connect(g.plug("C.out"), g.plug("S.in"));
  g.connect(g.plug("S.out"), g.plug("A.a"));
  g.connect(g.plug("C.out"), g.plug("A.b"));
  g.set_enabled(s, false);
  g.expose("gain", s, "factor");
  g.set_position(c, 10, 20.5);
  g.set_ui_setting("output_folder", "renders");
  const std::string first = save_preset(g);
  const auto loaded = load_preset(registry, first);
  const std::string second = save_preset(*loaded);
  EXPECT_EQ(first, second);
  EXPECT_THAT(first, HasSubstr("\"format_version\": 1"));
  EXPECT_THAT(first, HasSubstr("\"gain\": \"S.factor\""));
  EXPECT_FALSE(loaded->enabled(loaded->id("S")));
  EXPECT_EQ(loaded->param(loaded->id("C"), "value"), ParamValue(0.1));
  EXPECT_EQ(loaded->wires().size(), 3u);
  EXPECT_EQ(*loaded->position(loaded->id("C")), (std::array<double, 2>{10, 20.5}));
  EXPECT_EQ(loaded->ui_setting("output_folder"), "renders");
  EXPECT_THAT(first, HasSubstr("\"output_folder\": \"renders\""));
  // Malformed settings are ignored, as malformed positions are.
  const auto odd = load_preset(
      registry, R"({"format_version": 1, "nodes": [], "ui": {"output_folder": 3, "x": "y"}})");
  EXPECT_EQ(odd->ui_setting("output_folder"), "");
  EXPECT_EQ(odd->ui_setting("x"), "y");
}

TEST_F(GraphPresetTest, FileRoundTripAndLoadedGraphEvaluates) {
  Graph g(registry);
  g.set_param(g.add_node("Const", "C"), "value", 3.0);
  g.set_param(g.add_node("Scale", "S"), "factor", 2.0);
  g.connect(g.plug("C.out"), g.plug("S.in"));
  const std::string path = ::testing::TempDir() + "/graph_preset_roundtrip.json";
  save_preset_file(g, path);
  const auto loaded = load_preset_file(registry, path);
  Cache cache;
  const auto executor = make_serial_executor();
  Evaluator evaluator(*loaded, cache, *executor);
  const EvalResult r = evaluator.evaluate(loaded->plug("S.out"));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(*value_if<double>(*r.value), 6.0);
}

TEST_F(GraphPresetTest, UpgradersRunOnOlderTypeVersions) {
  // Scale v1 called its parameter "gain" and its input "input"; v2 says "factor" and "in".
  registry.register_upgrader("Scale", 1, [](NodeUpgrade& u) {
    u.params["factor"] = u.params.at("gain");
    u.params.erase("gain");
    u.renamed_ports["input"] = "in";
  });
  const auto g = load_preset(registry, R"({
    "format_version": 1,
    "nodes": [{"name": "C", "type": "Const", "type_version": 1, "params": {"value": 2}},
              {"name": "S", "type": "Scale", "type_version": 1, "params": {"gain": 4}}],
    "wires": [{"from": "C.out", "to": "S.input"}]
  })");
  EXPECT_EQ(g->param(g->id("S"), "factor"), ParamValue(4.0));
  EXPECT_EQ(g->source(g->plug("S.in"))->node, g->id("C"));
  EXPECT_THAT(save_preset(*g), HasSubstr("\"type_version\": 2"));
}

TEST_F(GraphPresetTest, MissingUpgraderIsNamed) {
  EXPECT_EQ(load_error(R"({"format_version": 1, "nodes": [
              {"name": "S", "type": "Scale", "type_version": 1}]})"),
            "test.json: node 'S': type 'Scale' version 1 has no upgrader to version 2");
}

TEST_F(GraphPresetTest, ErrorsNameTheNodeOrTheLine) {
  EXPECT_EQ(load_error(R"({"format_version": 1, "nodes": [
              {"name": "X", "type": "Frobnicate", "type_version": 1}]})"),
            "test.json: node 'X': unknown node type 'Frobnicate' (is a plugin missing from "
            "FACEGRAPH_PLUGIN_PATH?)");
  EXPECT_EQ(load_error(R"({"format_version": 1, "nodes": [
              {"name": "S", "type": "Scale", "type_version": 7}]})"),
            "test.json: node 'S': type 'Scale' version 7 is newer than this build's version 2");
  EXPECT_EQ(load_error(R"({"format_version": 9, "nodes": []})"),
            "test.json: format_version 9 is newer than this build reads (1)");
  EXPECT_EQ(load_error(R"({"format_version": 1, "nodes": [
              {"name": "C", "type": "Const", "type_version": 1, "params": {"valeu": 1}}]})"),
            "test.json: node 'C': type 'Const' version 1 has no parameter 'valeu'");
  EXPECT_EQ(load_error(R"({"format_version": 1, "nodes": [
              {"name": "S", "type": "Scale", "type_version": 2, "params": {"factor": 1e6}}]})"),
            "test.json: node 'S' parameter 'factor': 1000000 is outside [-1000, 1000]");
  EXPECT_EQ(load_error(R"({"format_version": 1, "nodes": [
              {"name": "C", "type": "Const", "type_version": 1}],
              "wires": [{"from": "C.out", "to": "Nope.in"}]})"),
            "test.json: wire C.out -> Nope.in: no node named 'Nope'");
  EXPECT_EQ(load_error(R"({"format_version": 1, "nodes": [{"type": "Const"}]})"),
            "test.json: node #1: missing \"name\"");
  EXPECT_THAT(load_error("{\n  \"format_version\": 1,\n  \"nodes\": [,]\n}"),
              HasSubstr("test.json:3:13: malformed JSON: syntax error"));
}

TEST_F(GraphPresetTest, LoadingNeverRunsCompute) {
  testing::compute_log().clear();
  load_preset(registry, R"({"format_version": 1, "nodes": [
      {"name": "C", "type": "Const", "type_version": 1, "params": {"value": 1.5}},
      {"name": "F", "type": "Fail", "type_version": 1}],
      "wires": [{"from": "C.out", "to": "F.in"}]})");
  EXPECT_EQ(testing::compute_log().total(), 0);
}

}  // namespace
}  // namespace fg::graph
