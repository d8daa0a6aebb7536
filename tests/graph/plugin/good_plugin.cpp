// A well-formed plugin: one node type, one upgrader.
#include "graph/plugin.hpp"

namespace {

class Triple : public fg::graph::Node {
 public:
  Triple() {
    add_input("in", "Double");
    add_output("out", "Double");
  }
  void compute(fg::graph::ComputeContext& ctx) const override {
    ctx.output("out", 3 * ctx.input_as<double>("in"));
  }
};

void register_nodes(fg::graph::Registry& registry) {
  registry.register_node<Triple>({"PluginTriple", "Plugin", 1, "in * 3, from a plugin"});
}

}  // namespace

FACEGRAPH_PLUGIN(register_nodes)
