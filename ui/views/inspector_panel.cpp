#include "ui/views/inspector_panel.hpp"

#include <QCheckBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QRadioButton>
#include <QSplitter>
#include <QStackedWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <map>

#include "core/error.hpp"
#include "core/region_assignment.hpp"
#include "core/weights.hpp"
#include "nodes/face_values.hpp"
#include "ui/views/error_heat.hpp"
#include "ui/views/error_plot_widget.hpp"
#include "ui/views/heat_legend.hpp"
#include "ui/views/pca_plot_widget.hpp"
#include "ui/views/timeline_widget.hpp"
#include "ui/views/viewport_widget.hpp"

namespace fg::ui {

namespace {

using nodes::CaseMarkers;
using nodes::ExpressionSpaces;
using nodes::RetargetReport;
using nodes::SupplementInfo;

// The payload of `value` as T, sharing its ownership; null when absent or of another type.
template <class T>
std::shared_ptr<const T> payload(const graph::ValuePtr& value) {
  if (!value) return nullptr;
  const T* data = graph::value_if<T>(*value);
  return data ? std::shared_ptr<const T>(value, data) : nullptr;
}

// The first port of `ports` holding a T (by name when given).
template <class T>
std::shared_ptr<const T> port_value(const std::vector<InspectedPort>& ports,
                                    const std::string& name = {}) {
  for (const auto& port : ports)
    if (name.empty() || port.name == name)
      if (auto data = payload<T>(port.value)) return data;
  return nullptr;
}

// The value a node passes on at `name` when it has such an output (Choose Retarget: the kept
// candidate's), else the one it reads there (Error Report: what its report measured).
template <class T>
std::shared_ptr<const T> passed_on_or_read(const std::vector<InspectedPort>& outputs,
                                           const std::vector<InspectedPort>& inputs,
                                           const std::string& name) {
  if (auto passed_on = port_value<T>(outputs, name)) return passed_on;
  return port_value<T>(inputs, name);
}

// Region index of each name in `names` within `regions` (−1 where missing).
std::vector<int> region_indices(const std::vector<std::string>& names, const Regions& regions) {
  std::vector<int> out;
  for (const auto& name : names) out.push_back(regions.find(name));
  return out;
}

ViewPane rig_pane(const std::string& label, std::shared_ptr<const Rig> rig) {
  ViewPane pane;
  pane.label = label;
  pane.topology = std::shared_ptr<const Mesh>(rig, &rig->neutral);
  pane.num_frames = 1 + rig->num_shapes();
  pane.positions = [rig](int f) { return f == 0 ? rig->neutral.V : rig->shape_positions(f - 1); };
  pane.frame_labels.push_back("neutral");
  for (const auto& name : rig->shape_names) pane.frame_labels.push_back(name);
  pane.vertex_region = rig->regions.vertex_region;
  return pane;
}

// The rig posed by each row of `weights` (columns matched to its shapes by name; weights naming a
// shape the rig lacks, made for another rig, leave it at its neutral).
ViewPane posed_pane(const std::string& label, std::shared_ptr<const Rig> rig,
                    std::shared_ptr<const Weights> weights) {
  ViewPane pane;
  pane.label = label;
  pane.topology = std::shared_ptr<const Mesh>(rig, &rig->neutral);
  pane.num_frames = weights->num_frames();
  auto W = std::make_shared<Eigen::MatrixXd>();
  try {
    *W = weights_in_rig_order(*weights, *rig, label);
  } catch (const InputError&) {
    *W = Eigen::MatrixXd::Zero(weights->num_frames(), rig->num_shapes());
  }
  pane.positions = [rig, W](int f) { return rig->evaluate(W->row(f).transpose()); };
  pane.vertex_region = rig->regions.vertex_region;
  return pane;
}

// What the heat map shows: on or off, and which result (the A/B toggle).
struct HeatChoice {
  bool on = true;
  bool supplemental = true;
};

// The target posed by the base or the final weights as `choice` says, with the error heat map
// of that result on it (ErrorHeat: one scale for both).
ViewPane heat_pane(std::shared_ptr<const Rig> rig, std::shared_ptr<const Weights> base,
                   std::shared_ptr<const Weights> final_weights,
                   std::shared_ptr<const ErrorHeat> heat,
                   std::shared_ptr<const HeatChoice> choice) {
  ViewPane pane = posed_pane("target", rig, final_weights);
  const ViewPane base_pane = posed_pane("target", rig, base);
  pane.positions = [final_positions = pane.positions, base_positions = base_pane.positions,
                    choice](int f) {
    return choice->supplemental ? final_positions(f) : base_positions(f);
  };
  pane.heat = [heat, choice](int f) -> Eigen::VectorXf {
    if (!choice->on) return {};
    return (heat->field(f, choice->supplemental) / heat->scale()).cast<float>();
  };
  return pane;
}

// An animation on `topology` when the vertex counts agree, else as points.
ViewPane animation_pane(const std::string& label, std::shared_ptr<const Animation> animation,
                        std::shared_ptr<const Mesh> topology) {
  ViewPane pane;
  pane.label = label;
  if (topology && topology->num_vertices() == animation->points_per_frame())
    pane.topology = std::move(topology);
  pane.num_frames = animation->num_frames();
  pane.positions = [animation](int f) { return animation->frames[f]; };
  return pane;
}

// The source of a TPS match (its animation on the source neutral, markers at their vertices).
ViewPane source_pane(std::shared_ptr<const ProportionMatch> match) {
  std::shared_ptr<const Mesh> topology;
  if (match->source_neutral) topology = std::shared_ptr<const Mesh>(match, &*match->source_neutral);
  ViewPane pane = animation_pane("source", match->source, topology);
  const bool full_mesh = match->source->kind == Animation::Kind::FullMesh;
  for (int m = 0; m < match->markers.size(); ++m) {
    pane.marker_vertices.push_back(full_mesh ? match->markers.markers[m].source_vertex : m);
    pane.marker_region.push_back(match->regions.marker_region[m]);
  }
  if (!full_mesh) pane.vertex_region = match->regions.marker_region;
  return pane;
}

// Target-side markers of a match on a target pane.
void add_target_markers(ViewPane& pane, const ProportionMatch& match) {
  pane.marker_vertices = match.marker_vertices;
  pane.marker_region = match.regions.marker_region;
  if (pane.vertex_region.empty()) {
    // Colour the surface with the match's regions, indexed as the markers' regions.
    const std::vector<int> index =
        region_indices(match.vertex_regions.names, Regions{match.regions.names, {}});
    for (int r : match.vertex_regions.vertex_region)
      pane.vertex_region.push_back(r >= 0 && r < int(index.size()) ? index[r] : -1);
  }
}

}  // namespace

struct InspectorPanel::Parts {
  QLabel* summary = nullptr;
  QWidget* view_area = nullptr;
  ViewportWidget* viewport = nullptr;
  TimelineWidget* timeline = nullptr;
  QStackedWidget* plots = nullptr;
  PcaPlotWidget* pca = nullptr;
  ErrorPlotWidget* errors = nullptr;
  QWidget* heat_bar = nullptr;
  QCheckBox* heat_on = nullptr;
  QRadioButton *show_base = nullptr, *show_final = nullptr;
  HeatLegend* legend = nullptr;
  QListWidget* worst = nullptr;
  std::shared_ptr<ErrorHeat> heat;
  std::shared_ptr<HeatChoice> choice = std::make_shared<HeatChoice>();
  QCheckBox *wireframe = nullptr, *regions = nullptr, *markers = nullptr, *flat = nullptr,
            *smooth = nullptr;
  // The last mesh seen per vertex count: a node without one of its own (Load Markers, an OBJ
  // sequence) is drawn on it.
  std::map<int, std::shared_ptr<const Mesh>> known_topology;
};

InspectorPanel::InspectorPanel(QWidget* parent)
    : QWidget(parent), parts_(std::make_unique<Parts>()) {
  Parts& p = *parts_;
  p.summary = new QLabel(this);
  p.summary->setWordWrap(true);
  p.viewport = new ViewportWidget(this);
  p.timeline = new TimelineWidget(this);
  p.pca = new PcaPlotWidget(this);
  p.errors = new ErrorPlotWidget(this);
  p.plots = new QStackedWidget(this);
  p.plots->addWidget(p.pca);
  p.plots->addWidget(p.errors);

  auto* toggles = new QHBoxLayout;
  auto toggle = [&](const QString& text, bool on, const QString& tip) {
    auto* box = new QCheckBox(text, this);
    box->setChecked(on);
    box->setToolTip(tip);
    toggles->addWidget(box);
    return box;
  };
  p.wireframe = toggle(tr("Wireframe"), true, tr("Polygon edges over the shading"));
  p.regions = toggle(tr("Regions"), true, tr("Tint the upper / lower (or named) regions"));
  p.markers = toggle(tr("Markers"), true, tr("Marker points, coloured by region"));
  p.flat = toggle(tr("Flat"), false, tr("Faceted shading instead of smooth normals"));
  p.smooth = toggle(tr("Smooth preview"), false, tr("OpenSubdiv refinement (2 levels)"));
  auto* frame = new QPushButton(tr("Frame"), this);
  frame->setToolTip(tr("Fit the view to the content (F)"));
  toggles->addWidget(frame);
  toggles->addStretch();

  // The heat map's row: on/off, base | supplemental (A/B), the legend.
  p.heat_bar = new QWidget(this);
  auto* heat_row = new QHBoxLayout(p.heat_bar);
  heat_row->setContentsMargins(0, 0, 0, 0);
  p.heat_on = new QCheckBox(tr("Error heat map"), p.heat_bar);
  p.heat_on->setChecked(true);
  p.heat_on->setToolTip(tr("Per-vertex error on the target, on one scale for both results"));
  p.show_base = new QRadioButton(tr("Base"), p.heat_bar);
  p.show_final = new QRadioButton(tr("Supplemental"), p.heat_bar);
  p.show_final->setChecked(true);
  p.show_base->setToolTip(tr("The target posed by the base weights, and its error (A/B: B)"));
  p.show_final->setToolTip(tr("The target posed with the supplemental shapes, and its error"));
  p.legend = new HeatLegend(p.heat_bar);
  heat_row->addWidget(p.heat_on);
  heat_row->addWidget(p.show_base);
  heat_row->addWidget(p.show_final);
  heat_row->addWidget(p.legend, 1);
  p.heat_bar->hide();

  p.view_area = new QWidget(this);
  auto* view_layout = new QVBoxLayout(p.view_area);
  view_layout->setContentsMargins(0, 0, 0, 0);
  view_layout->addLayout(toggles);
  view_layout->addWidget(p.heat_bar);
  view_layout->addWidget(p.viewport, 1);
  view_layout->addWidget(p.timeline);

  p.worst = new QListWidget(this);
  p.worst->setToolTip(tr("The frames with the largest supplemental error; click to go there"));
  p.worst->setMaximumWidth(240);
  p.worst->hide();
  auto* plots_row = new QSplitter(Qt::Horizontal, this);
  plots_row->addWidget(p.plots);
  plots_row->addWidget(p.worst);
  plots_row->setStretchFactor(0, 1);

  auto* splitter = new QSplitter(Qt::Vertical, this);
  splitter->addWidget(p.view_area);
  splitter->addWidget(plots_row);
  splitter->setStretchFactor(0, 3);
  splitter->setStretchFactor(1, 2);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addWidget(p.summary);
  layout->addWidget(splitter, 1);

  auto apply_options = [this] {
    const Parts& q = *parts_;
    q.viewport->set_options(DrawOptions{q.wireframe->isChecked(), q.regions->isChecked(),
                                        q.flat->isChecked(), q.markers->isChecked()});
  };
  for (QCheckBox* box : {p.wireframe, p.regions, p.markers, p.flat})
    connect(box, &QCheckBox::toggled, this, apply_options);
  connect(p.smooth, &QCheckBox::toggled, this,
          [this](bool on) { parts_->viewport->set_smooth_levels(on ? 2 : 0); });
  connect(frame, &QPushButton::clicked, p.viewport, &ViewportWidget::frame_all);
  const auto heat_changed = [this] {
    Parts& q = *parts_;
    q.choice->on = q.heat_on->isChecked();
    q.choice->supplemental = q.show_final->isChecked();
    q.legend->setVisible(q.choice->on);
    q.viewport->refresh();
  };
  connect(p.heat_on, &QCheckBox::toggled, this, heat_changed);
  connect(p.show_final, &QRadioButton::toggled, this, heat_changed);
  // Clicking a frame in the error chart, the Fig. 4 scatter or the worst-frames list goes there.
  connect(p.errors, &ErrorPlotWidget::frame_clicked, p.timeline, &TimelineWidget::set_frame);
  connect(p.pca, &PcaPlotWidget::frame_clicked, p.timeline, &TimelineWidget::set_frame);
  connect(p.worst, &QListWidget::itemClicked, this, [this](QListWidgetItem* item) {
    parts_->timeline->set_frame(item->data(Qt::UserRole).toInt());
  });
  connect(p.timeline, &TimelineWidget::frame_changed, this, [this](int f) {
    parts_->viewport->set_frame(f);
    parts_->pca->set_current_frame(f);
    parts_->errors->set_current_frame(f);
  });
  clear();
}

InspectorPanel::~InspectorPanel() = default;

void InspectorPanel::clear() {
  Parts& p = *parts_;
  p.summary->setText(tr("Select a node to inspect its data."));
  p.viewport->clear();
  p.timeline->set_frames(0, 30);
  p.pca->clear();
  p.errors->clear();
  p.plots->hide();
  p.heat.reset();
  p.heat_bar->hide();
  p.worst->clear();
  p.worst->hide();
}

void InspectorPanel::inspect(const Inspection& inspection) {
  Parts& p = *parts_;
  const auto& in = inspection.inputs;
  const auto& out = inspection.outputs;
  std::vector<ViewPane> panes;
  QWidget* plot = nullptr;
  double fps = 30;
  std::vector<int> frame_numbers;
  int first_frame = 0;

  const auto match = port_value<ProportionMatch>(in);
  auto with_source = [&](ViewPane target) {
    if (match) {
      panes.push_back(source_pane(match));
      fps = match->source->fps;
      frame_numbers = match->source->frame_numbers;
    }
    panes.push_back(std::move(target));
  };

  p.heat.reset();
  if (const auto report = port_value<RetargetReport>(out)) {
    p.errors->set_report(report);
    plot = p.errors;
    const auto rig = passed_on_or_read<Rig>(out, in, "target");
    const auto weights = passed_on_or_read<Weights>(out, in, "weights");
    const auto base = passed_on_or_read<Weights>(out, in, "base_weights");
    p.heat = ErrorHeat::make({report, match, rig, port_value<Rig>(in, "deformed"), base, weights,
                              port_value<Animation>(in, "truth"),
                              port_value<ObjSequence>(in, "truth_frames")});
    if (p.heat)
      with_source(heat_pane(rig, base, weights, p.heat, p.choice));
    else if (rig && weights)
      with_source(posed_pane("target (final weights)", rig, weights));
  } else if (const auto spaces = port_value<ExpressionSpaces>(out)) {
    p.pca->set_spaces(spaces);
    plot = p.pca;
    if (const auto deformed = port_value<Rig>(in, "deformed")) {
      ViewPane target = rig_pane("deformed target", deformed);
      if (match) add_target_markers(target, *match);
      with_source(std::move(target));
    }
  } else if (const auto weights = port_value<Weights>(out)) {
    // The target's own proportions when wired (FinalSolve), else the deformed twin (BaseSolve).
    std::string label = "target";
    auto rig = port_value<Rig>(in, "target");
    if (!rig && (rig = port_value<Rig>(in, "deformed"))) label = "deformed target";
    if (!rig) rig = port_value<Rig>(in);
    if (rig) with_source(posed_pane(label, rig, weights));
  } else if (const auto animation = port_value<Animation>(out)) {
    std::shared_ptr<const Mesh> topology;
    if (const auto rig = port_value<Rig>(in))
      topology = std::shared_ptr<const Mesh>(rig, &rig->neutral);
    if (!topology && p.known_topology.count(animation->points_per_frame()))
      topology = p.known_topology[animation->points_per_frame()];
    if (animation->num_frames() > 0) {
      panes.push_back(animation_pane(inspection.node_name, animation, topology));
      fps = animation->fps;
      frame_numbers = animation->frame_numbers;
    }
  } else if (const auto own = port_value<ProportionMatch>(out)) {
    ViewPane source = source_pane(own);
    source.num_frames = 1;  // the neutral, where the markers were matched
    panes.push_back(std::move(source));
    if (const auto deformed = port_value<Rig>(out, "deformed")) {
      ViewPane target = rig_pane("deformed target", deformed);
      add_target_markers(target, *own);
      panes.push_back(std::move(target));
    }
  } else if (const auto supplement = port_value<SupplementInfo>(out)) {
    // Shell Sculpt: the rig with its new shapes, starting at the first one added.
    for (const char* name : {"target", "deformed"})
      if (const auto rig = port_value<Rig>(out, name)) {
        panes.push_back(rig_pane(std::string(name) + " rig", rig));
        if (!supplement->added.empty())
          first_frame = 1 + std::max(rig->find_shape(supplement->added.front().name), 0);
      }
  } else if (const auto rig = port_value<Rig>(out)) {
    panes.push_back(rig_pane(inspection.node_name, rig));
  } else if (const auto mesh = port_value<Mesh>(out)) {
    ViewPane pane;
    pane.label = inspection.node_name;
    pane.topology = mesh;
    pane.positions = [mesh](int) { return mesh->V; };
    panes.push_back(std::move(pane));
  } else if (const auto markers = port_value<CaseMarkers>(out)) {
    // Drawn on the last target mesh seen that holds every marker's vertex.
    int needed = 0;
    for (const auto& marker : markers->markers.markers)
      needed = std::max(needed, marker.target_vertex + 1);
    const auto it = p.known_topology.lower_bound(needed);
    if (it != p.known_topology.end()) {
      ViewPane pane;
      pane.label = inspection.node_name + " (target markers)";
      pane.topology = it->second;
      pane.positions = [mesh = it->second](int) { return mesh->V; };
      pane.marker_vertices = markers->markers.target_vertices();
      const MarkerRegions regions = marker_regions(markers->markers);
      pane.marker_region = regions.marker_region;
      if (int(markers->regions.vertex_region.size()) == it->first) {
        const std::vector<int> index =
            region_indices(markers->regions.names, Regions{regions.names, {}});
        for (int r : markers->regions.vertex_region)
          pane.vertex_region.push_back(r >= 0 && r < int(index.size()) ? index[r] : -1);
      }
      panes.push_back(std::move(pane));
    }
  }

  for (const auto& pane : panes)
    if (pane.topology) p.known_topology[pane.topology->num_vertices()] = pane.topology;

  QString summary =
      QString::fromStdString("<b>" + inspection.node_name + "</b> (" + inspection.node_type + ")");
  for (const auto& port : out)
    summary += QString::fromStdString("  · " + port.name + ": " + port.type +
                                      (port.value ? "" : " (not evaluated)"));
  if (panes.empty() && !plot) summary += tr("  — nothing to draw for these values");
  p.summary->setText(summary);

  int frames = 0;
  for (const auto& pane : panes) frames = std::max(frames, pane.num_frames);
  p.viewport->set_panes(std::move(panes));
  p.view_area->setVisible(p.viewport->num_panes() > 0);
  p.timeline->set_frames(frames, fps, frame_numbers);
  if (plot) {
    p.plots->setCurrentWidget(plot);
    p.plots->show();
  } else {
    p.plots->hide();
  }
  if (plot != p.pca) p.pca->clear();
  if (plot != p.errors) p.errors->clear();
  p.heat_bar->setVisible(p.heat != nullptr);
  p.worst->clear();
  p.worst->setVisible(p.heat != nullptr);
  if (p.heat) {
    p.legend->set_scale(p.heat->scale(), QString::fromUtf8(describe(p.heat->kind())));
    const std::vector<FrameReport>& frames = port_value<RetargetReport>(out)->result.frames;
    for (int f : p.heat->worst_frames(10)) {
      auto* item = new QListWidgetItem(tr("frame %1: %2 (base %3)")
                                           .arg(frames[size_t(f)].frame_number)
                                           .arg(p.heat->frame_error(f, true), 0, 'g', 3)
                                           .arg(p.heat->frame_error(f, false), 0, 'g', 3));
      item->setData(Qt::UserRole, f);
      QString regions;
      for (const auto& [name, rms] : p.heat->region_errors(f))
        regions += QString("\n%1: %2").arg(QString::fromStdString(name)).arg(rms, 0, 'g', 3);
      item->setToolTip(tr("RMS per region, supplemental:") + regions);
      p.worst->addItem(item);
    }
  }
  p.timeline->set_frame(first_frame);
  p.viewport->set_frame(first_frame);
}

ViewportWidget* InspectorPanel::viewport() const {
  return parts_->viewport;
}
TimelineWidget* InspectorPanel::timeline() const {
  return parts_->timeline;
}
PcaPlotWidget* InspectorPanel::pca_plot() const {
  return parts_->pca;
}
ErrorPlotWidget* InspectorPanel::error_plot() const {
  return parts_->errors;
}
const ErrorHeat* InspectorPanel::heat() const {
  return parts_->heat.get();
}
HeatLegend* InspectorPanel::heat_legend() const {
  return parts_->legend;
}
QCheckBox* InspectorPanel::heat_toggle() const {
  return parts_->heat_on;
}
QRadioButton* InspectorPanel::show_base() const {
  return parts_->show_base;
}
QRadioButton* InspectorPanel::show_supplemental() const {
  return parts_->show_final;
}
QListWidget* InspectorPanel::worst_frames() const {
  return parts_->worst;
}

}  // namespace fg::ui
