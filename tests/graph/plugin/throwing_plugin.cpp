// Registers one type, then throws: the loader must roll the first one back.
#include <stdexcept>

#include "graph/plugin.hpp"

namespace {

class Half : public fg::graph::Node {
 public:
  Half() { add_output("out", "Double"); }
  void compute(fg::graph::ComputeContext& ctx) const override { ctx.output("out", 0.5); }
};

void register_nodes(fg::graph::Registry& registry) {
  registry.register_node<Half>({"PluginHalf", "Plugin", 1, ""});
  throw std::runtime_error("license server unreachable");
}

}  // namespace

FACEGRAPH_PLUGIN(register_nodes)
