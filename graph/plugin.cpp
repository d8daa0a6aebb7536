#include "graph/plugin.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>

namespace fg::graph {
namespace {

namespace fs = std::filesystem;
using Entry = int (*)(PluginHost*);

std::set<std::string> node_type_names(const Registry& registry) {
  std::set<std::string> names;
  for (const NodeTypeEntry* e : registry.node_types()) names.insert(e->info->name);
  return names;
}

}  // namespace

PluginReport load_plugin(Registry& registry, const std::string& path) {
  PluginReport report;
  report.path = path;
  auto fail = [&](const std::string& why) {
    report.error = "plugin '" + path + "': " + why;
    return report;
  };
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = dlerror();
    return fail(std::string("cannot load: ") + (why ? why : "unknown dlopen error"));
  }
  auto entry = reinterpret_cast<Entry>(dlsym(handle, kPluginEntryPoint));
  if (!entry) {
    dlclose(handle);
    return fail(std::string("no entry point '") + kPluginEntryPoint +
                "' (define it with FACEGRAPH_PLUGIN)");
  }
  const std::set<std::string> before = node_type_names(registry);
  PluginHost host{kPluginAbiVersion, &registry, {}};
  registry.begin_batch("plugin '" + path + "'");
  int status = -1;
  try {
    status = entry(&host);
  } catch (const std::exception& e) {  // an entry point not made by FACEGRAPH_PLUGIN
    detail::set_plugin_error(&host, e.what());
  }
  if (status != 0) {
    registry.rollback_batch();
    // The plugin's code may still be referenced by nothing now, but closing is not worth the
    // risk of a half-run static destructor; a failed plugin stays mapped.
    if (status > 0)
      return fail("built for plugin ABI " + std::to_string(status) + ", this host has ABI " +
                  std::to_string(kPluginAbiVersion) + "; rebuild it");
    return fail(std::string("registration failed: ") + host.error +
                "; nothing from it was registered");
  }
  registry.commit_batch();
  for (const std::string& name : node_type_names(registry))
    if (!before.count(name)) report.node_types.push_back(name);
  report.ok = true;
  return report;
}

std::vector<PluginReport> load_plugins(Registry& registry, const std::string& search_path) {
  std::vector<PluginReport> reports;
  std::size_t start = 0;
  while (start <= search_path.size()) {
    const std::size_t end = std::min(search_path.find(':', start), search_path.size());
    const std::string item = search_path.substr(start, end - start);
    start = end + 1;
    if (item.empty()) continue;
    std::error_code ec;
    if (fs::is_directory(item, ec)) {
      std::vector<std::string> files;
      for (const auto& f : fs::directory_iterator(item, ec))
        if (f.path().extension() == ".so") files.push_back(f.path().string());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) reports.push_back(load_plugin(registry, f));
    } else {
      reports.push_back(load_plugin(registry, item));
    }
  }
  return reports;
}

std::vector<PluginReport> load_plugins_from_environment(Registry& registry) {
  const char* path = std::getenv("FACEGRAPH_PLUGIN_PATH");
  return path ? load_plugins(registry, path) : std::vector<PluginReport>{};
}

}  // namespace fg::graph
