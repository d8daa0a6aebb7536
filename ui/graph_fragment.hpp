// Parts of a graph as preset JSON, for copy/paste, duplicate and grouping: a fragment is a
// preset holding some nodes and only the wires among them, so the clipboard is plain,
// human-readable preset text and pasting runs the same validation (and upgraders) as loading.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "graph/graph.hpp"

namespace fg::ui {

// The named nodes (parameters, enabled flags, positions, nested groups), the wires whose both
// ends are among them and, if `keep_exposed`, the exposures pointing into them.
std::string copy_fragment(const graph::Graph& graph, const std::vector<std::string>& names,
                          bool keep_exposed = false);

// A fresh node like `id` of `source` (the same type; a Group gets a copy of its inner graph, a
// Reference reloads its file), parameters not yet applied.
std::unique_ptr<graph::Node> clone_node(const graph::Graph& source, graph::NodeId id);

// Adds the fragment's nodes to `graph` with their parameters, enabled flags and wires; a name
// already taken gets the next free number ("Solve" -> "Solve1"); positions move by (dx, dy).
// Returns the new names in fragment order. Throws graph::PresetError for a bad fragment (the
// message names `source`) or EditError; either way `graph` is left as it was.
std::vector<std::string> paste_fragment(graph::Graph& graph, std::string_view fragment,
                                        double dx = 0, double dy = 0,
                                        const std::string& source = "<clipboard>");

// Replaces the named nodes by one Group node holding them: every distinct outer output wired
// into the selection becomes an inner Input node (a group input), every inner output wired out
// of it an inner Output node (a group output), and parameters exposed on the selection stay
// exposed under the same public names (now on the group). The group sits at the selection's
// centre. Returns the group's name. Throws EditError (nothing changed) if `names` is empty or
// names an unknown node.
std::string group_nodes(graph::Graph& graph, const std::vector<std::string>& names,
                        std::string group_name = "");

// `wanted`, or its stem with the first free number appended, unused by any node of `graph`.
std::string unique_node_name(const graph::Graph& graph, const std::string& wanted);

}  // namespace fg::ui
