// The editor end to end, under Xvfb (Mesa's llvmpipe; see tests/ui/CMakeLists.txt): the
// procedural sample written by the built `facegraph sample`, samples/supplemental_retarget.json
// opened beside it, evaluated on the editor's worker, FinalSolve selected — the viewport's
// framebuffer must hold shaded meshes inside their projected bounds, source | target — then
// Report selected — the per-frame error chart; Compare selected — the Fig. 4 plot must show red
// problematic points.
// With FACEGRAPH_SCREENSHOT_DIR set it also writes editor.png, heat_map.png, pca_plot.png and
// (diving into groups) group.png there (how docs/images/ is made: see docs/images/README.md).
#include <gtest/gtest.h>

#include <QBuffer>
#include <QChartView>
#include <QCheckBox>
#include <QDockWidget>
#include <QLineEdit>
#include <QLineSeries>
#include <QListWidget>
#include <QProcess>
#include <QRadioButton>
#include <QScatterSeries>
#include <QSignalSpy>
#include <QTest>
#include <QToolButton>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "core/io/atomic_file.hpp"
#include "tests/support/temp_folder.hpp"
#include "ui/breadcrumb_bar.hpp"
#include "ui/graph_document.hpp"
#include "ui/graph_scene.hpp"
#include "ui/graph_view.hpp"
#include "ui/main_window.hpp"
#include "ui/node_item.hpp"
#include "ui/node_search.hpp"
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
constexpr int kEvaluationTimeoutMs = 300000;

// The sample in <root>/out/sample and the preset in <root>/samples/, so that the preset's own
// relative paths (../out/sample/...) find it.
std::filesystem::path prepare_case(const std::filesystem::path& root,
                                   const std::string& name = "supplemental_retarget.json") {
  QProcess process;
  process.start(FACEGRAPH_BINARY_DIR "/cli/facegraph",
                {"sample", "--out", QString::fromStdString((root / "out" / "sample").string()),
                 "--frames", QString::number(kFrames)});
  EXPECT_TRUE(process.waitForFinished(120000));
  EXPECT_EQ(process.exitCode(), 0) << process.readAllStandardError().toStdString();
  const auto preset = root / "samples" / name;
  std::filesystem::create_directories(preset.parent_path());
  std::filesystem::copy_file(std::filesystem::path(FACEGRAPH_SOURCE_DIR) / "samples" / name,
                             preset);
  return preset;
}

// Shows `window`, opens `preset` and evaluates it to a successful end.
void show_and_evaluate(MainWindow& window, const std::filesystem::path& preset) {
  window.resize(1280, 960);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(window.open_preset(QString::fromStdString(preset.string())));
  QSignalSpy finished(&window, &MainWindow::evaluation_finished);
  window.evaluate();
  ASSERT_TRUE(finished.wait(kEvaluationTimeoutMs)) << "evaluation did not finish";
  ASSERT_TRUE(finished.front().front().toBool()) << "evaluation failed";
}

void select_and_wait(MainWindow& window, const QString& node) {
  QSignalSpy shown(&window, &MainWindow::inspection_shown);
  window.select_node(node);
  if (shown.isEmpty()) {
    ASSERT_TRUE(shown.wait(60000)) << "no inspection of " << node.toStdString();
  }
}

struct PixelStats {
  int pixels = 0, not_clear = 0;
  std::set<QRgb> colours;  // of the pixels that are not the clear colour
  double luminance_sd = 0;
};

PixelStats pixel_stats(const QImage& image, const QRect& rect, QRgb clear) {
  PixelStats s;
  double sum = 0, sum2 = 0;
  const QRect inside = rect.intersected(image.rect());
  for (int y = inside.top(); y <= inside.bottom(); ++y)
    for (int x = inside.left(); x <= inside.right(); ++x) {
      const QRgb c = image.pixel(x, y) | 0xff000000u;
      ++s.pixels;
      if (c == clear) continue;
      ++s.not_clear;
      s.colours.insert(c);
      const double l = 0.299 * qRed(c) + 0.587 * qGreen(c) + 0.114 * qBlue(c);
      sum += l;
      sum2 += l * l;
    }
  if (s.not_clear > 1) {
    const double mean = sum / s.not_clear;
    s.luminance_sd = std::sqrt(std::max(sum2 / s.not_clear - mean * mean, 0.0));
  }
  return s;
}

