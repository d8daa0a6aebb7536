// The node editor scene and view: items mirror the model (also after undo), wires are dragged
// with the mouse between compatible ports (the others greyed), nodes move as one undo step,
// Tab searches and adds, Delete / B / Ctrl+D act on the selection, and state badges follow
// evaluation.
#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QClipboard>
#include <QContextMenuEvent>
#include <QDropEvent>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMimeData>
#include <QMouseEvent>
#include <QSignalSpy>
#include <QTest>
#include <QToolButton>
#include <QUndoStack>
#include <QUrl>
#include <QWheelEvent>

#include <filesystem>
#include <fstream>
#include <memory>

#include "graph/evaluator.hpp"
#include "nodes/face_nodes.hpp"
#include "test_nodes.hpp"
#include "tests/support/temp_folder.hpp"
#include "ui/breadcrumb_bar.hpp"
#include "ui/evaluation_worker.hpp"
#include "ui/graph_document.hpp"
#include "ui/graph_scene.hpp"
#include "ui/graph_view.hpp"
#include "ui/node_item.hpp"
#include "ui/node_search.hpp"
#include "ui/port_item.hpp"
#include "ui/wire_item.hpp"

namespace fg::ui {
namespace {

using ui::testing::test_registry;

class UiScene : public ::testing::Test {
 protected:
  UiScene() : scene(doc), view(&scene) {
    view.resize(1000, 700);
    view.show();
    EXPECT_TRUE(QTest::qWaitForWindowExposed(&view));
    EXPECT_TRUE(doc.add_node("Number", {0, 0}));
    EXPECT_TRUE(doc.add_node("Number", {0, 150}));
    EXPECT_TRUE(doc.add_node("Add", {300, 60}));
    EXPECT_TRUE(doc.add_node("Knobs", {300, 300}));
    EXPECT_TRUE(doc.connect_ports("Number1", "out", "Add1", "a"));
    view.centerOn(200, 150);
  }

