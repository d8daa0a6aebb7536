#include "graph/preset.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "graph/builtin_nodes.hpp"
#include "graph/registry.hpp"

namespace fg::graph {
namespace {

using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

// --- saving ----------------------------------------------------------------------------------

Json param_to_json(const ParamValue& value) {
  return std::visit([](const auto& v) { return Json(v); }, value);
}

// `overrides` replaces some parameter values ("node.param" -> value): a group saves its inner
// graph with the group's defaults, not with whatever its last compute set.
Json graph_to_json(const Graph& graph, const std::map<std::string, ParamValue>& overrides = {}) {
  Json j;
  j["format_version"] = kPresetFormatVersion;
  Json nodes = Json::array();
  Json positions = Json::object();
  for (NodeId id : graph.nodes()) {
    const std::string name = graph.name(id);
    const auto node = graph.node(id);
    const NodeTypeInfo& info = node->type_info();
    Json n;
    n["name"] = name;
    n["type"] = info.name;
    n["type_version"] = info.version;
    if (!graph.enabled(id)) n["enabled"] = false;
    if (auto ref = dynamic_cast<const ReferenceNode*>(node.get())) n["reference"] = ref->path();
    Json params = Json::object();
    for (const ParamSpec& p : node->params()) {
      auto o = overrides.find(name + "." + p.name);
      params[p.name] = param_to_json(o != overrides.end() ? o->second : graph.param(id, p.name));
    }
    n["params"] = std::move(params);
    auto group = dynamic_cast<const GroupNode*>(node.get());
    if (group && !dynamic_cast<const ReferenceNode*>(node.get())) {
      std::map<std::string, ParamValue> defaults;
      for (const ExposedParam& e : group->inner().exposed())
        defaults[group->inner().name(e.node) + "." + e.param] =
            node->params()[node->param_index(e.name)].default_value;
      n["graph"] = graph_to_json(group->inner(), defaults);
    }
    nodes.push_back(std::move(n));
    if (auto pos = graph.position(id)) positions[name] = Json::array({(*pos)[0], (*pos)[1]});
  }
  j["nodes"] = std::move(nodes);
  Json wires = Json::array();
  for (const Wire& w : graph.wires())
    wires.push_back(Json{{"from", graph.name(w.from.node) + "." + w.from.port},
                         {"to", graph.name(w.to.node) + "." + w.to.port}});
  j["wires"] = std::move(wires);
  Json exposed = Json::object();
  for (const ExposedParam& e : graph.exposed())
    exposed[e.name] = graph.name(e.node) + "." + e.param;
  j["exposed"] = std::move(exposed);
  Json ui = Json{{"positions", std::move(positions)}};
  for (const auto& [key, value] : graph.ui_settings())
    if (key != "positions") ui[key] = value;
  j["ui"] = std::move(ui);
  return j;
}

// --- loading ---------------------------------------------------------------------------------

// What one load may expand: references in all (a preset fanning out 4 per level for 30 levels
// would otherwise load 4^30 files) and nested (a chain of references).
struct ReferenceBudget {
  int loaded = 0;
};

struct LoadScope {
  const Registry& registry;
  std::string source;
  std::string base_dir;
  std::vector<std::string> reference_chain;  // absolute paths being loaded, for cycles
  ReferenceBudget* budget = nullptr;         // shared by every scope of one load
  const ReferenceGuard* guard = nullptr;     // asked before a referenced file is opened
};

[[noreturn]] void fail(const LoadScope& scope, const std::string& message) {
  throw PresetError(scope.source + ": " + message);
}

// "file:line:column: malformed JSON: what", with nlohmann's own position prefix removed.
PresetError parse_failure(const std::string& source, std::string_view text,
                          const Json::parse_error& e) {
  // e.byte counts from 1 and points at the offending character.
  const std::size_t byte = e.byte > 0 ? e.byte - 1 : 0;
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  std::string what = e.what();
  if (auto cut = what.find(": "); cut != std::string::npos && what.find("column") < cut)
    what = what.substr(cut + 2);
  return PresetError(source + ":" + std::to_string(line) + ":" + std::to_string(column) +
                     ": malformed JSON: " + what);
}

// The preset's text: a regular file (not a FIFO or device, which would block or never end) of at
// most kMaxPresetBytes, checked on the opened file before anything is read.
std::string read_preset_text(const fs::path& path, const std::string& what) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0)
    throw PresetError(what + " '" + path.string() + "'" +
                      (errno == ENOENT ? "" : std::string(" (") + std::strerror(errno) + ")"));
  struct stat st {};
  std::string text;
  const auto fail_with = [&](const std::string& why) {
    ::close(fd);
    throw PresetError(path.string() + ": " + why);
  };
  if (::fstat(fd, &st) != 0) fail_with(std::string("cannot stat: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) fail_with("is a folder, not a preset file");
  if (!S_ISREG(st.st_mode))
    fail_with("is not a regular file (a FIFO, device or socket); a preset must be one");
  if (static_cast<std::uintmax_t>(st.st_size) > kMaxPresetBytes)
    fail_with(std::to_string(st.st_size) + " bytes, more than the " +
              std::to_string(kMaxPresetBytes) + "-byte limit for a preset");
  text.resize(static_cast<size_t>(st.st_size));
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t got = ::read(fd, text.data() + done, text.size() - done);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;
    done += static_cast<size_t>(got);
  }
  ::close(fd);
  text.resize(done);
  return text;
}

// Parses preset text, refusing nesting deeper than kMaxPresetDepth (a 100k-deep value would
// otherwise overflow the stack of every recursive walk over it).
Json parse_preset_json(const std::string& source, std::string_view text) {
  try {
    return Json::parse(text, [&](int depth, Json::parse_event_t, Json&) {
      if (depth > kMaxPresetDepth)
        throw PresetError(source + ": malformed JSON: nested deeper than " +
                          std::to_string(kMaxPresetDepth) + " levels");
      return true;
    });
  } catch (const Json::parse_error& e) {
    throw parse_failure(source, text, e);
  } catch (const Json::exception& e) {  // e.g. a number too large for a double (4e450)
    throw PresetError(source + ": malformed JSON: " + e.what());
  }
}

ParamValue param_from_json(const LoadScope& scope, const Json& v, const std::string& what) {
  if (v.is_boolean()) return v.get<bool>();
  if (v.is_number_integer()) return v.get<std::int64_t>();
  if (v.is_number_float()) return v.get<double>();
  if (v.is_string()) return v.get<std::string>();
  if (v.is_array()) {
    std::vector<double> out;
    for (const Json& x : v) {
      if (!x.is_number()) fail(scope, what + ": arrays may hold numbers only");
      out.push_back(x.get<double>());
    }
    return out;
  }
  fail(scope, what + ": unsupported value " + v.dump());
}

const Json& member(const LoadScope& scope, const Json& object, const char* key,
                   const std::string& where, bool (Json::*is)() const noexcept, const char* kind) {
  auto it = object.find(key);
  if (it == object.end()) fail(scope, where + ": missing \"" + key + "\"");
  if (!((*it).*is)()) fail(scope, where + ": \"" + key + "\" must be " + kind);
  return *it;
}

std::unique_ptr<Graph> graph_from_json(LoadScope& scope, const Json& j);

std::unique_ptr<Node> reference_from_file(LoadScope& scope, const std::string& path) {
  fs::path full = fs::path(path).is_absolute() ? fs::path(path) : fs::path(scope.base_dir) / path;
  full = full.lexically_normal();
  const std::string key = fs::weakly_canonical(full).string();
  for (const auto& seen : scope.reference_chain)
    if (seen == key) {
      std::string chain;
      for (const auto& s : scope.reference_chain) chain += s + " -> ";
      fail(scope, "reference cycle: " + chain + key);
    }
  if (scope.reference_chain.size() > kMaxReferenceDepth)
    fail(scope, "references nest deeper than " + std::to_string(kMaxReferenceDepth) +
                    " levels at '" + full.string() + "'");
  if (scope.budget && ++scope.budget->loaded > kMaxReferences)
    fail(scope, "the preset expands to more than " + std::to_string(kMaxReferences) +
                    " references (at '" + full.string() + "')");
  std::string text;
  try {
    if (scope.guard && *scope.guard) (*scope.guard)(full.string());
    text = read_preset_text(full, "cannot open referenced preset");
  } catch (const std::exception& e) {
    fail(scope, e.what());
  }
  const Json j = parse_preset_json(full.string(), text);
  LoadScope inner{scope.registry,        full.string(), full.parent_path().string(),
                  scope.reference_chain, scope.budget,  scope.guard};
  inner.reference_chain.push_back(key);
  auto node = std::make_unique<ReferenceNode>(graph_from_json(inner, j), path);
  scope.registry.adopt(*node, kReferenceType);
  return node;
}

// node name → (old port name → new), from the nodes' upgraders, for the wires to follow.
using PortRenames = std::map<std::string, std::map<std::string, std::string>>;

// Node `n`'s parameters as saved at `version`, upgraded to the registered `current` version.
NodeUpgrade upgrade_node(const LoadScope& scope, const Json& n, const std::string& what,
                         const std::string& type, int version, int current) {
  NodeUpgrade upgrade;
  if (auto p = n.find("params"); p != n.end()) {
    if (!p->is_object()) fail(scope, what + ": \"params\" must be an object");
    for (const auto& [key, value] : p->items())
      upgrade.params[key] = param_from_json(scope, value, what + " parameter '" + key + "'");
  }
  for (int v = version; v < current; ++v) {
    const Upgrader* up = scope.registry.upgrader(type, v);
    if (!up)
      fail(scope, what + ": type '" + type + "' version " + std::to_string(v) +
                      " has no upgrader to version " + std::to_string(v + 1));
    std::map<std::string, std::string> before = upgrade.renamed_ports;
    upgrade.renamed_ports.clear();
    try {
      (*up)(upgrade);
    } catch (const std::exception& e) {
      fail(scope, what + ": upgrading '" + type + "' from version " + std::to_string(v) +
                      " failed: " + e.what());
    }
    // Compose renames: a port renamed a->b then b->c ends as a->c.
    for (auto& [old_name, new_name] : before)
      if (auto it = upgrade.renamed_ports.find(new_name); it != upgrade.renamed_ports.end())
        new_name = it->second;
    for (const auto& [old_name, new_name] : upgrade.renamed_ports)
      before.emplace(old_name, new_name);
    upgrade.renamed_ports = std::move(before);
  }
  return upgrade;
}

// A node of `type`: a group (its nested graph), a reference (its file) or a registered type.
std::unique_ptr<Node> make_node(LoadScope& scope, const Json& n, const std::string& what,
                                const std::string& name, const std::string& type) {
  if (type == kGroupType) {
    const Json& inner = member(scope, n, "graph", what, &Json::is_object, "an object");
    LoadScope nested = scope;
    nested.source = scope.source + " (group '" + name + "')";
    auto node = std::make_unique<GroupNode>(graph_from_json(nested, inner));
    scope.registry.adopt(*node, kGroupType);
    return node;
  }
  if (type == kReferenceType)
    return reference_from_file(scope,
                               member(scope, n, "reference", what, &Json::is_string, "a string"));
  return scope.registry.create(type);
}

// Entry `i` of "nodes" into `graph`, with its parameters upgraded and its port renames noted.
void add_node_from_json(LoadScope& scope, Graph& graph, const Json& n, std::size_t i,
                        PortRenames& renames) {
  const std::string where = "node #" + std::to_string(i + 1);
  if (!n.is_object()) fail(scope, where + ": must be an object");
  const std::string name = member(scope, n, "name", where, &Json::is_string, "a string");
  const std::string what = "node '" + name + "'";
  const std::string type = member(scope, n, "type", what, &Json::is_string, "a string");
  const int version =
      member(scope, n, "type_version", what, &Json::is_number_integer, "an integer").get<int>();
  const NodeTypeEntry* entry = scope.registry.find(type);
  if (!entry)
    fail(scope, what + ": unknown node type '" + type +
                    "' (is a plugin missing from FACEGRAPH_PLUGIN_PATH?)");
  const int current = entry->info->version;
  if (version > current)
    fail(scope, what + ": type '" + type + "' version " + std::to_string(version) +
                    " is newer than this build's version " + std::to_string(current));

  const NodeUpgrade upgrade = upgrade_node(scope, n, what, type, version, current);
  renames[name] = upgrade.renamed_ports;
  std::unique_ptr<Node> node = make_node(scope, n, what, name, type);
  try {
    const NodeId id = graph.add_node(std::move(node), name);
    for (const auto& [key, value] : upgrade.params) {
      if (graph.node(id)->param_index(key) < 0)
        fail(scope, what + ": type '" + type + "' version " + std::to_string(current) +
                        " has no parameter '" + key + "'");
      graph.set_param(id, key, value);
    }
    if (auto e = n.find("enabled"); e != n.end()) {
      if (!e->is_boolean()) fail(scope, what + ": \"enabled\" must be true or false");
      graph.set_enabled(id, e->get<bool>());
    }
  } catch (const EditError& e) {
    fail(scope, e.what());
  }
}

// "Node.port" after the node's upgraders renamed its ports.
std::string renamed_plug(const PortRenames& renames, const std::string& plug) {
  const auto dot = plug.find('.');
  if (dot == std::string::npos) return plug;
  const std::string node = plug.substr(0, dot), port = plug.substr(dot + 1);
  auto map = renames.find(node);
  if (map == renames.end()) return plug;
  auto it = map->second.find(port);
  return it == map->second.end() ? plug : node + "." + it->second;
}

void add_wires(const LoadScope& scope, Graph& graph, const Json& j, const PortRenames& renames) {
  auto w = j.find("wires");
  if (w == j.end()) return;
  if (!w->is_array()) fail(scope, "\"wires\" must be an array");
  for (const Json& wire : *w) {
    if (!wire.is_object()) fail(scope, "each wire must be an object");
    const std::string from = member(scope, wire, "from", "wire", &Json::is_string, "a string");
    const std::string to = member(scope, wire, "to", "wire", &Json::is_string, "a string");
    try {
      graph.connect(graph.plug(renamed_plug(renames, from)), graph.plug(renamed_plug(renames, to)));
    } catch (const EditError& e) {
      fail(scope, "wire " + from + " -> " + to + ": " + e.what());
    }
  }
}

void add_exposed(const LoadScope& scope, Graph& graph, const Json& j) {
  auto x = j.find("exposed");
  if (x == j.end()) return;
  if (!x->is_object()) fail(scope, "\"exposed\" must be an object");
  for (const auto& [public_name, target] : x->items()) {
    if (!target.is_string()) fail(scope, "exposed '" + public_name + "' must be \"node.param\"");
    try {
      const Plug p = graph.plug(target.get<std::string>());
      graph.expose(public_name, p.node, p.port);
    } catch (const EditError& e) {
      fail(scope, "exposed '" + public_name + "': " + e.what());
    }
  }
}

// The editor's node positions and settings ("ui" block); anything malformed there is ignored.
void read_positions(Graph& graph, const Json& j) {
  auto ui = j.find("ui");
  if (ui == j.end() || !ui->is_object()) return;
  for (const auto& [key, value] : ui->items())
    if (key != "positions" && value.is_string())
      graph.set_ui_setting(key, value.get<std::string>());
  auto pos = ui->find("positions");
  if (pos == ui->end() || !pos->is_object()) return;
  for (const auto& [name, xy] : pos->items()) {
    const NodeId id = graph.find(name);
    if (id != kNoNode && xy.is_array() && xy.size() == 2 && xy[0].is_number() && xy[1].is_number())
      graph.set_position(id, xy[0].get<double>(), xy[1].get<double>());
  }
}

std::unique_ptr<Graph> graph_from_json(LoadScope& scope, const Json& j) {
  if (!j.is_object()) fail(scope, "a preset must be a JSON object");
  const Json& format =
      member(scope, j, "format_version", "preset", &Json::is_number_integer, "an integer");
  if (format.get<int>() > kPresetFormatVersion)
    fail(scope, "format_version " + std::to_string(format.get<int>()) +
                    " is newer than this build reads (" + std::to_string(kPresetFormatVersion) +
                    ")");
  auto graph = std::make_unique<Graph>(scope.registry);
  graph->set_base_dir(scope.base_dir);
  PortRenames renames;
  const Json& nodes = member(scope, j, "nodes", "preset", &Json::is_array, "an array");
  for (std::size_t i = 0; i < nodes.size(); ++i)
    add_node_from_json(scope, *graph, nodes[i], i, renames);
  add_wires(scope, *graph, j, renames);
  add_exposed(scope, *graph, j);
  read_positions(*graph, j);
  return graph;
}

}  // namespace

