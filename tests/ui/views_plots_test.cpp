// The inspector's plots and routing on real values: the procedural sample (written by the built
// `facegraph sample`) retargeted by core's retarget(). Fig. 4: the red series holds exactly the
// problematic frames, the range box is the target's extremes; the error chart holds the report's
// per-frame RMS; InspectorPanel shows the chart and the source | target panes a node's values call
// for. Offscreen platform (no GL drawing here; editor_e2e_test draws under Xvfb).
#include <gtest/gtest.h>

#include <QChartView>
#include <QCheckBox>
#include <QComboBox>
#include <QCoreApplication>
#include <QKeyEvent>
#include <QLineSeries>
#include <QListWidget>
#include <QMouseEvent>
#include <QProcess>
#include <QRadioButton>
#include <QScatterSeries>
#include <QSignalSpy>
#include <QTest>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <memory>

#include "core/error_field.hpp"
#include "core/io/retarget_case.hpp"
#include "core/retarget.hpp"
#include "core/retarget_stages.hpp"
#include "nodes/face_values.hpp"
#include "tests/support/temp_folder.hpp"
#include "ui/views/error_heat.hpp"
#include "ui/views/error_plot_widget.hpp"
#include "ui/views/heat_legend.hpp"
#include "ui/views/inspector_panel.hpp"
#include "ui/views/pca_plot_widget.hpp"
#include "ui/views/timeline_widget.hpp"
#include "ui/views/viewport_widget.hpp"

namespace fg::ui {
namespace {

using fg::testing::TempFolder;

constexpr int kFrames = 40;

struct Retargeted {
  RetargetCase c;
  RetargetOptions options;
  RetargetResult result;
  std::shared_ptr<const nodes::ExpressionSpaces> spaces;
  std::shared_ptr<const nodes::RetargetReport> report;
  graph::ValuePtr spaces_value, report_value;  // the same, as wire values
};

class ViewsPlots : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = new TempFolder;
    const QString sample = QString::fromStdString((folder_->path() / "sample").string());
    QProcess process;
    process.start(FACEGRAPH_BINARY_DIR "/cli/facegraph",
                  {"sample", "--out", sample, "--frames", QString::number(kFrames)});
    ASSERT_TRUE(process.waitForFinished(120000)) << "facegraph sample did not finish";
    ASSERT_EQ(process.exitCode(), 0) << process.readAllStandardError().toStdString();
    data_ = new Retargeted;
    data_->c = read_case(sample.toStdString());
    data_->result = retarget(data_->c, data_->options);
    data_->spaces_value = graph::make_value(
        nodes::ExpressionSpaces{data_->options.variance_kept, data_->result.spaces});
    data_->report_value = graph::make_value(nodes::RetargetReport{data_->result, data_->options});
    data_->spaces = std::shared_ptr<const nodes::ExpressionSpaces>(
        data_->spaces_value, graph::value_if<nodes::ExpressionSpaces>(*data_->spaces_value));
    data_->report = std::shared_ptr<const nodes::RetargetReport>(
        data_->report_value, graph::value_if<nodes::RetargetReport>(*data_->report_value));
  }
  static void TearDownTestSuite() {
    delete data_;
    delete folder_;
  }
  void SetUp() override { ASSERT_NE(data_, nullptr); }

  static TempFolder* folder_;
  static Retargeted* data_;
};
TempFolder* ViewsPlots::folder_ = nullptr;
Retargeted* ViewsPlots::data_ = nullptr;

std::vector<QPointF> points_of(const QXYSeries* series) {
  const QList<QPointF> points = series->points();
  return {points.begin(), points.end()};
}

