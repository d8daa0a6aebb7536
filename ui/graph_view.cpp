#include "ui/graph_view.hpp"

#include <QAction>
#include <QApplication>
#include <QClipboard>
#include <QContextMenuEvent>
#include <QDesktopServices>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileInfo>
#include <QKeyEvent>
#include <QMenu>
#include <QMimeData>
#include <QResizeEvent>
#include <QScrollBar>
#include <QUndoStack>
#include <QUrl>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "graph/builtin_nodes.hpp"
#include "ui/file_drop.hpp"
#include "ui/graph_document.hpp"
#include "ui/graph_scene.hpp"
#include "ui/node_item.hpp"
#include "ui/node_search.hpp"
#include "ui/port_item.hpp"
#include "ui/wire_item.hpp"

namespace fg::ui {
namespace {
constexpr double kMinZoom = 0.1, kMaxZoom = 3.0, kGrid = 20.0;
}

GraphView::GraphView(GraphScene* scene, QWidget* parent)
    : QGraphicsView(scene, parent),
      scene_(scene),
      search_(new NodeSearch(scene->document().registry(), this)) {
  setRenderHints(QPainter::Antialiasing | QPainter::TextAntialiasing);
  setDragMode(QGraphicsView::RubberBandDrag);
  setTransformationAnchor(QGraphicsView::AnchorUnderMouse);
  setViewportUpdateMode(QGraphicsView::BoundingRectViewportUpdate);
  setSceneRect(-20000, -20000, 40000, 40000);
  setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  setFocusPolicy(Qt::StrongFocus);
  setAcceptDrops(true);

  delete_ = make_action("Delete", QKeySequence::Delete);
  delete_->setShortcuts({QKeySequence::Delete, QKeySequence(Qt::Key_Backspace)});
  duplicate_ = make_action("Duplicate", QKeySequence(Qt::CTRL | Qt::Key_D));
  copy_ = make_action("Copy", QKeySequence::Copy);
  paste_ = make_action("Paste", QKeySequence::Paste);
  bypass_ = make_action("Toggle Bypass", QKeySequence(Qt::Key_B));
  group_ = make_action("Group Selection", QKeySequence(Qt::CTRL | Qt::Key_G));
  frame_selected_ = make_action("Frame Selected", QKeySequence(Qt::Key_F));
  frame_all_ = make_action("Frame All", QKeySequence(Qt::Key_A));
  dive_ = make_action("Dive In", QKeySequence(Qt::Key_I));
  up_ = make_action("Up One Level", QKeySequence(Qt::Key_U));  // and Esc, see event()
  choose_path_ = choose_path_with_dialog;
  open_url_ = [](const QUrl& url) { return QDesktopServices::openUrl(url); };
  connect(delete_, &QAction::triggered, scene_, &GraphScene::delete_selection);
  connect(duplicate_, &QAction::triggered, scene_, &GraphScene::duplicate_selection);
  connect(copy_, &QAction::triggered, scene_, &GraphScene::copy_selection);
  connect(paste_, &QAction::triggered, this,
          [this] { scene_->paste(QApplication::clipboard()->text(), cursor_scene_pos()); });
  connect(bypass_, &QAction::triggered, scene_, &GraphScene::toggle_bypass);
  connect(group_, &QAction::triggered, scene_, &GraphScene::group_selection);
  connect(frame_selected_, &QAction::triggered, this, &GraphView::frame_selected);
  connect(frame_all_, &QAction::triggered, this, &GraphView::frame_all);
  connect(dive_, &QAction::triggered, this, &GraphView::dive_into_selection);
  connect(up_, &QAction::triggered, this, [this] { scene_->document().go_up(); });
  connect(&scene_->document(), &GraphDocument::view_changed, this, &GraphView::level_changed);
  connect(search_, &NodeSearch::type_chosen, this, [this](const QString& type) {
    QString created;
    if (scene_->document().add_node(type, search_at_, &created)) scene_->select_nodes({created});
    setFocus();
  });
}

QAction* GraphView::make_action(const QString& text, const QKeySequence& key) {
  auto* action = new QAction(text, this);
  action->setShortcut(key);
  // Single-key shortcuts (F, A, B) must not fire while typing in the attribute editor.
  action->setShortcutContext(Qt::WidgetWithChildrenShortcut);
  addAction(action);
  return action;
}

QPointF GraphView::cursor_scene_pos() const {
  const QPoint local = mapFromGlobal(QCursor::pos());
  return mapToScene(rect().contains(local) ? local : viewport()->rect().center());
}

void GraphView::frame(const QRectF& rect, double min_zoom) {
  if (rect.isEmpty()) return;
  constexpr double kMargin = 40;
  fitInView(rect.adjusted(-kMargin, -kMargin, kMargin, kMargin), Qt::KeepAspectRatio);
  const double level = zoom_level();
  if (level > 1.0) zoom(1.0 / level);  // framing one small node should not blow it up
  if (level < min_zoom) zoom(min_zoom / level);
  // Centred (zoom() anchors under the mouse); what does not fit shows from its top-left corner.
  const QRectF visible = mapToScene(viewport()->rect()).boundingRect();
  QPointF centre = rect.center();
  if (rect.width() + 2 * kMargin > visible.width())
    centre.setX(rect.left() - kMargin + visible.width() / 2);
  if (rect.height() + 2 * kMargin > visible.height())
    centre.setY(rect.top() - kMargin + visible.height() / 2);
  centerOn(centre);
}

QRectF GraphView::nodes_rect() const {
  QRectF box;
  for (NodeItem* item : scene_->node_items()) box |= item->sceneBoundingRect();
  return box;
}

void GraphView::frame_for_reading() {
  reframe_on_resize_ = true;
  frame(nodes_rect(), kReadableZoom);
}

void GraphView::resizeEvent(QResizeEvent* event) {
  QGraphicsView::resizeEvent(event);
  if (reframe_on_resize_) frame(nodes_rect(), kReadableZoom);
}

void GraphView::frame_selected() {
  reframe_on_resize_ = false;
  QRectF box;
  for (NodeItem* item : scene_->node_items())
    if (item->isSelected()) box |= item->sceneBoundingRect();
  if (box.isEmpty())
    frame_all();
  else
    frame(box);
}

void GraphView::frame_all() {
  reframe_on_resize_ = false;
  frame(nodes_rect());
}

double GraphView::zoom_level() const {
  return transform().m11();
}

void GraphView::zoom(double factor) {
  const double level = zoom_level();
  factor = std::clamp(level * factor, kMinZoom, kMaxZoom) / level;
  scale(factor, factor);
}

void GraphView::open_node_search(QPoint view_pos) {
  search_at_ = mapToScene(view_pos);
  search_->popup(mapToGlobal(view_pos));
}

bool GraphView::event(QEvent* event) {
  // Inside a group Esc goes up a level: taken before the window's shortcuts (Evaluate > Cancel,
  // still in its menu and beside the progress bar).
  const bool key = event->type() == QEvent::KeyPress || event->type() == QEvent::ShortcutOverride;
  if (key && static_cast<QKeyEvent*>(event)->key() == Qt::Key_Escape &&
      static_cast<QKeyEvent*>(event)->modifiers() == Qt::NoModifier &&
      !scene_->document().view_path().isEmpty()) {
    event->accept();
    if (event->type() == QEvent::KeyPress) scene_->document().go_up();
    return true;
  }
  if (event->type() == QEvent::KeyPress && static_cast<QKeyEvent*>(event)->key() == Qt::Key_Tab) {
    const QPoint local = mapFromGlobal(QCursor::pos());
    open_node_search(rect().contains(local) ? local : viewport()->rect().center());
    return true;
  }
  return QGraphicsView::event(event);
}

void GraphView::wheelEvent(QWheelEvent* event) {
  reframe_on_resize_ = false;
  zoom(std::pow(1.0015, event->angleDelta().y()));
  event->accept();
}

void GraphView::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::MiddleButton ||
      (event->button() == Qt::LeftButton && event->modifiers() & Qt::AltModifier)) {
    panning_ = true;
    reframe_on_resize_ = false;
    pan_from_ = event->pos();
    setCursor(Qt::ClosedHandCursor);
    event->accept();
    return;
  }
  QGraphicsView::mousePressEvent(event);
}

