#include "cli/path_policy.hpp"

#include "core/error.hpp"
#include "graph/builtin_nodes.hpp"
#include "nodes/face_nodes.hpp"

namespace fg::cli {
namespace {

namespace fs = std::filesystem;

// Symbolic links resolved as far as the path exists, so a link inside the folder that points out
// of it counts as outside.
fs::path real(const fs::path& path) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
  return ec ? fs::absolute(path).lexically_normal() : p;
}

bool inside(const fs::path& path, const fs::path& root) {
  const fs::path relative = real(path).lexically_relative(real(root));
  return !relative.empty() && (relative == "." || *relative.begin() != "..");
}

void collect(const graph::Graph& g, const PathPolicy& policy, const std::string& prefix, bool top,
             std::vector<PathUse>& uses) {
  for (graph::NodeId id : g.nodes()) {
    const std::shared_ptr<const graph::Node> node = g.node(id);
    const std::string name = prefix + g.name(id);
    for (const graph::ParamSpec& spec : node->params()) {
      // An Export's path is as the runner passes it: joined with --out if it was relative (at the
      // top level), else relative to the current folder (inside a group, where it is not joined).
      const bool export_path = g.type(id) == nodes::kExport && spec.name == "path";
      if (spec.kind != graph::ParamKind::Path && !export_path) continue;
      const std::string value = std::get<std::string>(g.param(id, spec.name));
      if (value.empty()) continue;
      PathUse use;
      use.where = "node '" + name + "' parameter '" + spec.name + "'";
      use.write = export_path;
      const fs::path base = export_path ? fs::current_path() : fs::path(g.base_dir());
      use.path = fs::absolute(fs::path(value).is_absolute() ? fs::path(value) : base / value)
                     .lexically_normal();
      use.trusted = top && policy.trusted.count(g.name(id) + "." + spec.name) > 0;
      uses.push_back(std::move(use));
    }
    if (const auto* ref = dynamic_cast<const graph::ReferenceNode*>(node.get())) {
      const fs::path path = ref->path();
      uses.push_back({"node '" + name + "' reference",
                      fs::absolute(path.is_absolute() ? path : fs::path(g.base_dir()) / path)
                          .lexically_normal(),
                      false,
                      false,
                      {}});
    }
    if (const auto* group = dynamic_cast<const graph::GroupNode*>(node.get()))
      collect(group->inner(), policy, name + "/", false, uses);
  }
}

}  // namespace

bool path_inside(const fs::path& path, const fs::path& root) {
  return inside(path, root);
}

std::vector<PathUse> graph_path_uses(const graph::Graph& graph, const PathPolicy& policy) {
  std::vector<PathUse> uses;
  collect(graph, policy, "", true, uses);
  return uses;
}

std::vector<PathUse> check_path_policy(const graph::Graph& graph, const PathPolicy& policy,
                                       const std::string& source) {
  std::vector<PathUse> uses = graph_path_uses(graph, policy);
  // An output over an input (--out the case folder, an Export named like a loaded file) would
  // destroy what the run reads, whoever chose the paths.
  for (const PathUse& write : uses) {
    if (!write.write) continue;
    for (const PathUse& read : uses)
      if (!read.write && (path_inside(write.path, read.path) || path_inside(read.path, write.path)))
        throw InputError(source + ": " + write.where + ": '" + write.path.string() +
                         "' would overwrite what " + read.where + " reads ('" + read.path.string() +
                         "'); choose another --out or path");
  }
  for (PathUse& use : uses) {
    if (use.trusted) continue;
    const fs::path& root = use.write ? policy.out : policy.preset_dir;
    if (inside(use.path, root)) continue;
    for (const fs::path& allowed : policy.allowed)
      if (inside(use.path, allowed)) {
        use.allowed_by = fs::absolute(allowed).lexically_normal();
        break;
      }
    if (!use.allowed_by.empty()) continue;
    throw InputError(source + ": " + use.where + ": '" + use.path.string() + "' " +
                     (use.write ? "writes outside --out " : "reads outside the preset's folder ") +
                     fs::absolute(root).lexically_normal().string() + "; a preset may " +
                     (use.write ? "write only inside --out" : "read only inside its folder") +
                     " unless --allow-path names a folder holding the path");
  }
  return uses;
}

}  // namespace fg::cli