TEST_F(ViewsPlots, ScatterRedPointsAreExactlyTheProblematicFramesAndTheBoxTheTargetExtremes) {
  int regions_with_problems = 0;
  for (const RegionExpressionSpace& space : data_->result.spaces) {
    ASSERT_GE(space.num_axes(), 1) << space.region;
    const int ax = 0, ay = std::min(1, space.num_axes() - 1);
    const PcaScatter s = pca_scatter(space, ax, ay);
    const int flagged =
        int(std::count(space.is_problematic.begin(), space.is_problematic.end(), true));
    EXPECT_EQ(int(s.problematic.size()), flagged) << space.region;
    EXPECT_EQ(int(s.problematic.size() + s.source.size()), kFrames);
    EXPECT_EQ(int(s.target.size()), space.target_projections.rows());
    for (std::size_t i = 0; i < s.problematic.size(); ++i) {
      const int f = s.problematic_frames[i];
      EXPECT_TRUE(space.is_problematic[f]);
      EXPECT_DOUBLE_EQ(s.problematic[i].x(), space.source_projections(f, ax));
      EXPECT_DOUBLE_EQ(s.problematic[i].y(), space.source_projections(f, ay));
    }
    for (int f : s.source_frames) EXPECT_FALSE(space.is_problematic[f]);
    EXPECT_DOUBLE_EQ(s.range.left(), space.target_min(ax));
    EXPECT_DOUBLE_EQ(s.range.right(), space.target_max(ax));
    EXPECT_DOUBLE_EQ(s.range.top(), space.target_min(ay));
    EXPECT_DOUBLE_EQ(s.range.bottom(), space.target_max(ay));
    // Every target row lies in its own range box (it defines it).
    for (const QPointF& p : s.target) {
      EXPECT_GE(p.x(), s.range.left() - 1e-12);
      EXPECT_LE(p.x(), s.range.right() + 1e-12);
    }
    regions_with_problems += flagged > 0;
  }
  // The sample's target lacks five source expressions: some frames leave its range.
  EXPECT_GE(regions_with_problems, 1);
}

TEST_F(ViewsPlots, WidgetSeriesFollowTheRegionAndAxisChoice) {
  PcaPlotWidget plot;
  plot.set_spaces(data_->spaces);
  int region = -1;
  for (int r = 0; r < int(data_->result.spaces.size()); ++r)
    if (!data_->result.spaces[r].problematic.empty() && data_->result.spaces[r].num_axes() >= 2) {
      region = r;
      break;
    }
  ASSERT_GE(region, 0) << "no region with problematic frames and two axes";
  const RegionExpressionSpace& space = data_->result.spaces[region];
  plot.set_view(region, 1, 0);
  EXPECT_EQ(plot.region(), region);
  const PcaScatter swapped = pca_scatter(space, 1, 0);
  EXPECT_EQ(points_of(plot.problematic_series()), swapped.problematic);
  EXPECT_EQ(points_of(plot.target_series()), swapped.target);
  EXPECT_EQ(points_of(plot.source_series()), swapped.source);
  EXPECT_EQ(plot.problematic_series()->color(), QColor(230, 30, 30));
  const std::vector<QPointF> box = points_of(plot.range_box());
  ASSERT_EQ(box.size(), 5u);  // closed rectangle
  EXPECT_EQ(box.front(), box.back());
  auto at = [](double value, double a, double b) {
    const double tolerance = 1e-12 * std::max({std::abs(a), std::abs(b), 1.0});
    return std::abs(value - a) <= tolerance || std::abs(value - b) <= tolerance;
  };
  for (const QPointF& corner : box) {
    EXPECT_TRUE(at(corner.x(), space.target_min(1), space.target_max(1))) << corner.x();
    EXPECT_TRUE(at(corner.y(), space.target_min(0), space.target_max(0))) << corner.y();
  }
  // Out-of-range choices are clamped to the region's kept axes.
  plot.set_view(region, 99, 99);
  EXPECT_EQ(plot.axis_x(), space.num_axes() - 1);
  // The current frame is ringed at its projection.
  plot.set_view(region, 0, 1);
  plot.set_current_frame(space.problematic.front().frame);
  EXPECT_EQ(plot.chart_view()->chart()->series().size(), 5);
}