void GraphView::mouseMoveEvent(QMouseEvent* event) {
  if (panning_) {
    const QPoint delta = event->pos() - pan_from_;
    pan_from_ = event->pos();
    horizontalScrollBar()->setValue(horizontalScrollBar()->value() - delta.x());
    verticalScrollBar()->setValue(verticalScrollBar()->value() - delta.y());
    event->accept();
    return;
  }
  QGraphicsView::mouseMoveEvent(event);
}

void GraphView::mouseReleaseEvent(QMouseEvent* event) {
  if (panning_) {
    panning_ = false;
    unsetCursor();
    event->accept();
    return;
  }
  QGraphicsView::mouseReleaseEvent(event);
}

void GraphView::mouseDoubleClickEvent(QMouseEvent* event) {
  QGraphicsItem* item = itemAt(event->pos());
  while (item && item->type() != NodeItem::Type) item = item->parentItem();
  if (item && event->button() == Qt::LeftButton) {
    scene_->select_nodes({static_cast<NodeItem*>(item)->name()});
    if (dive_into_selection()) {
      event->accept();
      return;
    }
  }
  QGraphicsView::mouseDoubleClickEvent(event);
}

bool GraphView::dive_into_selection() {
  const QStringList names = scene_->selected_names();
  if (names.size() != 1) return false;
  const graph::Graph& g = scene_->document().view();
  if (!dynamic_cast<const graph::GroupNode*>(g.node(g.id(names[0].toStdString())).get()))
    return false;
  return scene_->document().dive(names[0]);
}