  // The viewport position of a port's dot.
  QPoint at(PortItem* port) { return view.mapFromScene(port->centre()); }
  QPoint at(NodeItem* node, QPointF offset) { return view.mapFromScene(node->pos() + offset); }
  PortItem* port(const char* node, const char* name, bool input) {
    return scene.node_item(QString(node))->port(name, input);
  }
  // A drag with the left button held on the way (QTest's mouseMove does not hold buttons).
  void drag(QPoint from, QPoint to) {
    QTest::mousePress(view.viewport(), Qt::LeftButton, {}, from);
    for (int i = 1; i <= 4; ++i) move_held(from + (to - from) * i / 4);
    QTest::mouseRelease(view.viewport(), Qt::LeftButton, {}, to);
  }
  void move_held(QPoint pos) {
    QMouseEvent move(QEvent::MouseMove, pos, view.viewport()->mapToGlobal(pos), Qt::NoButton,
                     Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(view.viewport(), &move);
  }
  void expect_scene_matches_model() {
    const graph::Graph& g = doc.graph();
    ASSERT_EQ(scene.node_items().size(), g.nodes().size());
    ASSERT_EQ(scene.wire_items().size(), g.wires().size());
    for (const graph::Wire& w : g.wires()) {
      WireItem* wire = scene.wire_into(QString::fromStdString(g.name(w.to.node)),
                                       QString::fromStdString(w.to.port));
      ASSERT_NE(wire, nullptr);
      EXPECT_EQ(wire->from()->node()->id(), w.from.node);
      EXPECT_EQ(wire->from()->name(), w.from.port);
      EXPECT_EQ(wire->path().pointAtPercent(0), wire->from()->centre());
      EXPECT_EQ(wire->path().pointAtPercent(1), wire->to()->centre());
    }
    for (NodeItem* item : scene.node_items()) {
      EXPECT_EQ(item->name().toStdString(), g.name(item->id()));
      EXPECT_EQ(item->enabled(), g.enabled(item->id()));
      const auto xy = g.position(item->id());
      ASSERT_TRUE(xy);
      EXPECT_EQ(item->pos(), QPointF((*xy)[0], (*xy)[1]));
    }
  }

  GraphDocument doc{test_registry()};
  GraphScene scene;
  GraphView view;
};

TEST_F(UiScene, ItemsFollowTheModelThroughUndo) {
  expect_scene_matches_model();
  ASSERT_TRUE(doc.remove_nodes({"Number1", "Add1"}));
  expect_scene_matches_model();
  EXPECT_EQ(scene.node_items().size(), 2u);
  doc.undo_stack()->undo();
  expect_scene_matches_model();
  EXPECT_EQ(scene.wire_items().size(), 1u);
  ASSERT_TRUE(doc.group({"Number1", "Add1"}));
  expect_scene_matches_model();
  doc.undo_stack()->undo();
  expect_scene_matches_model();
  ASSERT_TRUE(doc.rename_node("Add1", "Sum"));
  ASSERT_TRUE(doc.set_enabled("Sum", false));
  expect_scene_matches_model();
  doc.undo_stack()->undo();
  doc.undo_stack()->undo();
  expect_scene_matches_model();
}

TEST_F(UiScene, DraggingFromAPortWiresAndGreysIncompatiblePorts) {
  PortItem* from = port("Number2", "out", false);
  PortItem* to = port("Add1", "b", true);
  QTest::mousePress(view.viewport(), Qt::LeftButton, {}, at(from));
  move_held(at(from) + QPoint(40, 10));
  ASSERT_EQ(scene.wire_drag_source(), from);
  EXPECT_FALSE(to->dimmed());
  EXPECT_FALSE(port("Add1", "a", true)->dimmed());       // occupied inputs may be replaced
  EXPECT_TRUE(port("Number1", "out", false)->dimmed());  // output to output
  EXPECT_FALSE(from->dimmed());
  move_held(at(to));
  QTest::mouseRelease(view.viewport(), Qt::LeftButton, {}, at(to));
  EXPECT_EQ(scene.wire_drag_source(), nullptr);
  EXPECT_FALSE(port("Number1", "out", false)->dimmed());
  ASSERT_NE(scene.wire_into("Add1", "b"), nullptr);
  EXPECT_EQ(doc.graph().source(doc.graph().plug("Add1.b")), doc.graph().plug("Number2.out"));
  // Dragging from an input to an output works too, and replaces the wire there.
  drag(at(port("Add1", "a", true)), at(port("Number2", "out", false)));
  EXPECT_EQ(doc.graph().source(doc.graph().plug("Add1.a")), doc.graph().plug("Number2.out"));
  doc.undo_stack()->undo();
  EXPECT_EQ(doc.graph().source(doc.graph().plug("Add1.a")), doc.graph().plug("Number1.out"));
  expect_scene_matches_model();
  // Dropping on empty canvas connects nothing.
  const std::size_t wires = doc.graph().wires().size();
  drag(at(port("Knobs1", "out", false)), at(port("Knobs1", "out", false)) + QPoint(150, 0));
  EXPECT_EQ(doc.graph().wires().size(), wires);
}

TEST_F(UiScene, MovingNodesWithTheMouseIsOneUndoStep) {
  NodeItem* add = scene.node_item(QString("Add1"));
  const QPointF start = add->pos();
  const int index = doc.undo_stack()->index();
  drag(at(add, {60, 10}), at(add, {60, 10}) + QPoint(120, 40));
  EXPECT_EQ(doc.undo_stack()->index(), index + 1);
  const auto xy = *doc.graph().position(add->id());
  EXPECT_NE(QPointF(xy[0], xy[1]), start);
  EXPECT_EQ(add->pos(), QPointF(xy[0], xy[1]));
  // The wire into it followed.
  EXPECT_EQ(scene.wire_into("Add1", "a")->path().pointAtPercent(1), add->port("a", true)->centre());
  doc.undo_stack()->undo();
  EXPECT_EQ(add->pos(), start);
}

TEST_F(UiScene, RubberBandSelectsAndKeysActOnTheSelection) {
  // A rubber band around the two numbers.
  const QPoint corner = view.mapFromScene(QPointF(-30, -30));
  const QPoint other = view.mapFromScene(QPointF(NodeItem::kWidth + 30, 250));
  drag(corner, other);
  EXPECT_EQ(scene.selected_names(), (QStringList{"Number1", "Number2"}));
  view.setFocus();
  QTest::keyClick(&view, Qt::Key_D, Qt::ControlModifier);  // duplicate
  EXPECT_EQ(scene.selected_names(), (QStringList{"Number3", "Number4"}));
  EXPECT_EQ(scene.node_items().size(), 6u);
  QTest::keyClick(&view, Qt::Key_Delete);
  EXPECT_EQ(scene.node_items().size(), 4u);
  scene.select_nodes({"Add1"});
  QTest::keyClick(&view, Qt::Key_B);
  EXPECT_FALSE(doc.graph().enabled(doc.graph().id("Add1")));
  EXPECT_FALSE(scene.node_item(QString("Add1"))->enabled());
  doc.undo_stack()->undo();  // Ctrl+Z is the main window's
  EXPECT_TRUE(scene.node_item(QString("Add1"))->enabled());
  expect_scene_matches_model();
  // A selected wire is disconnected by Delete.
  scene.clearSelection();
  scene.wire_into("Add1", "a")->setSelected(true);
  QTest::keyClick(&view, Qt::Key_Delete);
  EXPECT_FALSE(doc.graph().source(doc.graph().plug("Add1.a")));
  EXPECT_TRUE(scene.wire_items().empty());
}

TEST_F(UiScene, CopyPasteThroughTheClipboardAndGroupWithKeys) {
  scene.select_nodes({"Number1", "Add1"});
  view.setFocus();
  QTest::keyClick(&view, Qt::Key_C, Qt::ControlModifier);
  const QString copied = QApplication::clipboard()->text();
  EXPECT_NE(copied.indexOf("\"Number1.out\""), -1) << copied.toStdString();  // the wire between
  QCursor::setPos(view.viewport()->mapToGlobal(QPoint(600, 500)));
  QTest::keyClick(&view, Qt::Key_V, Qt::ControlModifier);
  EXPECT_EQ(scene.selected_names(), (QStringList{"Number3", "Add2"}));
  const graph::Graph& g = doc.graph();
  EXPECT_EQ(g.source(g.plug("Add2.a")), g.plug("Number3.out"));
  // The pasted top-left node lands under the cursor.
  const QPointF cursor = view.mapToScene(QPoint(600, 500));
  EXPECT_NEAR(scene.node_item(QString("Number3"))->pos().x(), cursor.x(), 1.0);
  expect_scene_matches_model();
  // Ctrl+G groups the pasted pair into one node; undo brings both back.
  QTest::keyClick(&view, Qt::Key_G, Qt::ControlModifier);
  EXPECT_EQ(scene.selected_names(), QStringList{"Group1"});
  EXPECT_EQ(scene.node_items().size(), 5u);
  expect_scene_matches_model();
  doc.undo_stack()->undo();  // Ctrl+Z is the main window's
  EXPECT_EQ(scene.node_items().size(), 6u);
  expect_scene_matches_model();
}

TEST_F(UiScene, TabSearchesAndAddsANodeAtTheCursor) {
  view.setFocus();
  QCursor::setPos(view.viewport()->mapToGlobal(QPoint(500, 400)));
  QTest::keyClick(&view, Qt::Key_Tab);
  NodeSearch* search = view.node_search();
  ASSERT_TRUE(search->isVisible());
  QTest::keyClicks(search->filter(), "slo");
  EXPECT_EQ(search->visible_types(), QStringList{"Slow"});
  QTest::keyClick(search->filter(), Qt::Key_Return);
  EXPECT_FALSE(search->isVisible());
  ASSERT_NE(doc.graph().find("Slow1"), graph::kNoNode);
  EXPECT_EQ(scene.selected_names(), QStringList{"Slow1"});
  doc.undo_stack()->undo();
  EXPECT_EQ(scene.node_items().size(), 4u);
}

TEST_F(UiScene, FramingAndZoom) {
  view.zoom(0.2);
  view.frame_all();
  const QRectF visible = view.mapToScene(view.viewport()->rect()).boundingRect();
  for (NodeItem* item : scene.node_items())
    EXPECT_TRUE(visible.contains(item->sceneBoundingRect())) << item->name().toStdString();
  scene.select_nodes({"Knobs1"});
  QTest::keyClick(&view, Qt::Key_F);
  EXPECT_LE(view.zoom_level(), 1.0 + 1e-9);
  EXPECT_TRUE(view.mapToScene(view.viewport()->rect())
                  .boundingRect()
                  .contains(scene.node_item(QString("Knobs1"))->sceneBoundingRect()));
}

// Opening a preset frames it where names can be read: a small graph whole, a wide one from its
// left (its loaders), also after the view is resized, until the user zooms.
TEST_F(UiScene, FramingForReadingKeepsNamesReadable) {
  const QRectF visible_before = [&] {
    view.frame_for_reading();
    return view.mapToScene(view.viewport()->rect()).boundingRect();
  }();
  for (NodeItem* item : scene.node_items())
    EXPECT_TRUE(visible_before.contains(item->sceneBoundingRect())) << item->name().toStdString();
  EXPECT_GE(view.zoom_level(), GraphView::kReadableZoom);

  for (int i = 0; i < 14; ++i) ASSERT_TRUE(doc.add_node("Number", {260.0 * (i + 2), 0}));
  view.frame_for_reading();
  EXPECT_GE(view.zoom_level(), GraphView::kReadableZoom - 1e-9);
  const auto leftmost_visible = [&] {
    return view.mapToScene(view.viewport()->rect())
        .boundingRect()
        .contains(scene.node_item(QString("Number1"))->sceneBoundingRect());
  };
  EXPECT_TRUE(leftmost_visible());
  view.resize(700, 500);
  QTest::qWait(10);
  EXPECT_GE(view.zoom_level(), GraphView::kReadableZoom - 1e-9);
  EXPECT_TRUE(leftmost_visible());
  // The user's own zoom is kept through later resizes.
  QWheelEvent wheel(QPointF(300, 200), view.viewport()->mapToGlobal(QPointF(300, 200)), {},
                    QPoint(0, -240), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(view.viewport(), &wheel);
  const double zoomed = view.zoom_level();
  EXPECT_LT(zoomed, GraphView::kReadableZoom);
  view.resize(900, 600);
  QTest::qWait(10);
  EXPECT_DOUBLE_EQ(view.zoom_level(), zoomed);
}

QStringList action_texts(const QMenu& menu) {
  QStringList texts;
  for (QAction* a : menu.actions())
    if (!a->isSeparator()) texts.push_back(a->text());
  return texts;
}

QAction* action(const QMenu& menu, const QString& text) {
  for (QAction* a : menu.actions())
    if (a->text().startsWith(text)) return a;
  return nullptr;
}

// Right-click menus offer what fits what is under the cursor, and each entry is an undoable
// document edit: a node (delete, bypass, ...), a wired input (disconnect), the canvas (add).
TEST_F(UiScene, ContextMenusActOnWhatIsUnderTheCursor) {
  // A real right-click event pops the node's menu up.
  NodeItem* add = scene.node_item(QString("Add1"));
  const QPoint on_add = at(add, QPointF(90, 10));
  QContextMenuEvent click(QContextMenuEvent::Mouse, on_add, view.viewport()->mapToGlobal(on_add));
  QApplication::sendEvent(view.viewport(), &click);
  auto* popup = qobject_cast<QMenu*>(QApplication::activePopupWidget());
  ASSERT_NE(popup, nullptr);
  EXPECT_TRUE(action_texts(*popup).contains("Delete"))
      << action_texts(*popup).join(", ").toStdString();
  popup->close();
  EXPECT_EQ(scene.selected_names(), QStringList{"Add1"});

  std::unique_ptr<QMenu> menu(view.context_menu(on_add));
  action(*menu, "Toggle Bypass")->trigger();
  EXPECT_FALSE(doc.graph().enabled(doc.graph().id("Add1")));
  doc.undo_stack()->undo();
  EXPECT_TRUE(doc.graph().enabled(doc.graph().id("Add1")));
  action(*menu, "Delete")->trigger();
  EXPECT_EQ(doc.graph().find("Add1"), graph::kNoNode);
  doc.undo_stack()->undo();
  ASSERT_NE(doc.graph().find("Add1"), graph::kNoNode);

  // The wired input port: disconnect it.
  menu.reset(view.context_menu(at(port("Add1", "a", true))));
  QAction* disconnect = action(*menu, "Disconnect Add1.a");
  ASSERT_NE(disconnect, nullptr) << action_texts(*menu).join(", ").toStdString();
  disconnect->trigger();
  EXPECT_FALSE(doc.graph().source(doc.graph().plug("Add1.a")));
  doc.undo_stack()->undo();
  EXPECT_TRUE(doc.graph().source(doc.graph().plug("Add1.a")));

  // The canvas: add a node through the search.
  menu.reset(view.context_menu(QPoint(5, 5)));
  ASSERT_NE(action(*menu, "Add Node"), nullptr) << action_texts(*menu).join(", ").toStdString();
  action(*menu, "Add Node")->trigger();
  EXPECT_TRUE(view.node_search()->isVisible());
  QTest::keyClick(view.node_search()->filter(), Qt::Key_Escape);
}

// --- diving into groups ---

// The viewport position of a node's header (its name), where a double-click lands.
QPoint header_of(GraphView& view, NodeItem* node) {
  return view.mapFromScene(node->pos() + QPointF(60, 12));
}

TEST_F(UiScene, DoubleClickDivesIntoAGroupAndEscGoesBackUp) {
  QString group;
  ASSERT_TRUE(doc.group({"Number1", "Add1"}, &group));
  QTest::mouseDClick(view.viewport(), Qt::LeftButton, {}, header_of(view, scene.node_item(group)));
  ASSERT_EQ(doc.view_path(), QStringList{group});
  EXPECT_NE(scene.node_item(QString("Number1")), nullptr);  // the inner graph is shown
  EXPECT_EQ(scene.node_item(QString("Knobs1")), nullptr);
  EXPECT_EQ(scene.node_items().size(), doc.view().nodes().size());

  // An edit inside with the mouse: Number1 dragged. One undo step, made at the group's level.
  NodeItem* number = scene.node_item(QString("Number1"));
  const QPointF was = number->pos();
  view.setFocus();
  drag(header_of(view, number), header_of(view, number) + QPoint(80, 40));
  const graph::Graph& inside = doc.view();
  ASSERT_NE(inside.position(inside.id("Number1")), (std::array{was.x(), was.y()}));
  // And a parameter: the group is dirtied and recomputes with it.
  ASSERT_TRUE(doc.set_param("Number1", "value", 5.0));
  const graph::NodeId g = doc.graph().id(group.toStdString());
  EXPECT_EQ(doc.graph().state(g), graph::NodeState::Dirty);

  QTest::keyClick(&view, Qt::Key_Escape);
  EXPECT_TRUE(doc.view_path().isEmpty());
  EXPECT_EQ(scene.selected_names(), QStringList{group});  // the group just left
  expect_scene_matches_model();
  const auto inner_value = [&] {
    const graph::Graph& in = doc.graph_at({group.toStdString()});
    return in.param(in.id("Number1"), "value");
  };
  EXPECT_EQ(inner_value(), graph::ParamValue(5.0));
  doc.undo_stack()->undo();  // the inner edit, undone from the root
  EXPECT_EQ(inner_value(), graph::ParamValue(1.0));
  EXPECT_TRUE(doc.view_path().isEmpty());
  doc.undo_stack()->undo();  // the move inside
  const graph::Graph& in = doc.graph_at({group.toStdString()});
  EXPECT_EQ(in.position(in.id("Number1")), (std::array{was.x(), was.y()}));

  // The menu's Dive In, and U back up.
  std::unique_ptr<QMenu> menu(view.context_menu(header_of(view, scene.node_item(group))));
  ASSERT_NE(action(*menu, "Dive In"), nullptr) << action_texts(*menu).join(", ").toStdString();
  action(*menu, "Dive In")->trigger();
  EXPECT_EQ(doc.view_path(), QStringList{group});
  menu.reset(view.context_menu(QPoint(5, 5)));
  EXPECT_NE(action(*menu, "Up One Level"), nullptr);
  QTest::keyClick(&view, Qt::Key_U);
  EXPECT_TRUE(doc.view_path().isEmpty());
  expect_scene_matches_model();
}

TEST_F(UiScene, EditsInsideAGroupAddConnectDeleteAndChangeItsPorts) {
  QString group;
  ASSERT_TRUE(doc.group({"Add1"}, &group));
  ASSERT_TRUE(doc.dive(group));
  const std::size_t inner_nodes = doc.view().nodes().size();
  QString added;
  ASSERT_TRUE(doc.add_node("Number", {0, 300}, &added));
  EXPECT_NE(scene.node_item(added), nullptr);
  ASSERT_TRUE(doc.connect_ports(added, "out", "Add1", "b"));
  EXPECT_NE(scene.wire_into("Add1", "b"), nullptr);
  // A new Output inside is a new output of the group.
  QString output;
  ASSERT_TRUE(doc.add_node("Output", {400, 0}, &output));
  ASSERT_TRUE(doc.connect_ports("Add1", "sum", output, "value"));
  scene.select_nodes({added});
  QTest::keyClick(&view, Qt::Key_Delete);
  EXPECT_EQ(scene.node_item(added), nullptr);
  EXPECT_EQ(doc.view().nodes().size(), inner_nodes + 1);
  ASSERT_TRUE(doc.go_up());
  const auto group_node = doc.graph().node(doc.graph().id(group.toStdString()));
  bool has_output = false;
  for (const graph::PortSpec& p : group_node->outputs())
    has_output |= p.name == output.toStdString();
  EXPECT_TRUE(has_output);
  EXPECT_EQ(scene.node_item(group)->outputs().size(), group_node->outputs().size());
  ASSERT_EQ(group_node->inputs().size(), 1u);
  EXPECT_EQ(doc.graph().source({doc.graph().id(group.toStdString()), group_node->inputs()[0].name}),
            doc.graph().plug("Number1.out"));  // the wire into the group stays
  for (int i = 0; i < 5; ++i) doc.undo_stack()->undo();
  EXPECT_EQ(doc.graph_at({group.toStdString()}).nodes().size(), inner_nodes);
  expect_scene_matches_model();
}

TEST_F(UiScene, BreadcrumbShowsTheLevelAndItsSegmentsGoUp) {
  BreadcrumbBar bar(doc);
  bar.show();
  QString inner, outer;
  ASSERT_TRUE(doc.group({"Number1", "Add1"}, &inner));
  ASSERT_TRUE(doc.group({inner, "Knobs1"}, &outer));
  EXPECT_EQ(bar.text(), "Root");
  ASSERT_TRUE(doc.dive(outer));
  ASSERT_TRUE(doc.dive(inner));
  EXPECT_EQ(bar.text(),
            QString::fromUtf8("Root \u203a ") + outer + QString::fromUtf8(" \u203a ") + inner);
  EXPECT_FALSE(bar.read_only_badge()->isVisible());
  ASSERT_EQ(bar.segments().size(), 3u);
  for (QToolButton* segment : bar.segments()) EXPECT_TRUE(segment->isVisible());
  ASSERT_TRUE(doc.set_param("Number1", "value", 7.0));  // two levels down
  QTest::mouseClick(bar.segments()[1], Qt::LeftButton);
  EXPECT_EQ(doc.view_path(), QStringList{outer});
  QTest::mouseClick(bar.segments()[0], Qt::LeftButton);
  EXPECT_TRUE(doc.view_path().isEmpty());
  EXPECT_EQ(bar.text(), "Root");
  const graph::Graph& deep = doc.graph_at({outer.toStdString(), inner.toStdString()});
  EXPECT_EQ(deep.param(deep.id("Number1"), "value"), graph::ParamValue(7.0));
  doc.undo_stack()->undo();
  const graph::Graph& undone = doc.graph_at({outer.toStdString(), inner.toStdString()});
  EXPECT_EQ(undone.param(undone.id("Number1"), "value"), graph::ParamValue(1.0));
}

TEST_F(UiScene, InsideAReferenceEditsAreRefusedAndTheBadgeSaysWhy) {
  fg::testing::TempFolder dir;
  std::ofstream(dir / "linked.json") << R"({"format_version": 1, "nodes": [
      {"name": "N", "type": "Number", "type_version": 1, "params": {"value": 2.0}},
      {"name": "result", "type": "Output", "type_version": 1, "params": {}}],
      "wires": [{"from": "N.out", "to": "result.value"}]})";
  BreadcrumbBar bar(doc);
  bar.show();
  QString ref;
  ASSERT_TRUE(
      doc.add_reference(QString::fromStdString((dir / "linked.json").string()), {600, 0}, &ref));
  const int steps = doc.undo_stack()->count();
  QTest::mouseDClick(view.viewport(), Qt::LeftButton, {}, header_of(view, scene.node_item(ref)));
  ASSERT_EQ(doc.view_path(), QStringList{ref});
  EXPECT_TRUE(bar.read_only_badge()->isVisible());
  EXPECT_TRUE(bar.read_only_badge()->toolTip().contains("is a Reference to"));
  QSignalSpy failed(&doc, &GraphDocument::edit_failed);
  EXPECT_FALSE(doc.set_param("N", "value", 3.0));
  ASSERT_EQ(failed.count(), 1);
  EXPECT_TRUE(failed[0][0].toString().contains("'" + ref + "' is a Reference to"));
  NodeItem* n = scene.node_item(QString("N"));
  const QPointF was = n->pos();
  drag(header_of(view, n), header_of(view, n) + QPoint(60, 60));
  EXPECT_EQ(scene.node_item(QString("N"))->pos(), was);  // refused: back where it was
  EXPECT_EQ(doc.undo_stack()->count(), steps);
  EXPECT_EQ(doc.view().param(doc.view().id("N"), "value"), graph::ParamValue(2.0));
}

// Nodes with a file parameter: Choose File... sets it through a dialog (here a stand-in), as an
// undo step; Reveal File opens the folder it is in (here the URL is caught).
TEST_F(UiScene, ChooseAndRevealFileFromANodesMenu) {
  fg::testing::TempFolder dir;
  std::filesystem::create_directories(dir / "meshes");
  const QString mesh = QString::fromStdString((dir / "meshes" / "face.obj").string());
  std::ofstream(mesh.toStdString()) << "\n";
  QStringList asked;
  view.set_path_chooser([&](const graph::ParamSpec& spec, const QString&, bool folder) {
    asked.push_back(QString::fromStdString(spec.name) + (folder ? " folder" : ""));
    return mesh;
  });
  std::vector<QUrl> opened;
  view.set_url_opener([&](const QUrl& url) {
    opened.push_back(url);
    return true;
  });
  const QPoint on_knobs = header_of(view, scene.node_item(QString("Knobs1")));
  std::unique_ptr<QMenu> menu(view.context_menu(on_knobs));
  ASSERT_NE(action(*menu, "Choose File..."), nullptr)
      << action_texts(*menu).join(", ").toStdString();
  action(*menu, "Choose File...")->trigger();
  EXPECT_EQ(asked, QStringList{"file"});
  const graph::NodeId knobs = doc.graph().id("Knobs1");
  EXPECT_EQ(doc.graph().param(knobs, "file"), graph::ParamValue(mesh.toStdString()));
  menu.reset(view.context_menu(on_knobs));
  action(*menu, "Reveal File")->trigger();
  ASSERT_EQ(opened.size(), 1u);
  EXPECT_EQ(opened[0], QUrl::fromLocalFile(QString::fromStdString((dir / "meshes").string())));
  doc.undo_stack()->undo();
  EXPECT_EQ(doc.graph().param(knobs, "file"), graph::ParamValue(std::string("in.obj")));

  // An output: its relative path lies under the document's output folder.
  QString writer;
  ASSERT_TRUE(doc.add_node("Write", {600, 300}, &writer));
  ASSERT_TRUE(doc.set_output_folder(QString::fromStdString((dir / "renders").string())));
  menu.reset(view.context_menu(header_of(view, scene.node_item(writer))));
  QAction* reveal = action(*menu, "Reveal File");
  ASSERT_NE(reveal, nullptr);
  EXPECT_EQ(reveal->toolTip(), QString::fromStdString((dir / "renders" / "number.txt").string()));
  reveal->trigger();
  ASSERT_EQ(opened.size(), 2u);
  EXPECT_EQ(opened[1], QUrl::fromLocalFile(QString::fromStdString((dir / "renders").string())));
  // A file chosen inside the output folder is stored relative to it (the outputs can move).
  view.set_path_chooser([&](const graph::ParamSpec&, const QString&, bool) {
    return QString::fromStdString((dir / "renders" / "shots" / "n.txt").string());
  });
  action(*menu, "Choose File...")->trigger();
  EXPECT_EQ(doc.graph().param(doc.graph().id(writer.toStdString()), "path"),
            graph::ParamValue(std::string("shots/n.txt")));
  // Nodes without one have neither.
  menu.reset(view.context_menu(header_of(view, scene.node_item(QString("Add1")))));
  EXPECT_EQ(action(*menu, "Choose File"), nullptr);
  EXPECT_EQ(action(*menu, "Reveal File"), nullptr);
}

// Files dropped on the canvas become the Load node that reads them, path set, as one undo
// step; a preset is handed on to be opened.
TEST(UiSceneDrops, DroppedFilesMakeTheRightLoadNodes) {
  fg::testing::TempFolder dir;
  std::filesystem::create_directories(dir / "rig" / "shapes");
  std::filesystem::create_directories(dir / "frames");
  for (const auto& f :
       {dir / "face.obj", dir / "rig" / "neutral.obj", dir / "frames" / "frame_0001.obj",
        dir / "capture.trc", dir / "markers.json", dir / "shot.json"})
    std::ofstream(f) << "\n";
  GraphDocument doc(nodes::face_registry());
  GraphScene scene(doc);
  GraphView view(&scene);
  view.resize(800, 600);
  view.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&view));
  QSignalSpy presets(&view, &GraphView::preset_dropped);
  QMimeData mime;
  QList<QUrl> urls;
  for (const char* name : {"face.obj", "rig", "frames", "capture.trc", "markers.json", "shot.json"})
    urls.push_back(QUrl::fromLocalFile(QString::fromStdString((dir / name).string())));
  mime.setUrls(urls);
  const QPoint where(200, 150);
  QDragEnterEvent enter(where, Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(view.viewport(), &enter);
  EXPECT_TRUE(enter.isAccepted());
  QDropEvent drop(where, Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(view.viewport(), &drop);
  const graph::Graph& g = doc.graph();
  ASSERT_EQ(g.nodes().size(), 5u);
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"Load Mesh", "face.obj"},
      {"Load Rig", "rig"},
      {"Load Animation", "frames"},
      {"Load Animation", "capture.trc"},
      {"Load Markers", "markers.json"}};
  for (size_t i = 0; i < expected.size(); ++i) {
    const graph::NodeId id = g.nodes()[i];
    EXPECT_EQ(g.type(id), expected[i].first);
    const std::string param = expected[i].first == "Load Markers" ? "markers" : "path";
    EXPECT_EQ(std::get<std::string>(g.param(id, param)), (dir / expected[i].second).string());
  }
  EXPECT_EQ(scene.selected_names().size(), 5);
  ASSERT_EQ(presets.count(), 1);
  EXPECT_EQ(presets[0][0].toString(), QString::fromStdString((dir / "shot.json").string()));
  doc.undo_stack()->undo();  // one step
  EXPECT_TRUE(doc.graph().nodes().empty());

  // With Shift held, a preset comes in as a Reference node named after it.
  std::ofstream(dir / "sub.json") << R"({"format_version": 1, "nodes": [], "wires": []})";
  QMimeData preset_mime;
  preset_mime.setUrls({QUrl::fromLocalFile(QString::fromStdString((dir / "sub.json").string()))});
  QDragEnterEvent enter_preset(where, Qt::CopyAction, &preset_mime, Qt::LeftButton,
                               Qt::ShiftModifier);
  QApplication::sendEvent(view.viewport(), &enter_preset);
  QDropEvent shifted(where, Qt::CopyAction, &preset_mime, Qt::LeftButton, Qt::ShiftModifier);
  QSignalSpy failed(&doc, &GraphDocument::edit_failed);
  QApplication::sendEvent(view.viewport(), &shifted);
  ASSERT_EQ(doc.graph().nodes().size(), 1u) << failed.value(0).value(0).toString().toStdString();
  EXPECT_EQ(doc.graph().type(doc.graph().nodes()[0]), "Reference");
  EXPECT_EQ(doc.graph().name(doc.graph().nodes()[0]), "sub");
  EXPECT_EQ(presets.count(), 1);  // not opened
  doc.undo_stack()->undo();
  EXPECT_TRUE(doc.graph().nodes().empty());
}