TEST_F(ViewsPlots, ErrorChartHoldsTheReportPerFrameRms) {
  ErrorPlotWidget plot;
  plot.set_report(data_->report);
  const auto& frames = data_->result.frames;
  ASSERT_EQ(plot.marker_base_series()->count(), int(frames.size()));
  ASSERT_EQ(plot.marker_final_series()->count(), int(frames.size()));
  ASSERT_TRUE(data_->result.has_truth);
  ASSERT_EQ(plot.surface_final_series()->count(), int(frames.size()));
  // The estimate without truth, leave-markers-out validation, is drawn too.
  ASSERT_EQ(plot.held_out_final_series()->count(), int(frames.size()));
  EXPECT_TRUE(plot.held_out_final_series()->isVisible());
  double base = 0, final = 0;
  for (int f = 0; f < int(frames.size()); ++f) {
    EXPECT_EQ(plot.marker_base_series()->at(f),
              QPointF(frames[f].frame_number, frames[f].marker_base.rms));
    EXPECT_EQ(plot.marker_final_series()->at(f),
              QPointF(frames[f].frame_number, frames[f].marker_final.rms));
    EXPECT_EQ(plot.surface_base_series()->at(f).y(), frames[f].surface_base->rms);
    EXPECT_EQ(plot.held_out_base_series()->at(f),
              QPointF(frames[f].frame_number, frames[f].held_out_base));
    EXPECT_EQ(plot.held_out_final_series()->at(f),
              QPointF(frames[f].frame_number, frames[f].held_out_final));
    base += frames[f].marker_base.rms;
    final += frames[f].marker_final.rms;
  }
  EXPECT_LT(final, base) << "the supplemental shapes lower the mean marker error";
  plot.clear();
  EXPECT_EQ(plot.marker_base_series()->count(), 0);
}

graph::ValuePtr as_value(auto data) {
  return graph::make_value(std::move(data));
}

Inspection inspection(std::string name, std::string type, std::vector<InspectedPort> inputs,
                      std::vector<InspectedPort> outputs) {
  return Inspection{std::move(name), std::move(type), std::move(inputs), std::move(outputs)};
}

TEST_F(ViewsPlots, InspectorShowsWhatEachNodesValuesCallFor) {
  const RetargetCase& c = data_->c;
  const ProportionMatch match = match_proportions(
      c.target, c.markers, std::make_shared<Animation>(c.source), c.source_neutral,
      source_marker_options(data_->options), data_->options.tps);
  const graph::ValuePtr warp = as_value(match);
  InspectorPanel panel;
  panel.resize(900, 800);

  // Error Report: the chart, and the source | retargeted target side by side.
  panel.inspect(inspection("Report", "Error Report",
                           {{"warp", "Warp", warp},
                            {"target", "Rig", as_value(data_->result.target)},
                            {"weights", "Weights", as_value(data_->result.weights)}},
                           {InspectedPort{"report", "Report", data_->report_value}}));
  EXPECT_TRUE(panel.error_plot()->isVisibleTo(&panel));
  EXPECT_EQ(panel.error_plot()->marker_final_series()->count(), kFrames);
  ASSERT_EQ(panel.viewport()->num_panes(), 2);
  EXPECT_EQ(panel.viewport()->pane(0).label, "source");
  EXPECT_EQ(panel.timeline()->count(), kFrames);
  // The timeline drives both panes: frame 7 of the target is the rig at the final weights' row 7.
  panel.timeline()->set_frame(7);
  EXPECT_EQ(panel.viewport()->frame(), 7);
  EXPECT_TRUE(panel.viewport()->drawn_positions(0).isApprox(c.source.frames[7]));
  EXPECT_TRUE(panel.viewport()->drawn_positions(1).isApprox(data_->result.target_frame(7)));
  EXPECT_EQ(panel.viewport()->pane(1).marker_vertices.size(), 0u);

  // PCA Compare: the scatter with problematic frames, source | deformed target with markers.
  panel.inspect(
      inspection("Compare", "PCA Compare",
                 {{"warp", "Warp", warp}, {"deformed", "Rig", as_value(data_->result.deformed)}},
                 {InspectedPort{"spaces", "ExpressionSpace", data_->spaces_value}}));
  EXPECT_TRUE(panel.pca_plot()->isVisibleTo(&panel));
  EXPECT_FALSE(panel.error_plot()->isVisibleTo(&panel));
  EXPECT_EQ(panel.viewport()->num_panes(), 2);
  EXPECT_EQ(int(panel.viewport()->pane(1).marker_vertices.size()), c.markers.size());
  EXPECT_EQ(int(panel.viewport()->pane(0).marker_vertices.size()), c.markers.size());

  // Load Mesh: one static pane, no plot; its mesh then carries Load Markers' points.
  panel.inspect(inspection("TargetNeutral", "Load Mesh", {},
                           {InspectedPort{"mesh", "Mesh", as_value(c.target.neutral)}}));
  EXPECT_FALSE(panel.pca_plot()->isVisibleTo(&panel));
  ASSERT_EQ(panel.viewport()->num_panes(), 1);
  EXPECT_EQ(panel.timeline()->count(), 1);
  nodes::CaseMarkers markers{c.markers, c.target.regions};
  panel.inspect(inspection("Markers", "Load Markers", {},
                           {InspectedPort{"markers", "Markers", as_value(markers)}}));
  ASSERT_EQ(panel.viewport()->num_panes(), 1);
  EXPECT_EQ(panel.viewport()->pane(0).marker_vertices, c.markers.target_vertices());
  EXPECT_EQ(panel.viewport()->pane(0).vertex_region.size(), c.target.regions.vertex_region.size());

  // Load Rig: the neutral and then each shape along the timeline.
  panel.inspect(
      inspection("TargetRig", "Load Rig", {}, {InspectedPort{"rig", "Rig", as_value(c.target)}}));
  EXPECT_EQ(panel.timeline()->count(), 1 + c.target.num_shapes());
  panel.timeline()->set_frame(2);
  EXPECT_TRUE(panel.viewport()->drawn_positions(0).isApprox(c.target.shape_positions(1)));

  // An unevaluated node: nothing to draw, no plot.
  panel.inspect(
      inspection("FinalSolve", "NNLS Solve", {}, {InspectedPort{"weights", "Weights", nullptr}}));
  EXPECT_EQ(panel.viewport()->num_panes(), 0);
  EXPECT_FALSE(panel.pca_plot()->isVisibleTo(&panel));
}