void GraphView::level_changed() {
  const QStringList path = scene_->document().view_path();
  if (path == shown_path_) return;
  const auto depth = static_cast<std::size_t>(path.size());
  const bool deeper = path.size() > shown_path_.size() &&
                      path.mid(0, static_cast<int>(shown_path_.size())) == shown_path_;
  if (deeper) {
    for (std::size_t d = level_views_.size(); d < depth; ++d)
      level_views_.emplace_back(transform(), mapToScene(viewport()->rect().center()));
    frame_for_reading();
  } else if (depth < level_views_.size()) {
    // Back up: the view as it was there, with the group just left selected.
    reframe_on_resize_ = false;
    setTransform(level_views_[depth].first);
    centerOn(level_views_[depth].second);
    level_views_.resize(depth);
    scene_->select_nodes({shown_path_[static_cast<int>(depth)]});
  } else {
    level_views_.resize(depth);
    frame_for_reading();
  }
  shown_path_ = path;
}

void GraphView::add_file_actions(QMenu* menu, const QString& node) {
  GraphDocument& document = scene_->document();
  const graph::Graph& g = document.view();
  const graph::NodeId id = g.id(node.toStdString());
  const std::vector<graph::ParamSpec> params = file_params(*g.node(id));
  if (params.empty()) return;
  menu->addSeparator();
  for (const graph::ParamSpec& spec : params) {
    const QString param = QString::fromStdString(spec.name);
    const QString what = params.size() == 1 ? QString("File") : "File (" + param + ")";
    const QString path = resolved_path(document, g, id, spec);
    const auto choose = [this, &document, node, param, spec, path](bool folder) {
      const QString chosen = choose_path_(spec, path, folder);
      if (chosen.isEmpty()) return;
      const QString stored = stored_path(document, document.view(), spec, chosen);
      document.set_param(node, param, stored.toStdString());
    };
    menu->addAction("Choose " + what + "...", this, [choose] { choose(false); });
    if (allows_folder(spec))
      menu->addAction("Choose Folder (" + param + ")...", this, [choose] { choose(true); });
    QAction* reveal = menu->addAction("Reveal " + what, this, [this, path] {
      if (!open_url_(reveal_url(path)))
        emit scene_->document().edit_failed("cannot open the folder of '" + path + "'");
    });
    reveal->setEnabled(!path.isEmpty());
    reveal->setToolTip(path);
  }
}

void GraphView::drawBackground(QPainter* painter, const QRectF& rect) {
  QGraphicsView::drawBackground(painter, rect);
  if (zoom_level() < 0.35) return;  // a grid too fine to see only costs time
  painter->setPen(QPen(QColor(52, 52, 52), 0));
  const double left = std::floor(rect.left() / kGrid) * kGrid;
  const double top = std::floor(rect.top() / kGrid) * kGrid;
  QVector<QLineF> lines;
  for (double x = left; x < rect.right(); x += kGrid)
    lines.append(QLineF(x, rect.top(), x, rect.bottom()));
  for (double y = top; y < rect.bottom(); y += kGrid)
    lines.append(QLineF(rect.left(), y, rect.right(), y));
  painter->drawLines(lines);
}

