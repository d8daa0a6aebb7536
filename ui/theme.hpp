// The editor's looks: a dark palette close to Maya's, and the colours the node editor uses for
// port types and evaluation states.
#pragma once

#include <QColor>
#include <string_view>

#include "graph/graph.hpp"

class QApplication;

namespace fg::ui {

// Fusion style with a dark grey palette and a muted blue highlight.
void apply_dark_theme(QApplication& app);

// One colour per wire type: fixed for the face types, derived from the name for the others.
QColor port_type_colour(std::string_view type);

// Badge colours: cached green, dirty amber, running blue, failed red.
QColor state_colour(graph::NodeState state);

}  // namespace fg::ui