TEST_F(UiScene, BadgesFollowEvaluation) {
  const auto add = scene.node_item(QString("Add1"));
  EXPECT_EQ(add->state(), graph::NodeState::Dirty);
  bool done = false;
  doc.worker().submit(doc.shared_graph(), {doc.graph().plug("Add1.sum")},
                      [&](const std::vector<graph::EvalResult>&) { done = true; });
  ASSERT_TRUE(QTest::qWaitFor([&] { return done; }, 10000));
  EXPECT_EQ(add->state(), graph::NodeState::Clean);
  EXPECT_EQ(scene.node_item(QString("Number1"))->state(), graph::NodeState::Clean);
  // An unwired required input fails: red badge, the message in the tooltip.
  ASSERT_TRUE(doc.disconnect_port("Add1", "a"));
  EXPECT_EQ(add->state(), graph::NodeState::Dirty);
  done = false;
  doc.worker().submit(doc.shared_graph(), {doc.graph().plug("Add1.sum")},
                      [&](const std::vector<graph::EvalResult>&) { done = true; });
  ASSERT_TRUE(QTest::qWaitFor([&] { return done; }, 10000));
  EXPECT_EQ(add->state(), graph::NodeState::Failed);
  EXPECT_NE(add->toolTip().indexOf("Add1.a"), -1) << add->toolTip().toStdString();
}

}  // namespace
}  // namespace fg::ui
