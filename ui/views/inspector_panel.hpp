// The inspector: what the editor shows of the selected node's data — the viewport (Mesh / Rig /
// Animation, markers, regions, source | target side by side), the timeline, and the plots (PCA
// Compare's Fig. 4 scatter, Error Report's per-frame errors). It only displays values it is
// given; the editor (ui/) decides what to inspect and fetches the values off the GUI thread.
#pragma once

#include <QWidget>
#include <memory>
#include <string>
#include <vector>

#include "graph/value.hpp"

namespace fg::ui {

class ViewportWidget;
class PcaPlotWidget;
class ErrorPlotWidget;
class TimelineWidget;

struct InspectedPort {
  std::string name;       // port name, e.g. "deformed"
  std::string type;       // wire type name, e.g. "Animation"
  graph::ValuePtr value;  // null when not evaluated (or failed)
};

struct Inspection {
  std::string node_name, node_type;
  std::vector<InspectedPort> inputs;   // the upstream values wired into the node
  std::vector<InspectedPort> outputs;  // the node's own outputs
};

class InspectorPanel : public QWidget {
  Q_OBJECT
 public:
  explicit InspectorPanel(QWidget* parent = nullptr);
  ~InspectorPanel() override;

  // Shows what is worth showing of the node's values (GUI thread only).
  void inspect(const Inspection& inspection);
  void clear();

  ViewportWidget* viewport() const;
  PcaPlotWidget* pca_plot() const;
  ErrorPlotWidget* error_plot() const;
  TimelineWidget* timeline() const;

  // Room for the viewport, its timeline and a plot below.
  QSize sizeHint() const override { return {560, 720}; }

 private:
  struct Parts;
  std::unique_ptr<Parts> parts_;
};

}  // namespace fg::ui