QRect scaled(const QRect& r, double scale) {
  return QRect(int(r.x() * scale), int(r.y() * scale), int(r.width() * scale),
               int(r.height() * scale));
}

void save_png(const QImage& image, const std::filesystem::path& path) {
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  ASSERT_TRUE(image.save(&buffer, "PNG")) << path;
  write_file_atomically(path, bytes.toStdString());
}

TEST(EditorEndToEnd, EvaluatesTheSupplementalPresetAndDrawsMeshesAndTheFig4Plot) {
  TempFolder folder;
  const std::filesystem::path preset = prepare_case(folder.path());
  ASSERT_FALSE(::testing::Test::HasFailure());

  MainWindow window;
  show_and_evaluate(window, preset);
  ASSERT_FALSE(::testing::Test::HasFatalFailure());

  // FinalSolve: the source and the target posed by the final weights, side by side.
  select_and_wait(window, "FinalSolve");
  ViewportWidget* viewport = window.inspector()->viewport();
  ASSERT_TRUE(viewport->isVisible());
  ASSERT_EQ(viewport->num_panes(), 2);
  EXPECT_EQ(window.inspector()->timeline()->count(), kFrames);
  window.inspector()->timeline()->set_frame(kFrames / 2);
  const QImage image = viewport->grabFramebuffer();
  ASSERT_FALSE(image.isNull());
  const double scale = double(image.width()) / viewport->width();
  const QRgb clear = viewport->clear_color().rgb();
  for (int p = 0; p < viewport->num_panes(); ++p) {
    SCOPED_TRACE(viewport->pane(p).label);
    const QRect bounds = scaled(viewport->projected_bounds(p), scale);
    ASSERT_GT(bounds.width(), 50);
    ASSERT_GT(bounds.height(), 50);
    const PixelStats mesh = pixel_stats(image, bounds, clear);
    // The face covers much of its box (it is not a thin outline) ...
    EXPECT_GT(mesh.not_clear, mesh.pixels / 3);
    // ... shaded: many distinct colours, not one flat fill.
    EXPECT_GE(mesh.colours.size(), 200u);
    EXPECT_GT(mesh.luminance_sd, 8.0);
    // And the GL image is not a full-screen fill: the pane's corner band below the box is clear.
    const QRect pane = scaled(viewport->pane_rect(p), scale);
    const QRect below(pane.left() + 2, bounds.bottom() + 3, pane.width() - 4,
                      pane.bottom() - bounds.bottom() - 4);
    if (below.height() > 4) {
      const PixelStats empty = pixel_stats(image, below, clear);
      EXPECT_LT(empty.not_clear, empty.pixels / 50 + 1);
    }
  }
  // The timeline drives the drawing: another frame, another image; so do the wireframe and the
  // OpenSubdiv smooth preview (a finer surface than the cage).
  window.inspector()->timeline()->set_frame(0);
  const QImage frame0 = viewport->grabFramebuffer();
  EXPECT_NE(frame0, image);
  DrawOptions options = viewport->options();
  options.wireframe = false;
  viewport->set_options(options);
  EXPECT_NE(viewport->grabFramebuffer(), frame0);
  viewport->set_smooth_levels(1);
  EXPECT_GT(viewport->shown_surface(1).num_vertices(), int(viewport->drawn_positions(1).rows()));
  const QImage smooth = viewport->grabFramebuffer();
  EXPECT_GE(pixel_stats(smooth, scaled(viewport->projected_bounds(1), scale), clear).colours.size(),
            200u);
  viewport->set_smooth_levels(0);
  options.wireframe = true;
  viewport->set_options(options);

  // Report: the per-frame error chart beside source | target.
  select_and_wait(window, "Report");
  ErrorPlotWidget* errors = window.inspector()->error_plot();
  ASSERT_TRUE(errors->isVisible());
  EXPECT_EQ(errors->marker_base_series()->count(), kFrames);
  EXPECT_EQ(errors->marker_final_series()->count(), kFrames);
  EXPECT_EQ(errors->surface_final_series()->count(), kFrames);  // the sample has a truth
  EXPECT_EQ(viewport->num_panes(), 2);

  // The error heat map on the target (the sample has a truth): it recolours the target pane, the
  // base result (B) looks different again, and off is the plain shading.
  InspectorPanel* inspector = window.inspector();
  ASSERT_NE(inspector->heat(), nullptr);
  EXPECT_TRUE(inspector->heat_legend()->isVisible());
  QListWidget* worst = inspector->worst_frames();
  ASSERT_TRUE(worst->isVisible());
  ASSERT_GE(worst->count(), 2);
  // A real click on the second-worst frame goes there.
  QTest::mouseClick(worst->viewport(), Qt::LeftButton, {},
                    worst->visualItemRect(worst->item(1)).center());
  const int second = worst->item(1)->data(Qt::UserRole).toInt();
  EXPECT_EQ(inspector->timeline()->frame(), second);
  EXPECT_EQ(viewport->frame(), second);
  const QRect target_box = scaled(viewport->projected_bounds(1), scale);
  const QImage heat_a = viewport->grabFramebuffer();
  QTest::mouseClick(inspector->show_base(), Qt::LeftButton);
  const QImage heat_b = viewport->grabFramebuffer();
  QTest::mouseClick(inspector->heat_toggle(), Qt::LeftButton);
  const QImage plain = viewport->grabFramebuffer();
  QTest::mouseClick(inspector->heat_toggle(), Qt::LeftButton);
  QTest::mouseClick(inspector->show_supplemental(), Qt::LeftButton);
  const auto differing = [&](const QImage& a, const QImage& b) {
    int n = 0;
    for (int y = target_box.top(); y <= target_box.bottom(); ++y)
      for (int x = target_box.left(); x <= target_box.right(); ++x)
        n += a.pixel(x, y) != b.pixel(x, y);
    return n;
  };
  const int mesh_pixels = pixel_stats(plain, target_box, clear).not_clear;
  EXPECT_GT(differing(heat_a, plain), mesh_pixels / 3) << "the heat map does not recolour";
  EXPECT_GT(differing(heat_a, heat_b), 0) << "base and supplemental look the same";
  // A click in the error chart goes to the frame under the cursor.
  {
    QChartView* chart = errors->chart_view();
    ASSERT_EQ(inspector->heat()->num_frames(), kFrames);
    QLineSeries* base_series = errors->marker_base_series();
    const QPoint at = chart->mapFromScene(chart->chart()->mapToScene(
        chart->chart()->mapToPosition(base_series->at(12), base_series)));
    QTest::mouseClick(chart->viewport(), Qt::LeftButton, {}, at);
    EXPECT_EQ(inspector->timeline()->frame(), 12);
  }

  // Compare: Fig. 4 with the problematic frames in red.
  select_and_wait(window, "Compare");
  PcaPlotWidget* plot = window.inspector()->pca_plot();
  ASSERT_TRUE(plot->isVisible());
  EXPECT_GE(plot->problematic_series()->count(), 1);
  QTest::qWait(50);
  QChartView* view = plot->chart_view();
  const QImage chart = view->grab().toImage();
  // Inside the plot area only: the legend's swatch is red too.
  const QRect area =
      view->mapFromScene(view->chart()->mapToScene(view->chart()->plotArea())).boundingRect();
  ASSERT_GT(area.width(), 100);
  int red = 0;
  for (int y = area.top(); y <= area.bottom(); ++y)
    for (int x = area.left(); x <= area.right(); ++x) {
      const QRgb c = chart.pixel(QPoint(x, y) * chart.devicePixelRatio());
      red += qRed(c) > 190 && qGreen(c) < 80 && qBlue(c) < 80;
    }
  EXPECT_GE(red, 20) << "no red points in the grabbed chart";

  if (const char* dir = std::getenv("FACEGRAPH_SCREENSHOT_DIR")) {
    const std::filesystem::path out(dir);
    // Room for the inspector, and the whole graph in view.
    QList<QDockWidget*> right;
    for (QDockWidget* dock : window.findChildren<QDockWidget*>()) {
      if (dock->windowTitle() == "Attributes" || dock->windowTitle() == "Inspector")
        right.append(dock);
      if (dock->windowTitle() == "Log") window.resizeDocks({dock}, {90}, Qt::Vertical);
    }
    if (right.size() == 2) {
      window.resizeDocks(right, {700, 700}, Qt::Horizontal);
      window.resizeDocks(right, {150, 850}, Qt::Vertical);
    }
    QTest::qWait(100);
    window.view()->frame_all();
    QTest::qWait(100);
    const QImage editor = window.grab().toImage();
    save_png(editor, out / "editor.png");
    // The error heat map: Report selected, its worst frame shown.
    select_and_wait(window, "Report");
    window.inspector()->timeline()->set_frame(window.inspector()->heat()->worst_frames(1).front());
    QTest::qWait(100);
    save_png(window.grab().toImage(), out / "heat_map.png");
    // The scatter alone, at a readable size.
    PcaPlotWidget large;
    large.set_spaces(plot->spaces());
    large.resize(900, 560);
    large.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&large));
    save_png(large.grab().toImage(), out / "pca_plot.png");
  }
  // Last (the undo replaces the graph, whose nodes then read as not evaluated): real keys on the
  // shown window. Delete removes the selected node, Ctrl+Z brings it back,
  // Ctrl+Shift+Z redoes, Ctrl+Z again; Tab opens the node search, Esc closes it.
  {
    window.activateWindow();
    ASSERT_TRUE(QTest::qWaitForWindowActive(&window));
    window.select_node("ExportWeights");
    window.view()->setFocus();
    const auto present = [&] {
      return window.document()->graph().find("ExportWeights") != graph::kNoNode;
    };
    ASSERT_TRUE(present());
    QTest::keyClick(window.view(), Qt::Key_Delete);
    EXPECT_FALSE(present());
    QTest::keyClick(window.view(), Qt::Key_Z, Qt::ControlModifier);
    EXPECT_TRUE(present());
    QTest::keyClick(window.view(), Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
    EXPECT_FALSE(present());
    QTest::keyClick(window.view(), Qt::Key_Z, Qt::ControlModifier);
    EXPECT_TRUE(present());
    window.view()->setFocus();
    QTest::keyClick(window.view(), Qt::Key_Tab);
    EXPECT_TRUE(window.view()->node_search()->isVisible());
    QTest::keyClick(window.view()->node_search()->filter(), Qt::Key_Escape);
    EXPECT_FALSE(window.view()->node_search()->isVisible());
  }
}

