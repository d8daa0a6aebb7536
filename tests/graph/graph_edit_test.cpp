#include "graph/graph.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "graph/registry.hpp"
#include "tests/support/graph_test_nodes.hpp"

namespace fg::graph {
namespace {

using ::testing::HasSubstr;

class GraphEditTest : public ::testing::Test {
 protected:
  GraphEditTest() : graph(registry) { testing::register_test_nodes(registry); }
  void wire(const std::string& from, const std::string& to) {
    graph.connect(graph.plug(from), graph.plug(to));
  }
  std::string edit_error(const std::function<void()>& edit) {
    try {
      edit();
    } catch (const EditError& e) {
      return e.what();
    }
    return "(no error)";
  }

  Registry registry;
  Graph graph;
};

TEST_F(GraphEditTest, AutomaticNamesAreUniqueAndRenameKeepsTheId) {
  const NodeId a = graph.add_node("Scale");
  const NodeId b = graph.add_node("Scale");
  EXPECT_EQ(graph.name(a), "Scale1");
  EXPECT_EQ(graph.name(b), "Scale2");
  graph.rename_node(a, "Gain");
  EXPECT_EQ(graph.id("Gain"), a);
  EXPECT_EQ(graph.find("Scale1"), kNoNode);
  EXPECT_THAT(edit_error([&] { graph.rename_node(b, "Gain"); }), HasSubstr("already exists"));
  EXPECT_THAT(edit_error([&] { graph.rename_node(b, "a.b"); }), HasSubstr("invalid node name"));
  EXPECT_THAT(edit_error([&] { graph.add_node("Nope"); }), HasSubstr("unknown node type 'Nope'"));
}

TEST_F(GraphEditTest, ConnectValidatesPortsTypesAndOneWirePerInput) {
  graph.add_node("Const", "C");
  graph.add_node("Blob", "B");
  graph.add_node("Scale", "S");
  EXPECT_EQ(edit_error([&] { wire("B.out", "S.in"); }),
            "cannot connect 'B.out' (Doubles) to 'S.in' (Double)");
  EXPECT_EQ(edit_error([&] { wire("C.nope", "S.in"); }), "'C.nope' is not an output");
  EXPECT_EQ(edit_error([&] { wire("C.out", "S.out"); }), "'S.out' is not an input");
  wire("C.out", "S.in");
  graph.add_node("Const", "D");
  EXPECT_EQ(edit_error([&] { wire("D.out", "S.in"); }),
            "input 'S.in' is already connected to 'C.out'");
  EXPECT_EQ(graph.wires().size(), 1u);
  EXPECT_EQ(graph.source(graph.plug("S.in"))->node, graph.id("C"));
}

TEST_F(GraphEditTest, CycleIsRefusedAndNamed) {
  for (const char* n : {"A", "B", "C"}) graph.add_node("Scale", n);
  wire("A.out", "B.in");
  wire("B.out", "C.in");
  EXPECT_EQ(edit_error([&] { wire("C.out", "A.in"); }),
            "connecting 'C.out' to 'A.in' would make a cycle: C -> A -> B -> C");
  EXPECT_EQ(edit_error([&] { wire("A.out", "A.in"); }),
            "connecting 'A.out' to 'A.in' would make a cycle: A -> A");
  EXPECT_EQ(graph.wires().size(), 2u);
}

TEST_F(GraphEditTest, ParametersAreValidated) {
  const NodeId s = graph.add_node("Scale", "S");
  EXPECT_EQ(edit_error([&] { graph.set_param(s, "factor", 5000.0); }),
            "node 'S' parameter 'factor': 5000 is outside [-1000, 1000]");
  EXPECT_EQ(edit_error([&] { graph.set_param(s, "factor", std::string("x")); }),
            "node 'S' parameter 'factor': expected double, got \"x\"");
  EXPECT_EQ(edit_error([&] { graph.set_param(s, "gain", 1.0); }),
            "node 'S' has no parameter 'gain'");
  graph.set_param(s, "factor", std::int64_t{4});  // ints widen to double
  EXPECT_EQ(graph.param(s, "factor"), ParamValue(4.0));
}

TEST_F(GraphEditTest, EnumParameterAcceptsOnlyItsChoices) {
  class Pick : public Node {
   public:
    Pick() { add_param(ParamSpec::choice("strategy", {"per_frame", "greedy"}, "per_frame")); }
    void compute(ComputeContext&) const override {}
  };
  registry.register_node<Pick>({"Pick", "Test", 1, ""});
  const NodeId p = graph.add_node("Pick");
  graph.set_param(p, "strategy", std::string("greedy"));
  EXPECT_EQ(edit_error([&] { graph.set_param(p, "strategy", std::string("fast")); }),
            "node 'Pick1' parameter 'strategy': \"fast\" is not one of: per_frame, greedy");
}

TEST_F(GraphEditTest, RemovingANodeRemovesItsWiresAndExposures) {
  graph.add_node("Const", "C");
  graph.add_node("Scale", "S");
  graph.add_node("Scale", "T");
  wire("C.out", "S.in");
  wire("S.out", "T.in");
  graph.expose("gain", graph.id("S"), "factor");
  graph.remove_node(graph.id("S"));
  EXPECT_TRUE(graph.wires().empty());
  EXPECT_TRUE(graph.exposed().empty());
  EXPECT_EQ(graph.nodes().size(), 2u);
}

TEST_F(GraphEditTest, ExposedParametersSetTheUnderlyingParameter) {
  const NodeId s = graph.add_node("Scale", "S");
  graph.expose("gain", s, "factor");
  graph.set_exposed("gain", 7.0);
  EXPECT_EQ(graph.param(s, "factor"), ParamValue(7.0));
  EXPECT_EQ(graph.exposed_value("gain"), ParamValue(7.0));
  EXPECT_THAT(edit_error([&] { graph.expose("gain", s, "factor"); }), HasSubstr("already"));
  EXPECT_THAT(edit_error([&] { graph.set_exposed("nope", 1.0); }), HasSubstr("'nope'"));
}

class RecordingObserver : public GraphObserver {
 public:
  void node_added(NodeId id) override { events.push_back("added " + std::to_string(id)); }
  void node_removed(NodeId, const std::string& name) override {
    events.push_back("removed " + name);
  }
  void node_renamed(NodeId, const std::string& old) override { events.push_back("renamed " + old); }
  void wire_changed(const Wire&, bool connected) override {
    events.push_back(connected ? "connected" : "disconnected");
  }
  void param_changed(NodeId, const std::string& p) override { events.push_back("param " + p); }
  void evaluation_state_changed(NodeId, NodeState s) override {
    events.push_back(std::string("state ") + to_string(s));
  }
  std::vector<std::string> events;
};

TEST_F(GraphEditTest, ObserverHearsEveryEdit) {
  RecordingObserver observer;
  graph.add_observer(&observer);
  const NodeId c = graph.add_node("Const", "C");
  const NodeId s = graph.add_node("Scale", "S");
  wire("C.out", "S.in");
  graph.set_param(s, "factor", 2.0);
  graph.rename_node(s, "T");
  graph.disconnect(graph.plug("T.in"));
  graph.remove_node(c);
  graph.remove_observer(&observer);
  graph.add_node("Const");
  EXPECT_EQ(observer.events,
            (std::vector<std::string>{"added 1", "added 2", "connected", "param factor",
                                      "renamed S", "disconnected", "removed C"}));
}

}  // namespace
}  // namespace fg::graph
