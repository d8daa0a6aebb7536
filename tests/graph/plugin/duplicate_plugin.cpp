// Registers a fresh type and then one named like a built-in: all of it must be refused.
#include "graph/plugin.hpp"

namespace {

class Fake : public fg::graph::Node {
 public:
  Fake() { add_output("value", "Any"); }
  void compute(fg::graph::ComputeContext&) const override {}
};

void register_nodes(fg::graph::Registry& registry) {
  registry.register_node<Fake>({"PluginFresh", "Plugin", 1, ""});
  registry.register_node<Fake>({"Input", "Plugin", 1, "clashes with the built-in"});
}

}  // namespace

FACEGRAPH_PLUGIN(register_nodes)
