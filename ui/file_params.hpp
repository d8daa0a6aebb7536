// File and folder parameters (graph::ParamKind::Path, and outputs declared
// ParamSpec::writes_file): choosing one with a file dialog, and where its value is on disk, for
// the attribute editor's browse buttons and the node editor's Choose / Reveal menu entries.
#pragma once

#include <QString>
#include <QUrl>
#include <functional>
#include <vector>

#include "graph/graph.hpp"

namespace fg::ui {

class GraphDocument;

// Picks a path for a parameter (`folder`: a directory is wanted); "" keeps the value.
using PathChooser =
    std::function<QString(const graph::ParamSpec& spec, const QString& current, bool folder)>;
// The file dialog: open (the hint's patterns), save ("file:save") or a folder.
QString choose_path_with_dialog(const graph::ParamSpec& spec, const QString& current, bool folder);

bool is_file_param(const graph::ParamSpec& spec);
bool allows_folder(const graph::ParamSpec& spec);  // hint "file:...|folder"
std::vector<graph::ParamSpec> file_params(const graph::Node& node);

// The absolute path parameter `spec` of node `id` in `graph` (a level of `document`) names: an
// input against the graph's base folder, an output against the document's output folder; "" if
// the value is empty or cannot be placed (a relative output of an untitled document).
QString resolved_path(const GraphDocument& document, const graph::Graph& graph, graph::NodeId id,
                      const graph::ParamSpec& spec);
// What a chosen absolute `path` is stored as: relative to the folder resolved_path() would
// resolve it against when it lies inside it (so the preset and its outputs can move), else as
// chosen.
QString stored_path(const GraphDocument& document, const graph::Graph& graph,
                    const graph::ParamSpec& spec, const QString& path);
// The folder "Reveal" opens for `path`: the folder itself when it is one, else the folder the
// file is (or will be) in.
QUrl reveal_url(const QString& path);

}  // namespace fg::ui
