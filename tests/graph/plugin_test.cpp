#include "graph/plugin.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>

#include "graph/evaluator.hpp"

namespace fg::graph {
namespace {

using ::testing::HasSubstr;

const std::string kPluginDir = std::string(FACEGRAPH_BINARY_DIR) + "/tests/graph/plugins";

const PluginReport& report_for(const std::vector<PluginReport>& reports, const std::string& file) {
  for (const auto& r : reports)
    if (r.path.ends_with("/" + file)) return r;
  throw std::runtime_error("no report for " + file);
}

class GraphPluginTest : public ::testing::Test {
 protected:
  GraphPluginTest() {
    setenv("FACEGRAPH_PLUGIN_PATH", ("/nonexistent/folder:" + kPluginDir).c_str(), 1);
    reports = load_plugins_from_environment(registry);
  }
  Registry registry;
  std::vector<PluginReport> reports;
};

TEST_F(GraphPluginTest, GoodPluginRegistersAWorkingNodeType) {
  const PluginReport& good = report_for(reports, "good_plugin.so");
  EXPECT_TRUE(good.ok) << good.error;
  EXPECT_EQ(good.node_types, std::vector<std::string>{"PluginTriple"});
  const NodeTypeEntry* entry = registry.find("PluginTriple");
  ASSERT_NE(entry, nullptr);
  EXPECT_THAT(entry->origin, HasSubstr("good_plugin.so"));

  Graph graph(registry);
  const NodeId in = graph.add_node("Input", "In");
  graph.add_node("PluginTriple", "T");
  graph.connect(graph.plug("In.value"), graph.plug("T.in"));
  graph.set_external_value(in, make_value(2.0));
  Cache cache;
  const auto executor = make_serial_executor();
  const EvalResult r = Evaluator(graph, cache, *executor).evaluate(graph.plug("T.out"));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(*value_if<double>(*r.value), 6.0);
}

TEST_F(GraphPluginTest, MissingEntryPointIsNamed) {
  const PluginReport& r = report_for(reports, "no_entry_plugin.so");
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.error,
              HasSubstr("no_entry_plugin.so': no entry point 'facegraph_register_plugin'"));
}

TEST_F(GraphPluginTest, ThrowingRegistrationIsRolledBack) {
  const PluginReport& r = report_for(reports, "throwing_plugin.so");
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.error, HasSubstr("registration failed: license server unreachable"));
  EXPECT_EQ(registry.find("PluginHalf"), nullptr);
}

TEST_F(GraphPluginTest, DuplicateTypeNameIsRefusedWhole) {
  const PluginReport& r = report_for(reports, "duplicate_plugin.so");
  EXPECT_FALSE(r.ok);
  EXPECT_THAT(r.error, HasSubstr("node type 'Input' is already registered (by builtin)"));
  EXPECT_EQ(registry.find("PluginFresh"), nullptr);
  EXPECT_EQ(registry.find("Input")->origin, "builtin");
}

TEST_F(GraphPluginTest, AbiMismatchAndNonLibrariesAreNamed) {
  EXPECT_THAT(report_for(reports, "old_abi_plugin.so").error,
              HasSubstr("built for plugin ABI 42, this host has ABI 1"));
  EXPECT_THAT(report_for(reports, "garbage_plugin.so").error, HasSubstr("cannot load:"));
}

TEST_F(GraphPluginTest, OneReportPerPluginAndTheRestStillLoads) {
  ASSERT_EQ(reports.size(), 7u);  // the missing folder, then six files in name order
  EXPECT_THAT(reports[0].error, HasSubstr("plugin '/nonexistent/folder': cannot load"));
  EXPECT_EQ(std::count_if(reports.begin(), reports.end(), [](auto& r) { return r.ok; }), 1);
}

}  // namespace
}  // namespace fg::graph
