#include "nodes/face_nodes.hpp"

#include "nodes/face_values.hpp"

namespace fg::nodes {

void register_face_nodes(graph::Registry& registry) {
  register_face_types(registry);
  register_load_nodes(registry);
  register_retarget_nodes(registry);
  register_output_nodes(registry);
}

}  // namespace fg::nodes