// Diving into groups with real mouse and key events on the shown window (the supplemental
// preset, not evaluated): Ctrl+G groups two nodes, a double-click on the group shows its graph
// and the breadcrumb says where, Delete removes a node inside, Esc is back at the root, Ctrl+Z
// undoes the inner edit there; I dives in, U goes up; inside a nested group a click on the
// breadcrumb's Root jumps up two levels.
// The mocap preset opens and evaluates in the editor, and its Choose Retarget shows the kept
// retarget: the error chart of its report and the target it passes on. (On the sample, a mesh
// source without stable markers, both branches are the same retarget and the first is kept.)
TEST(EditorEndToEnd, EvaluatesTheMocapPresetAndShowsTheKeptRetarget) {
  TempFolder folder;
  const std::filesystem::path preset = prepare_case(folder.path(), "mocap_retarget.json");
  ASSERT_FALSE(::testing::Test::HasFailure());
  MainWindow window;
  show_and_evaluate(window, preset);
  ASSERT_FALSE(::testing::Test::HasFatalFailure());
  select_and_wait(window, "Choose");
  ErrorPlotWidget* errors = window.inspector()->error_plot();
  ASSERT_TRUE(errors->isVisible());
  EXPECT_EQ(errors->marker_final_series()->count(), kFrames);
  ViewportWidget* viewport = window.inspector()->viewport();
  ASSERT_GE(viewport->num_panes(), 1);
  window.inspector()->timeline()->set_frame(kFrames / 2);
  EXPECT_GT(viewport->drawn_positions(viewport->num_panes() - 1).rows(), 0);
}

