// A plugin built for another ABI: a hand-written entry point reporting a different version.
#include "graph/plugin.hpp"

extern "C" __attribute__((visibility("default"))) int facegraph_register_plugin(
    fg::graph::PluginHost*) {
  return fg::graph::kPluginAbiVersion + 41;
}
