// The node editor's view: zoom (wheel, around the cursor), pan (middle button or Alt+drag),
// rubber-band selection, F / A to frame the selection / everything, Tab for the node search at
// the cursor, and the editing actions (delete, duplicate, copy, paste, bypass, group), which
// the main window also puts in its menus. A double-click on a Group or Reference node (or I,
// or its menu's Dive In) shows the graph inside it; Esc or U goes back up a level, where the
// view is as it was left.
#pragma once

#include <QGraphicsView>
#include <QStringList>
#include <QTransform>
#include <functional>
#include <utility>
#include <vector>

#include "ui/file_params.hpp"

class QAction;
class QMenu;

namespace fg::ui {

class GraphScene;
class NodeSearch;

class GraphView : public QGraphicsView {
  Q_OBJECT
 public:
  explicit GraphView(GraphScene* scene, QWidget* parent = nullptr);
  GraphScene* graph_scene() const { return scene_; }
  NodeSearch* node_search() const { return search_; }

  // The zoom at which node names can be read (a 9 pt name is then about 9 px tall).
  static constexpr double kReadableZoom = 0.75;

  void frame_selected();  // or everything when nothing is selected
  void frame_all();
  // What opening a preset does: everything framed, but never below kReadableZoom; a graph too
  // big for that shows its top-left part (where its loaders are). Done again when the view is
  // resized (docks settling after the window opens) until the user zooms or pans.
  void frame_for_reading();
  void zoom(double factor);
  double zoom_level() const;
  // Opens the node search; the chosen type is added at `view_pos`.
  void open_node_search(QPoint view_pos);

  QAction* delete_action() const { return delete_; }
  QAction* duplicate_action() const { return duplicate_; }
  QAction* copy_action() const { return copy_; }
  QAction* paste_action() const { return paste_; }
  QAction* bypass_action() const { return bypass_; }
  QAction* group_action() const { return group_; }
  QAction* frame_selected_action() const { return frame_selected_; }
  QAction* frame_all_action() const { return frame_all_; }
  QAction* dive_action() const { return dive_; }
  QAction* up_action() const { return up_; }

  // Shows the graph inside the selected node, if it is a Group or Reference (one selected).
  bool dive_into_selection();

  // The file dialog of Choose File... (tests substitute their own), and what Reveal File does
  // with the folder's URL (QDesktopServices::openUrl by default).
  void set_path_chooser(PathChooser chooser) { choose_path_ = std::move(chooser); }
  using UrlOpener = std::function<bool(const QUrl&)>;
  void set_url_opener(UrlOpener opener) { open_url_ = std::move(opener); }

  // The right-click menu at `view_pos`, for what lies there: a node (dive in for a group;
  // delete, bypass, duplicate, copy, group the selection; for each file parameter, Choose
  // File... and Reveal File), a wire or a wired input port (disconnect), or the canvas (add a
  // node, paste, frame all; up a level inside a group). Every entry is a document edit
  // (undoable) or a view action. The caller owns the menu.
  QMenu* context_menu(QPoint view_pos);
  // Loads for dropped files (file_drop.hpp): one Load node per file at `view_pos`, each with its
  // path set, as one undo step, then selected. A preset becomes a Reference node when
  // `presets_as_references` (Shift or Ctrl held on the drop); else preset_dropped says which to
  // open. Returns how many nodes were made.
  int drop_files(const QStringList& paths, QPoint view_pos, bool presets_as_references = false);

 signals:
  void preset_dropped(QString path);

 protected:
  bool event(QEvent* event) override;  // Tab is a focus key unless caught first
  void wheelEvent(QWheelEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void contextMenuEvent(QContextMenuEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dragMoveEvent(QDragMoveEvent* event) override;
  void dropEvent(QDropEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void drawBackground(QPainter* painter, const QRectF& rect) override;

 private:
  QAction* make_action(const QString& text, const QKeySequence& key);
  void frame(const QRectF& rect, double min_zoom = 0);
  QRectF nodes_rect() const;
  QPointF cursor_scene_pos() const;
  void add_file_actions(QMenu* menu, const QString& node);
  void level_changed();  // the document shows another level: frame it, or restore the view

  GraphScene* scene_;
  NodeSearch* search_;
  QPointF search_at_;  // scene position where the searched node goes
  QPoint pan_from_;
  bool panning_ = false;
  bool reframe_on_resize_ = false;  // frame_for_reading() until the user moves the view
  QAction *delete_, *duplicate_, *copy_, *paste_, *bypass_, *group_, *frame_selected_, *frame_all_;
  QAction *dive_, *up_;
  PathChooser choose_path_;
  UrlOpener open_url_;
  QStringList shown_path_;  // the level shown, as last seen
  // The view of each level above the one shown (transform, centre), to come back to.
  std::vector<std::pair<QTransform, QPointF>> level_views_;
};

}  // namespace fg::ui
