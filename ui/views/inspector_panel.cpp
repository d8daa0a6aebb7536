#include "ui/views/inspector_panel.hpp"

#include <QLabel>
#include <QVBoxLayout>

namespace fg::ui {

namespace {

QString describe(const Inspection& inspection) {
  QString text = QString::fromStdString(inspection.node_name + " (" + inspection.node_type + ")");
  for (const auto& port : inspection.outputs)
    text += QString::fromStdString("\n  " + port.name + ": " + port.type +
                                   (port.value ? "" : " (not evaluated)"));
  return text;
}

}  // namespace

InspectorPanel::InspectorPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* summary = new QLabel(tr("Select a node to inspect its data."), this);
  summary->setObjectName("inspector_summary");
  layout->addWidget(summary);
  layout->addStretch();
}

InspectorPanel::~InspectorPanel() = default;

void InspectorPanel::inspect(const Inspection& inspection) {
  if (auto* summary = findChild<QLabel*>("inspector_summary"))
    summary->setText(describe(inspection));
}

void InspectorPanel::clear() {
  if (auto* summary = findChild<QLabel*>("inspector_summary"))
    summary->setText(tr("Select a node to inspect its data."));
}

ViewportWidget* InspectorPanel::viewport() const {
  return nullptr;
}
PcaPlotWidget* InspectorPanel::pca_plot() const {
  return nullptr;
}
ErrorPlotWidget* InspectorPanel::error_plot() const {
  return nullptr;
}

}  // namespace fg::ui
