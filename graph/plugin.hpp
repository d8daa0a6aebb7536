// Plugins: shared libraries that register node and port types, found on FACEGRAPH_PLUGIN_PATH
// (a ':'-separated list of folders, each scanned for *.so in name order, or .so files). A
// plugin exports one C entry point, written by the FACEGRAPH_PLUGIN macro:
//
//   void register_my_nodes(fg::graph::Registry& r) { r.register_node<Blur>({...}); }
//   FACEGRAPH_PLUGIN(register_my_nodes)
//
// and links against facegraph_graph. Loading is all-or-nothing per plugin: if dlopen fails, the
// entry point is missing, the ABI differs, or registration throws (e.g. a duplicate type
// name), the report names the file and the reason, nothing of that plugin stays registered,
// and the other plugins still load.
#pragma once

#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "graph/registry.hpp"

namespace fg::graph {

// Bump when Registry, Node, Value or ComputeContext change layout or meaning.
inline constexpr int kPluginAbiVersion = 1;
inline constexpr const char* kPluginEntryPoint = "facegraph_register_plugin";

// Passed to the entry point; plain C layout so the check itself cannot break across versions.
struct PluginHost {
  int abi_version;     // the host's kPluginAbiVersion
  Registry* registry;  // register into this
  char error[1024];    // the entry point's message when it returns -1
};

struct PluginReport {
  std::string path;
  bool ok = false;
  std::string error;                    // "plugin 'x.so': ..." when !ok
  std::vector<std::string> node_types;  // registered by this plugin
};

PluginReport load_plugin(Registry& registry, const std::string& path);
// search_path: ':'-separated folders and files.
std::vector<PluginReport> load_plugins(Registry& registry, const std::string& search_path);
// Reads FACEGRAPH_PLUGIN_PATH; no variable, no plugins.
std::vector<PluginReport> load_plugins_from_environment(Registry& registry);

namespace detail {
inline void set_plugin_error(PluginHost* host, const char* message) {
  std::strncpy(host->error, message, sizeof host->error - 1);
  host->error[sizeof host->error - 1] = '\0';
}
}  // namespace detail

}  // namespace fg::graph

// Returns 0 when registered, -1 when registration threw (host->error says why), or the
// plugin's own ABI version when it differs from the host's (then nothing is registered).
#define FACEGRAPH_PLUGIN(register_function)                                        \
  extern "C" __attribute__((visibility("default"))) int facegraph_register_plugin( \
      ::fg::graph::PluginHost* host) {                                             \
    if (host->abi_version != ::fg::graph::kPluginAbiVersion)                       \
      return ::fg::graph::kPluginAbiVersion;                                       \
    try {                                                                          \
      register_function(*host->registry);                                          \
      return 0;                                                                    \
    } catch (const std::exception& e) {                                            \
      ::fg::graph::detail::set_plugin_error(host, e.what());                       \
    } catch (...) {                                                                \
      ::fg::graph::detail::set_plugin_error(host, "unknown exception");            \
    }                                                                              \
    return -1;                                                                     \
  }
