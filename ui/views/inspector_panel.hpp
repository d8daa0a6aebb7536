// The inspector: what the editor shows of the selected node's data — the viewport (Mesh / Rig /
// Animation, markers, regions, source | target side by side), the timeline, and the plots (PCA
// Compare's Fig. 4 scatter, Error Report's per-frame errors with the error heat map on the
// target, base | supplemental and the worst frames; a click on a plotted frame goes there). It
// only displays values it is given; the editor (ui/) decides what to inspect and fetches the values
// off the GUI thread.
#pragma once

#include <QWidget>
#include <memory>
#include <string>
#include <vector>

#include "graph/value.hpp"

class QCheckBox;
class QListWidget;
class QRadioButton;

namespace fg::ui {

class ErrorHeat;
class HeatLegend;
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
  // For an Error Report: the heat map on the target (null otherwise), its legend, on/off, the
  // base | supplemental (A/B) choice and the worst-frames list.
  const ErrorHeat* heat() const;
  HeatLegend* heat_legend() const;
  QCheckBox* heat_toggle() const;
  QRadioButton* show_base() const;
  QRadioButton* show_supplemental() const;
  QListWidget* worst_frames() const;

  // Room for the viewport, its timeline and a plot below.
  QSize sizeHint() const override { return {560, 720}; }

 private:
  struct Parts;
  std::unique_ptr<Parts> parts_;
};

}  // namespace fg::ui