// The heat map's field is the report's own error, vertex by vertex: with a truth, each frame's
// RMS over the target's vertices is the report's surface RMS, base and supplemental; without
// one, the warped source delta of this full-mesh source; for a marker-only source, the held-out
// distance at each marker (the report's held-out RMS per frame), spread over the face.
TEST_F(ViewsPlots, ErrorHeatIsTheReportsErrorPerVertex) {
  const RetargetCase& c = data_->c;
  const RetargetResult& r = data_->result;
  const auto match = std::make_shared<ProportionMatch>(match_proportions(
      c.target, c.markers, std::make_shared<Animation>(c.source), c.source_neutral,
      source_marker_options(data_->options), data_->options.tps));
  ErrorHeatInputs in{data_->report,
                     match,
                     std::make_shared<Rig>(r.target),
                     std::make_shared<Rig>(r.deformed),
                     std::make_shared<Weights>(r.base_weights),
                     std::make_shared<Weights>(r.weights),
                     std::make_shared<Animation>(*c.truth),
                     nullptr};
  const auto truth = ErrorHeat::make(in);
  ASSERT_NE(truth, nullptr);
  EXPECT_EQ(truth->kind(), ErrorFieldKind::Truth);
  EXPECT_EQ(truth->num_vertices(), r.target.num_vertices());
  double worst_rms = 0;
  for (int f : {0, 7, kFrames - 1}) {
    for (bool supplemental : {false, true}) {
      const Eigen::VectorXd e = truth->field(f, supplemental);
      const double rms = std::sqrt(e.squaredNorm() / double(e.size()));
      const auto& stats = supplemental ? r.frames[f].surface_final : r.frames[f].surface_base;
      EXPECT_NEAR(rms, stats->rms, 1e-9 * (1 + stats->rms)) << f;
      EXPECT_NEAR(e.maxCoeff(), stats->max, 1e-9 * (1 + stats->max)) << f;
    }
  }
  for (const FrameReport& fr : r.frames) worst_rms = std::max(worst_rms, fr.surface_final->rms);
  const std::vector<int> worst = truth->worst_frames(3);
  ASSERT_EQ(worst.size(), 3u);
  EXPECT_EQ(r.frames[worst[0]].surface_final->rms, worst_rms);
  EXPECT_GE(truth->frame_error(worst[0], true), truth->frame_error(worst[2], true));
  EXPECT_GT(truth->scale(), 0);
  EXPECT_FALSE(truth->region_errors(worst[0]).empty());

  in.truth = nullptr;
  const auto source = ErrorHeat::make(in);
  ASSERT_NE(source, nullptr);
  EXPECT_EQ(source->kind(), ErrorFieldKind::SourceDelta);
  EXPECT_EQ(source->field(3, true).size(), r.target.num_vertices());
  EXPECT_TRUE(source->field(3, false).allFinite());

  auto markers_only = std::make_shared<ProportionMatch>(*match);
  auto animation = std::make_shared<Animation>(c.source);
  animation->kind = Animation::Kind::MarkersOnly;
  markers_only->source = animation;
  in.match = markers_only;
  const auto held_out = ErrorHeat::make(in);
  ASSERT_NE(held_out, nullptr);
  EXPECT_EQ(held_out->kind(), ErrorFieldKind::HeldOutMarkers);
  for (int f : {0, 11}) {
    EXPECT_NEAR(held_out->frame_error(f, true), r.frames[f].held_out_final, 1e-12);
    const Eigen::VectorXd e = held_out->field(f, true);
    EXPECT_EQ(e.size(), r.target.num_vertices());
    EXPECT_GE(e.minCoeff(), -1e-9);  // a blend of distances stays within their range
  }
}