TEST(EditorEndToEnd, DivesIntoGroupsWithTheMouseAndKeys) {
  MainWindow window;
  window.resize(1280, 960);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  ASSERT_TRUE(window.open_preset(FACEGRAPH_SOURCE_DIR "/samples/supplemental_retarget.json"));
  window.activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(&window));
  GraphView* view = window.view();
  GraphScene* scene = view->graph_scene();
  GraphDocument* doc = window.document();
  const auto header = [&](const QString& node) {
    window.select_node(node);  // scrolled into sight
    return view->mapFromScene(scene->node_item(node)->pos() + QPointF(60, 12));
  };
  const QString root = "Root";
  const QString sep = QString::fromUtf8(" \u203a ");

  scene->select_nodes({"Compare", "BaseSolve"});
  view->setFocus();
  QTest::keyClick(view, Qt::Key_G, Qt::ControlModifier);
  ASSERT_EQ(scene->selected_names().size(), 1);
  const QString group = scene->selected_names()[0];
  QTest::mouseDClick(view->viewport(), Qt::LeftButton, {}, header(group));
  ASSERT_EQ(doc->view_path(), QStringList{group});
  EXPECT_EQ(window.breadcrumb()->text(), root + sep + group);
  ASSERT_NE(scene->node_item(QString("BaseSolve")), nullptr);

  window.select_node("BaseSolve");
  view->setFocus();
  QTest::keyClick(view, Qt::Key_Delete);
  EXPECT_EQ(doc->view().find("BaseSolve"), graph::kNoNode);
  QTest::keyClick(view, Qt::Key_Escape);
  EXPECT_TRUE(doc->view_path().isEmpty());
  EXPECT_EQ(window.breadcrumb()->text(), root);
  EXPECT_EQ(doc->graph_at({group.toStdString()}).find("BaseSolve"), graph::kNoNode);
  QTest::keyClick(view, Qt::Key_Z, Qt::ControlModifier);
  EXPECT_NE(doc->graph_at({group.toStdString()}).find("BaseSolve"), graph::kNoNode);
  EXPECT_TRUE(doc->view_path().isEmpty());

  window.select_node(group);
  view->setFocus();
  QTest::keyClick(view, Qt::Key_I);
  ASSERT_EQ(doc->view_path(), QStringList{group});
  QTest::keyClick(view, Qt::Key_U);
  EXPECT_TRUE(doc->view_path().isEmpty());

  // A group in the group: two levels down, then Root on the breadcrumb.
  QTest::mouseDClick(view->viewport(), Qt::LeftButton, {}, header(group));
  ASSERT_EQ(doc->view_path(), QStringList{group});
  scene->select_nodes({"Compare"});
  view->setFocus();
  QTest::keyClick(view, Qt::Key_G, Qt::ControlModifier);
  const QString inner = scene->selected_names().value(0);
  ASSERT_FALSE(inner.isEmpty());
  QTest::mouseDClick(view->viewport(), Qt::LeftButton, {}, header(inner));
  ASSERT_EQ(doc->view_path(), (QStringList{group, inner}));
  EXPECT_EQ(window.breadcrumb()->text(), root + sep + group + sep + inner);
  EXPECT_NE(scene->node_item(QString("Compare")), nullptr);
  if (const char* dir = std::getenv("FACEGRAPH_SCREENSHOT_DIR")) {
    window.select_node("Compare");
    QTest::qWait(200);  // the attribute editor's new rows are shown by the event loop
    save_png(window.grab().toImage(), std::filesystem::path(dir) / "group.png");
  }
  QTest::mouseClick(window.breadcrumb()->segments().front(), Qt::LeftButton);
  EXPECT_TRUE(doc->view_path().isEmpty());
  EXPECT_EQ(scene->selected_names(), QStringList{group});
}

}  // namespace
}  // namespace fg::ui