std::string save_preset(const Graph& graph) {
  return graph_to_json(graph).dump(2) + "\n";
}

void save_preset_file(const Graph& graph, const std::string& path) {
  const std::string text = save_preset(graph);
  const std::string temp = path + ".tmp";
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw PresetError(path + ": cannot write");
    out << text;
    if (!out.flush()) throw PresetError(path + ": write failed");
  }
  std::error_code ec;
  fs::rename(temp, path, ec);
  if (ec) throw PresetError(path + ": cannot rename temporary file: " + ec.message());
}

namespace {

std::unique_ptr<Graph> load_text(const Registry& registry, std::string_view text,
                                 const std::string& source, const std::string& base_dir,
                                 std::vector<std::string> chain,
                                 const ReferenceGuard* guard = nullptr) {
  const Json j = parse_preset_json(source, text);
  ReferenceBudget budget;
  LoadScope scope{registry, source, base_dir, std::move(chain), &budget, guard};
  return graph_from_json(scope, j);
}

}  // namespace

std::unique_ptr<Graph> load_preset(const Registry& registry, std::string_view text,
                                   const std::string& source, const std::string& base_dir) {
  return load_text(registry, text, source, base_dir, {});
}

std::unique_ptr<Graph> load_preset_file(const Registry& registry, const std::string& path) {
  return load_preset_file(registry, path, ReferenceGuard{});
}

std::unique_ptr<Graph> load_preset_file(const Registry& registry, const std::string& path,
                                        const ReferenceGuard& guard) {
  std::string text;
  try {
    text = read_preset_text(path, "cannot open preset");
  } catch (const PresetError&) {
    // The historical message for a missing file; the checks' own for the rest.
    if (!fs::exists(path)) throw PresetError(path + ": cannot open");
    throw;
  }
  return load_text(registry, text, path,
                   fs::absolute(path).parent_path().lexically_normal().string(),
                   {fs::weakly_canonical(fs::absolute(path)).string()}, &guard);
}

std::unique_ptr<Node> make_reference_node(const Registry& registry, const std::string& path,
                                          const std::string& base_dir) {
  ReferenceBudget budget;
  LoadScope scope{registry, path, base_dir, {}, &budget};
  return reference_from_file(scope, path);
}

}  // namespace fg::graph