// A click in the error chart goes to the frame under the cursor; one on a Fig. 4 point to its
// frame (real mouse events on the shown charts).
TEST_F(ViewsPlots, ClickingAFrameInThePlotsNamesIt) {
  ErrorPlotWidget errors;
  errors.set_report(data_->report);
  errors.resize(700, 400);
  errors.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&errors));
  QChartView* view = errors.chart_view();
  const auto& frames = data_->result.frames;
  const QPointF value(frames[12].frame_number, frames[12].marker_base.rms);
  const QPoint at = view->mapFromScene(
      view->chart()->mapToScene(view->chart()->mapToPosition(value, errors.marker_base_series())));
  QSignalSpy clicked(&errors, &ErrorPlotWidget::frame_clicked);
  QTest::mouseClick(view->viewport(), Qt::LeftButton, {}, at);
  ASSERT_EQ(clicked.count(), 1);
  EXPECT_EQ(clicked[0][0].toInt(), 12);

  PcaPlotWidget pca;
  pca.set_spaces(data_->spaces);
  pca.resize(700, 500);
  pca.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&pca));
  ASSERT_GE(pca.problematic_series()->count(), 1);
  const PcaScatter scatter =
      pca_scatter(data_->spaces->regions[pca.region()], pca.axis_x(), pca.axis_y());
  QChartView* pview = pca.chart_view();
  const QPoint red = pview->mapFromScene(pview->chart()->mapToScene(
      pview->chart()->mapToPosition(scatter.problematic.front(), pca.problematic_series())));
  QSignalSpy picked(&pca, &PcaPlotWidget::frame_clicked);
  QTest::mouseClick(pview->viewport(), Qt::LeftButton, {}, red);
  ASSERT_EQ(picked.count(), 1);
  EXPECT_EQ(picked[0][0].toInt(), scatter.problematic_frames.front());
}

// Choose Retarget: the chart of the kept retarget's report, and the target posed with what the
// node passes on (the kept candidate's rig and weights), not with its first candidate's inputs.
TEST_F(ViewsPlots, InspectorPosesWhatChooseRetargetKeeps) {
  const RetargetResult& r = data_->result;
  InspectorPanel panel;
  panel.resize(900, 800);
  panel.inspect(inspection(
      "Choose", "Choose Retarget",
      {{"target", "Rig", as_value(r.target)}, {"weights", "Weights", as_value(r.base_weights)}},
      {InspectedPort{"report", "Report", data_->report_value},
       InspectedPort{"target", "Rig", as_value(r.target)},
       InspectedPort{"weights", "Weights", as_value(r.weights)}}));
  EXPECT_TRUE(panel.error_plot()->isVisibleTo(&panel));
  ASSERT_EQ(panel.viewport()->num_panes(), 1);
  panel.timeline()->set_frame(7);
  EXPECT_TRUE(panel.viewport()->drawn_positions(0).isApprox(r.target_frame(7)));
  EXPECT_FALSE(panel.viewport()->drawn_positions(0).isApprox(r.target_frame(7, false)));
}

