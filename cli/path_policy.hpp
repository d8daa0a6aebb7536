// The path policy of headless runs: a preset is someone else's file (a farm runs presets written
// by other people), so what it may touch is confined. Its loaders read only inside the preset's
// folder, its Export nodes write only inside --out; an absolute path, a `../` that climbs out or a
// symbolic link that leads out is refused unless it lies inside a folder the user allowed with
// --allow-path. Paths the user typed (--set, a manifest cell, `retarget CASE_DIR`) are the
// user's own and are not confined. docs/headless.md, "Security model".
#pragma once

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "graph/graph.hpp"

namespace fg::cli {

struct PathPolicy {
  std::filesystem::path preset_dir;            // loads resolve against it and stay inside it
  std::filesystem::path out;                   // writes resolve against it and stay inside it
  std::vector<std::filesystem::path> allowed;  // --allow-path folders (reads and writes)
  // "Node.param" set from the command line (--set, a manifest cell): not confined.
  std::set<std::string> trusted;
};

// One file (or folder) the graph would read or write.
struct PathUse {
  std::string where;           // "node 'TargetRig' parameter 'path'" (group path included)
  std::filesystem::path path;  // resolved, absolute
  bool write = false;
  bool trusted = false;              // from the command line
  std::filesystem::path allowed_by;  // the --allow-path folder that allows it, or empty
};

// True if `path` lies inside `root` (symbolic links resolved as far as they exist).
bool path_inside(const std::filesystem::path& path, const std::filesystem::path& root);

// Every Path parameter of every node (groups and references included, resolved against their
// graph's folder), every Reference's file and every Export path (as the runner passes it: a
// relative one against the current folder). Empty values are skipped.
std::vector<PathUse> graph_path_uses(const graph::Graph& graph, const PathPolicy& policy);

// Checks the uses against the policy; throws InputError for the first one outside its root and
// not allowed: "<source>: node 'X' parameter 'path': '<path>' ...". Returns the uses.
std::vector<PathUse> check_path_policy(const graph::Graph& graph, const PathPolicy& policy,
                                       const std::string& source);

}  // namespace fg::cli