QMenu* GraphView::context_menu(QPoint view_pos) {
  auto* menu = new QMenu(this);
  const QPointF at = mapToScene(view_pos);
  GraphDocument& document = scene_->document();
  QGraphicsItem* item = itemAt(view_pos);
  // A port's dot, a wire, or anything of a node box (its ports are children).
  if (item && item->type() == PortItem::Type) {
    auto* port = static_cast<PortItem*>(item);
    const QString node = port->node()->name(), name = QString::fromStdString(port->name());
    if (port->is_input() && scene_->wire_into(node, name))
      menu->addAction("Disconnect " + node + "." + name, this,
                      [&document, node, name] { document.disconnect_port(node, name); });
    item = port->node();
  }
  if (item && item->type() == WireItem::Type) {
    auto* wire = static_cast<WireItem*>(item);
    const QString node = wire->to()->node()->name();
    const QString input = QString::fromStdString(wire->to()->name());
    menu->addAction("Disconnect", this,
                    [&document, node, input] { document.disconnect_port(node, input); });
    return menu;
  }
  while (item && item->type() != NodeItem::Type) item = item->parentItem();
  if (item) {
    auto* node = static_cast<NodeItem*>(item);
    if (!node->isSelected()) scene_->select_nodes({node->name()});
    const graph::Graph& g = document.view();
    if (dynamic_cast<const graph::GroupNode*>(g.node(node->id()).get())) {
      menu->addAction(dive_);
      menu->addSeparator();
    }
    for (QAction* a : {delete_, bypass_, duplicate_, copy_}) menu->addAction(a);
    if (scene_->selected_names().size() > 1) menu->addAction(group_);
    add_file_actions(menu, node->name());
    menu->addSeparator();
    menu->addAction(frame_selected_);
    return menu;
  }
  menu->addAction("Add Node...", this, [this, view_pos] { open_node_search(view_pos); });
  menu->addAction("Paste", this,
                  [this, at] { scene_->paste(QApplication::clipboard()->text(), at); });
  menu->addSeparator();
  menu->addAction(frame_all_);
  if (!document.view_path().isEmpty()) menu->addAction(up_);
  return menu;
}

void GraphView::contextMenuEvent(QContextMenuEvent* event) {
  QMenu* menu = context_menu(event->pos());
  menu->setAttribute(Qt::WA_DeleteOnClose);
  menu->popup(event->globalPos());
  event->accept();
}

int GraphView::drop_files(const QStringList& paths, QPoint view_pos, bool presets_as_references) {
  GraphDocument& document = scene_->document();
  QPointF at = mapToScene(view_pos);
  QStringList made, presets;
  std::vector<std::pair<QString, FileDrop>> loads;
  for (const QString& path : paths) {
    const FileDrop drop = file_drop_for(path);
    if (drop.kind == FileDrop::Preset && !presets_as_references) presets.push_back(path);
    if (drop.kind == FileDrop::LoadNode || (drop.kind == FileDrop::Preset && presets_as_references))
      loads.emplace_back(path, drop);
  }
  if (!loads.empty()) {
    document.undo_stack()->beginMacro(
        loads.size() == 1 ? "Drop " + QFileInfo(loads[0].first).fileName() : QString("Drop files"));
    for (const auto& [path, drop] : loads) {
      QString name;
      if (drop.kind == FileDrop::Preset) {
        if (!document.add_reference(path, at, &name)) continue;
      } else {
        if (!document.add_node(drop.node_type, at, &name)) continue;
        document.set_param(name, drop.param, path.toStdString());
      }
      made.push_back(name);
      at += QPointF(0, 120);  // a column of loaders
    }
    document.undo_stack()->endMacro();
  }
  if (!made.isEmpty()) scene_->select_nodes(made);
  for (const QString& path : presets) emit preset_dropped(path);
  return static_cast<int>(made.size());
}

namespace {
QStringList local_files(const QMimeData* mime) {
  QStringList paths;
  if (mime)
    for (const QUrl& url : mime->urls())
      if (url.isLocalFile()) paths.push_back(url.toLocalFile());
  return paths;
}
}  // namespace

void GraphView::dragEnterEvent(QDragEnterEvent* event) {
  if (local_files(event->mimeData()).isEmpty()) return QGraphicsView::dragEnterEvent(event);
  event->acceptProposedAction();
}

void GraphView::dragMoveEvent(QDragMoveEvent* event) {
  if (local_files(event->mimeData()).isEmpty()) return QGraphicsView::dragMoveEvent(event);
  event->acceptProposedAction();
}

void GraphView::dropEvent(QDropEvent* event) {
  const QStringList paths = local_files(event->mimeData());
  if (paths.isEmpty()) return QGraphicsView::dropEvent(event);
  drop_files(paths, event->position().toPoint(),
             event->modifiers() & (Qt::ShiftModifier | Qt::ControlModifier));
  event->acceptProposedAction();
}

}  // namespace fg::ui