TEST_F(ViewsPlots, InspectorPaintsTheHeatMapWithABAndTheWorstFrames) {
  const RetargetCase& c = data_->c;
  const RetargetResult& r = data_->result;
  const graph::ValuePtr warp = as_value(match_proportions(
      c.target, c.markers, std::make_shared<Animation>(c.source), c.source_neutral,
      source_marker_options(data_->options), data_->options.tps));
  InspectorPanel panel;
  panel.resize(900, 800);
  panel.inspect(inspection("Report", "Error Report",
                           {{"warp", "Warp", warp},
                            {"target", "Rig", as_value(r.target)},
                            {"deformed", "Rig", as_value(r.deformed)},
                            {"base_weights", "Weights", as_value(r.base_weights)},
                            {"weights", "Weights", as_value(r.weights)},
                            {"truth", "Animation", as_value(*c.truth)}},
                           {InspectedPort{"report", "Report", data_->report_value}}));
  ASSERT_NE(panel.heat(), nullptr);
  EXPECT_EQ(panel.heat()->kind(), ErrorFieldKind::Truth);
  EXPECT_EQ(panel.heat_legend()->scale(), panel.heat()->scale());
  EXPECT_EQ(panel.heat_legend()->title().toStdString(), describe(ErrorFieldKind::Truth));
  ASSERT_EQ(panel.viewport()->num_panes(), 2);
  panel.timeline()->set_frame(7);
  const Eigen::VectorXf heat = panel.viewport()->drawn_heat(1);
  ASSERT_EQ(heat.size(), r.target.num_vertices());
  EXPECT_TRUE(heat.isApprox((panel.heat()->field(7, true) / panel.heat()->scale()).cast<float>()));
  EXPECT_TRUE(panel.viewport()->drawn_positions(1).isApprox(r.target_frame(7)));
  // B: the base result, posed and measured; back to A; the heat map off.
  QTest::mouseClick(panel.show_base(), Qt::LeftButton);
  EXPECT_TRUE(panel.viewport()->drawn_positions(1).isApprox(r.target_frame(7, false)));
  EXPECT_TRUE(panel.viewport()->drawn_heat(1).isApprox(
      (panel.heat()->field(7, false) / panel.heat()->scale()).cast<float>()));
  QTest::mouseClick(panel.show_supplemental(), Qt::LeftButton);
  EXPECT_TRUE(panel.viewport()->drawn_positions(1).isApprox(r.target_frame(7)));
  panel.heat_toggle()->setChecked(false);
  EXPECT_EQ(panel.viewport()->drawn_heat(1).size(), 0);
  panel.heat_toggle()->setChecked(true);
  // The worst frames, worst first; choosing one goes there.
  QListWidget* worst = panel.worst_frames();
  ASSERT_EQ(worst->count(), 10);
  const int first = worst->item(0)->data(Qt::UserRole).toInt();
  EXPECT_EQ(first, panel.heat()->worst_frames(1).front());
  emit worst->itemClicked(worst->item(0));
  EXPECT_EQ(panel.timeline()->frame(), first);
  EXPECT_EQ(panel.viewport()->frame(), first);
  // Another node: no heat map.
  panel.inspect(
      inspection("TargetRig", "Load Rig", {}, {InspectedPort{"rig", "Rig", as_value(c.target)}}));
  EXPECT_EQ(panel.heat(), nullptr);
  EXPECT_FALSE(panel.worst_frames()->isVisibleTo(&panel));
}

