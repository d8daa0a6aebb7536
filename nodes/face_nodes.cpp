#include "nodes/face_nodes.hpp"

#include <iostream>

#include "graph/plugin.hpp"
#include "nodes/face_values.hpp"

namespace fg::nodes {

void register_face_nodes(graph::Registry& registry) {
  register_face_types(registry);
  register_load_nodes(registry);
  register_retarget_nodes(registry);
  register_output_nodes(registry);
}

const graph::Registry& face_registry() {
  static const graph::Registry* registry = [] {
    auto* r = new graph::Registry();
    register_face_nodes(*r);
    for (const graph::PluginReport& report : graph::load_plugins_from_environment(*r))
      if (!report.ok) std::cerr << "facegraph: warning: " << report.error << "\n";
    return r;
  }();
  return *registry;
}

}  // namespace fg::nodes