TEST_F(ViewsPlots, SmoothPreviewShadesTheOpenSubdivRefinementOfTheCurrentFrame) {
  const Rig& rig = data_->c.target;
  InspectorPanel panel;
  panel.inspect(
      inspection("TargetRig", "Load Rig", {}, {InspectedPort{"rig", "Rig", as_value(rig)}}));
  panel.timeline()->set_frame(3);
  EXPECT_EQ(panel.viewport()->shown_surface(0).num_vertices(), rig.num_vertices());
  panel.viewport()->set_smooth_levels(2);
  const Mesh expected = make_subdivision_operator(rig.neutral, {2, SubdivisionScheme::Automatic})
                            .refine(rig.shape_positions(2));
  const Mesh& shown = panel.viewport()->shown_surface(0);
  EXPECT_GT(shown.num_vertices(), rig.num_vertices());
  EXPECT_TRUE(same_topology(shown, expected));
  EXPECT_TRUE(shown.V.isApprox(expected.V));
  EXPECT_EQ(panel.viewport()->drawn_positions(0).rows(), rig.num_vertices());  // the cage
  panel.viewport()->set_smooth_levels(0);
  EXPECT_EQ(panel.viewport()->shown_surface(0).num_vertices(), rig.num_vertices());
}

TEST_F(ViewsPlots, MouseOrbitsPansAndZoomsEveryPaneTogether) {
  const RetargetCase& c = data_->c;
  const ProportionMatch match = match_proportions(
      c.target, c.markers, std::make_shared<Animation>(c.source), c.source_neutral,
      source_marker_options(data_->options), data_->options.tps);
  InspectorPanel panel;
  panel.resize(900, 700);
  panel.inspect(inspection(
      "FinalSolve", "NNLS Solve",
      {{"warp", "Warp", as_value(match)}, {"target", "Rig", as_value(data_->result.target)}},
      {InspectedPort{"weights", "Weights", as_value(data_->result.weights)}}));
  ViewportWidget* viewport = panel.viewport();
  ASSERT_EQ(viewport->num_panes(), 2);
  auto send_mouse = [&](QEvent::Type type, QPointF at, Qt::MouseButtons buttons,
                        Qt::KeyboardModifiers modifiers = Qt::NoModifier) {
    QMouseEvent event(type, at, viewport->mapToGlobal(at),
                      type == QEvent::MouseMove ? Qt::NoButton : Qt::MouseButton(int(buttons)),
                      buttons, modifiers);
    QCoreApplication::sendEvent(viewport, &event);
  };
  const OrbitCamera framed = viewport->camera(1), framed_source = viewport->camera(0);
  send_mouse(QEvent::MouseButtonPress, {100, 100}, Qt::LeftButton);
  send_mouse(QEvent::MouseMove, {160, 130}, Qt::LeftButton);
  EXPECT_NE(viewport->camera(1).yaw, framed.yaw);
  EXPECT_NE(viewport->camera(1).pitch, framed.pitch);
  EXPECT_EQ(viewport->camera(0).yaw, viewport->camera(1).yaw);  // the panes turn together
  EXPECT_EQ(viewport->camera(1).target, framed.target);

  send_mouse(QEvent::MouseButtonPress, {100, 100}, Qt::MiddleButton);
  send_mouse(QEvent::MouseMove, {140, 100}, Qt::MiddleButton);
  EXPECT_NE(viewport->camera(1).target, framed.target);
  EXPECT_EQ(viewport->camera(1).distance, framed.distance);

  QWheelEvent wheel({100, 100}, viewport->mapToGlobal(QPointF(100, 100)), QPoint(), QPoint(0, 120),
                    Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
  QCoreApplication::sendEvent(viewport, &wheel);
  EXPECT_LT(viewport->camera(1).distance, framed.distance);
  EXPECT_NEAR(viewport->camera(0).distance / framed_source.distance,
              viewport->camera(1).distance / framed.distance, 1e-12);

  QKeyEvent frame_key(QEvent::KeyPress, Qt::Key_F, Qt::NoModifier, "f");
  QCoreApplication::sendEvent(viewport, &frame_key);
  EXPECT_TRUE(viewport->camera(1).target.isApprox(framed.target));
}

}  // namespace
}  // namespace fg::ui
