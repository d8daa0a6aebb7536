#include "ui/main_window.hpp"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDateTime>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QStatusBar>
#include <QToolBar>
#include <QUndoStack>
#include <QVBoxLayout>
#include <memory>
#include <set>

#include "graph/evaluator.hpp"
#include "nodes/face_nodes.hpp"
#include "ui/attribute_editor.hpp"
#include "ui/autosave.hpp"
#include "ui/breadcrumb_bar.hpp"
#include "ui/evaluation_worker.hpp"
#include "ui/graph_document.hpp"
#include "ui/graph_scene.hpp"
#include "ui/graph_view.hpp"
#include "ui/node_item.hpp"
#include "ui/performance_panel.hpp"
#include "ui/views/inspector_panel.hpp"

namespace fg::ui {
namespace {

constexpr int kMaxRecent = 8;
constexpr const char* kRecentKey = "recent_files";

QString folder_with_dialog(const QString& current) {
  return QFileDialog::getExistingDirectory(QApplication::activeWindow(), "Output folder", current);
}

QMessageBox::StandardButton ask_with_box(const QString& title, const QString& question,
                                         QMessageBox::StandardButtons buttons) {
  return QMessageBox::question(QApplication::activeWindow(), title, question, buttons);
}

// Every leaf of the graph: nodes without outputs (exporters) for their effect, and the outputs
// of nodes nothing consumes (Output nodes, reports).
std::vector<graph::Plug> leaf_plugs(const graph::Graph& g) {
  std::set<graph::NodeId> consumed;
  for (const graph::Wire& w : g.wires()) consumed.insert(w.from.node);
  std::vector<graph::Plug> plugs;
  for (graph::NodeId id : g.nodes()) {
    const auto node = g.node(id);
    if (node->outputs().empty())
      plugs.push_back({id, ""});
    else if (!consumed.count(id))
      for (const graph::PortSpec& p : node->outputs()) plugs.push_back({id, p.name});
  }
  return plugs;
}

}  // namespace

MainWindow::MainWindow(QWidget* parent) : MainWindow(nodes::face_registry(), parent) {}

MainWindow::MainWindow(const graph::Registry& registry, QWidget* parent)
    : QMainWindow(parent),
      registry_(registry),
      prompt_(ask_with_box),
      choose_folder_(folder_with_dialog) {
  document_ = new GraphDocument(registry_, this);
  scene_ = new GraphScene(*document_, this);
  view_ = new GraphView(scene_, this);
  breadcrumb_ = new BreadcrumbBar(*document_, this);
  auto* canvas = new QWidget(this);
  auto* canvas_layout = new QVBoxLayout(canvas);
  canvas_layout->setContentsMargins(0, 0, 0, 0);
  canvas_layout->setSpacing(0);
  canvas_layout->addWidget(breadcrumb_);
  canvas_layout->addWidget(view_, 1);
  setCentralWidget(canvas);
  attributes_ = new AttributeEditor(*document_, this);
  log_ = new QPlainTextEdit(this);
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(5000);
  performance_ = new PerformancePanel(*document_, this);
  connect(performance_, &PerformancePanel::node_activated, this, &MainWindow::select_node);
#ifdef FACEGRAPH_HAS_UI_VIEWS
  inspector_ = new InspectorPanel(this);
#endif
  build_docks();
  build_menus();

  progress_ = new QProgressBar(this);
  progress_->setRange(0, 1000);
  progress_->setMaximumWidth(220);
  progress_->setTextVisible(false);
  cancel_button_ = new QPushButton("Cancel", this);
  status_label_ = new QLabel(this);
  output_label_ = new QLabel(this);
  output_label_->setToolTip("Where Export nodes write relative paths (File > Output Folder...)");
  statusBar()->addWidget(status_label_, 1);
  statusBar()->addPermanentWidget(output_label_);
  statusBar()->addPermanentWidget(progress_);
  statusBar()->addPermanentWidget(cancel_button_);
  progress_->hide();
  cancel_button_->hide();
  connect(cancel_button_, &QPushButton::clicked, this, &MainWindow::cancel_evaluation);

  connect(document_, &GraphDocument::edit_failed, this, [this](const QString& message) {
    log("error: " + message);
    statusBar()->showMessage(message, 8000);  // a refused edit says why where the user looks
  });
  connect(document_, &GraphDocument::modified_changed, this, &MainWindow::update_title);
  const auto show_output_folder = [this](const QString& folder) {
    output_label_->setText("Output: " + (folder.isEmpty() ? QString("(none: untitled)") : folder));
  };
  connect(document_, &GraphDocument::output_folder_changed, this, show_output_folder);
  show_output_folder(document_->output_folder());
  connect(document_, &GraphDocument::file_path_changed, this, &MainWindow::update_title);
  connect(document_, &GraphDocument::state_changed, this, [this] { update_progress(); });
  connect(document_, &GraphDocument::progress_changed, this, [this] { update_progress(); });
  connect(view_, &GraphView::preset_dropped, this, [this](const QString& path) {
    if (maybe_save()) open_preset(path);
  });
  connect(scene_, &GraphScene::selected_nodes_changed, this, [this](const QStringList& names) {
    attributes_->show_node(names.size() == 1 ? names[0] : QString());
    request_inspection();
  });
  resize(1280, 800);
  update_title();
}

MainWindow::~MainWindow() = default;

void MainWindow::build_docks() {
  auto dock = [this](const QString& title, QWidget* widget, Qt::DockWidgetArea area) {
    auto* d = new QDockWidget(title, this);
    d->setObjectName(title);
    d->setWidget(widget);
    addDockWidget(area, d);
    return d;
  };
  QDockWidget* attributes = dock("Attributes", attributes_, Qt::RightDockWidgetArea);
  QDockWidget* inspector = nullptr;
  if (inspector_) {
    inspector = dock("Inspector", inspector_, Qt::RightDockWidgetArea);
    splitDockWidget(attributes, inspector, Qt::Vertical);
  }
  QDockWidget* log = dock("Log", log_, Qt::BottomDockWidgetArea);
  QDockWidget* performance = dock("Performance", performance_, Qt::BottomDockWidgetArea);
  tabifyDockWidget(log, performance);
  log->raise();
  // The right column runs the full height; the log sits under the node editor only.
  setCorner(Qt::BottomRightCorner, Qt::RightDockWidgetArea);
  resizeDocks({attributes}, {420}, Qt::Horizontal);
  resizeDocks({log}, {110}, Qt::Vertical);
  // Most of the right column to the inspector: its viewport and plot need the height at 1280×800.
  if (inspector) resizeDocks({attributes, inspector}, {190, 560}, Qt::Vertical);
}

void MainWindow::build_menus() {
  QMenu* file = menuBar()->addMenu("&File");
  file->addAction("&New", QKeySequence::New, this, &MainWindow::new_document);
  file->addAction("&Open...", QKeySequence::Open, this, &MainWindow::choose_and_open);
  recent_menu_ = file->addMenu("Open &Recent");
  rebuild_recent_menu();
  file->addAction("&Save", QKeySequence::Save, this, [this] { save_preset(); });
  file->addAction("Save &As...", QKeySequence::SaveAs, this, [this] { choose_and_save(); });
  file->addSeparator();
  file->addAction("Output &Folder...", this, &MainWindow::choose_output_folder);
  file->addSeparator();
  file->addAction("&Quit", QKeySequence::Quit, this, &QWidget::close);

  QMenu* edit = menuBar()->addMenu("&Edit");
  QAction* undo = document_->undo_stack()->createUndoAction(this, "&Undo");
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = document_->undo_stack()->createRedoAction(this, "&Redo");
  redo->setShortcuts({QKeySequence::Redo, QKeySequence(Qt::CTRL | Qt::Key_Y)});
  edit->addAction(undo);
  edit->addAction(redo);
  edit->addSeparator();
  for (QAction* a : {view_->copy_action(), view_->paste_action(), view_->duplicate_action(),
                     view_->delete_action(), view_->bypass_action(), view_->group_action()})
    edit->addAction(a);

  QMenu* view = menuBar()->addMenu("&View");
  view->addAction(view_->frame_selected_action());
  view->addAction(view_->frame_all_action());
  view->addAction(view_->dive_action());
  view->addAction(view_->up_action());
  view->addSeparator();
  for (QDockWidget* d : findChildren<QDockWidget*>()) view->addAction(d->toggleViewAction());

  QMenu* run = menuBar()->addMenu("E&valuate");
  QAction* evaluate = run->addAction("&Evaluate", QKeySequence(Qt::CTRL | Qt::Key_Return), this,
                                     &MainWindow::evaluate);
  QAction* cancel =
      run->addAction("&Cancel", QKeySequence(Qt::Key_Escape), this, &MainWindow::cancel_evaluation);
  QToolBar* tools = addToolBar("Evaluate");
  tools->setObjectName("Evaluate");
  tools->addAction(evaluate);
  tools->addAction(cancel);
}

InspectorPanel* MainWindow::inspector() const {
  return inspector_;
}
GraphDocument* MainWindow::document() const {
  return document_;
}

void MainWindow::log(const QString& message) {
  log_->appendPlainText(QDateTime::currentDateTime().toString("HH:mm:ss  ") + message);
}

void MainWindow::update_title() {
  const QString path = document_->file_path();
  setWindowTitle((path.isEmpty() ? QString("untitled") : QFileInfo(path).fileName()) +
                 "[*] - facegraph-editor");
  setWindowModified(document_->is_modified());
}

// --- files ---

bool MainWindow::maybe_save() {
  if (!document_->is_modified()) return true;
  const auto answer = prompt_("Unsaved changes", "The graph has unsaved changes. Save them first?",
                              QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
  if (answer == QMessageBox::Cancel) return false;
  if (answer == QMessageBox::Save) return save_preset();
  document_->discard_recovery();
  return true;
}

void MainWindow::new_document() {
  if (!maybe_save()) return;
  cancel_evaluation();
  document_->new_document();
  log("new graph");
}

bool MainWindow::open_preset(const QString& path) {
  cancel_evaluation();
  try {
    const QString recovery = pending_recovery(path);
    if (!recovery.isEmpty() &&
        prompt_("Recover unsaved edits",
                "The last session ended with unsaved edits of " + QFileInfo(path).fileName() +
                    " (autosaved " +
                    QFileInfo(recovery).lastModified().toString("yyyy-MM-dd HH:mm:ss") +
                    "). Recover them?",
                QMessageBox::Yes | QMessageBox::No) == QMessageBox::Yes) {
      document_->recover(path);
      log("recovered unsaved edits of " + path + " from " + recovery);
    } else {
      document_->open(path);
      if (!recovery.isEmpty()) discard_recovery(path);
      log("opened " + path);
    }
  } catch (const std::exception& e) {
    log("error: " + QString::fromUtf8(e.what()));
    return false;
  }
  add_recent(document_->file_path());
  view_->frame_for_reading();
  return true;
}

void MainWindow::offer_untitled_recovery() {
  if (pending_recovery({}).isEmpty()) return;
  if (prompt_("Recover unsaved edits",
              "The last session ended with an unsaved untitled graph. Recover it?",
              QMessageBox::Yes | QMessageBox::No) == QMessageBox::Yes) {
    try {
      document_->recover({});
      log("recovered the unsaved untitled graph");
      view_->frame_all();
    } catch (const std::exception& e) {
      log("error: " + QString::fromUtf8(e.what()));
    }
  } else {
    discard_recovery({});
  }
}

bool MainWindow::save_preset() {
  if (document_->file_path().isEmpty()) return choose_and_save();
  return save_preset_as(document_->file_path());
}

bool MainWindow::save_preset_as(const QString& path) {
  try {
    document_->save_as(path);
  } catch (const std::exception& e) {
    log("error: " + QString::fromUtf8(e.what()));
    return false;
  }
  add_recent(document_->file_path());
  log("saved " + document_->file_path());
  return true;
}

void MainWindow::choose_output_folder() {
  const QString chosen = choose_folder_(document_->output_folder());
  if (chosen.isEmpty()) return;
  if (document_->set_output_folder(chosen)) log("output folder " + document_->output_folder());
}

void MainWindow::choose_and_open() {
  if (!maybe_save()) return;
  const QString path = QFileDialog::getOpenFileName(this, "Open preset", {}, "Presets (*.json)");
  if (!path.isEmpty()) open_preset(path);
}

bool MainWindow::choose_and_save() {
  const QString path = QFileDialog::getSaveFileName(this, "Save preset as", document_->file_path(),
                                                    "Presets (*.json)");
  return !path.isEmpty() && save_preset_as(path);
}

QStringList MainWindow::recent_files() const {
  return QSettings().value(kRecentKey).toStringList();
}

void MainWindow::add_recent(const QString& path) {
  if (path.isEmpty()) return;
  QStringList files = recent_files();
  files.removeAll(path);
  files.prepend(path);
  while (files.size() > kMaxRecent) files.removeLast();
  QSettings().setValue(kRecentKey, files);
  rebuild_recent_menu();
}

void MainWindow::rebuild_recent_menu() {
  recent_menu_->clear();
  for (const QString& path : recent_files())
    recent_menu_->addAction(path, this, [this, path] {
      if (maybe_save()) open_preset(path);
    });
  recent_menu_->setEnabled(!recent_menu_->isEmpty());
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!maybe_save()) {
    event->ignore();
    return;
  }
  cancel_evaluation();
  event->accept();
}

// --- evaluation ---

bool MainWindow::evaluating() const {
  return evaluating_;
}

void MainWindow::evaluate() {
  if (evaluating_) {
    ++evaluation_serial_;  // first: the superseded run reports nothing, even if dropped now
    document_->worker().cancel();
  }
  const graph::Graph& g = document_->graph();
  const std::vector<graph::Plug> plugs = leaf_plugs(g);
  if (plugs.empty()) {
    log("nothing to evaluate: the graph is empty");
    emit evaluation_finished(false);
    return;
  }
  if (const QString unplaced = document_->unplaced_outputs(); !unplaced.isEmpty()) {
    log("error: " + unplaced);
    emit evaluation_finished(false);
    return;
  }
  evaluated_nodes_.clear();
  for (graph::NodeId id : g.nodes())
    if (g.state(id) != graph::NodeState::Clean) evaluated_nodes_.push_back(id);
  evaluating_ = true;
  progress_->setValue(0);
  progress_->show();
  cancel_button_->show();
  status_label_->setText("Evaluating...");
  log(QString("evaluating %1 outputs").arg(plugs.size()));
  auto timer = std::make_shared<QElapsedTimer>();
  timer->start();
  const std::uint64_t serial = ++evaluation_serial_;
  document_->worker().submit(
      document_->shared_graph(), plugs,
      [this, timer, serial](const std::vector<graph::EvalResult>& results) {
        if (serial != evaluation_serial_) return;  // superseded by a newer evaluate()
        evaluating_ = false;
        progress_->hide();
        cancel_button_->hide();
        const graph::EvalFailures failures = graph::failures_of(results);
        const bool cancelled = failures.cancelled;
        const std::set<std::string>& errors = failures.causes;
        for (const std::string& e : errors) log("error: " + QString::fromStdString(e));
        const bool ok = failures.ok();
        const QString seconds =
            QString::number(static_cast<double>(timer->elapsed()) / 1000.0, 'f', 2);
        const QString summary = cancelled ? "evaluation cancelled"
                                : ok      ? "evaluation finished in " + seconds + " s"
                                     : QString("evaluation failed (%1 errors)").arg(errors.size());
        log(summary);
        status_label_->setText(summary);
        emit evaluation_finished(ok);
        request_inspection();
      });
}

void MainWindow::cancel_evaluation() {
  if (evaluating_) document_->worker().cancel();
}

void MainWindow::update_progress() {
  if (!evaluating_ || evaluated_nodes_.empty()) return;
  double done = 0;
  const graph::Graph& g = document_->graph();
  for (std::uint64_t id : evaluated_nodes_) {
    // The root's nodes; their boxes (with the progress of a running one) when the root is shown.
    NodeItem* item = document_->view_path().isEmpty() ? scene_->node_item(id) : nullptr;
    const graph::NodeState s = g.state(id);
    if (s == graph::NodeState::Clean || s == graph::NodeState::Failed)
      done += 1;
    else if (s == graph::NodeState::Computing && item)
      done += item->progress();
  }
  progress_->setValue(static_cast<int>(1000 * done / static_cast<double>(evaluated_nodes_.size())));
}

// --- selection and inspection ---

void MainWindow::select_node(const QString& node_name) {
  scene_->select_nodes({node_name});
  if (NodeItem* item = scene_->node_item(node_name)) view_->ensureVisible(item);
}

void MainWindow::request_inspection() {
  const QStringList names = scene_->selected_names();
  const std::uint64_t serial = ++inspection_serial_;
  if (names.size() != 1) {
#ifdef FACEGRAPH_HAS_UI_VIEWS
    if (inspector_) inspector_->clear();
#endif
    return;
  }
  // The level shown: inside a group, its graph is evaluated as the group's compute() does it
  // (the evaluator keeps its records there), for values already cached.
  const std::shared_ptr<graph::Graph> graph =
      std::const_pointer_cast<graph::Graph>(document_->shared_view());
  const graph::NodeId id = graph->find(names[0].toStdString());
  if (id == graph::kNoNode) return;
  const auto node = graph->node(id);
  auto inspection = std::make_shared<Inspection>();
  inspection->node_name = graph->name(id);
  inspection->node_type = node->type_info().name;
  // Only values already computed are fetched (cache hits); the rest show as not evaluated.
  std::vector<graph::Plug> plugs;
  std::vector<InspectedPort*> targets;
  for (const graph::PortSpec& p : node->inputs()) {
    inspection->inputs.push_back({p.name, p.type, nullptr});
    if (auto source = graph->source({id, p.name});
        source && graph->state(source->node) == graph::NodeState::Clean)
      plugs.push_back(*source);
  }
  for (const graph::PortSpec& p : node->outputs()) {
    inspection->outputs.push_back({p.name, p.type, nullptr});
    if (graph->state(id) == graph::NodeState::Clean) plugs.push_back({id, p.name});
  }
  for (InspectedPort& p : inspection->inputs)
    if (auto source = graph->source({id, p.name});
        source && graph->state(source->node) == graph::NodeState::Clean)
      targets.push_back(&p);
  if (graph->state(id) == graph::NodeState::Clean)
    for (InspectedPort& p : inspection->outputs) targets.push_back(&p);
  document_->worker().submit(
      graph, plugs,
      [this, serial, inspection, targets](const std::vector<graph::EvalResult>& results) {
        if (serial != inspection_serial_) return;  // the selection moved on
        for (std::size_t i = 0; i < results.size() && i < targets.size(); ++i)
          if (results[i].ok()) targets[i]->value = results[i].value;
#ifdef FACEGRAPH_HAS_UI_VIEWS
        if (inspector_) inspector_->inspect(*inspection);
#endif
        emit inspection_shown();
      });
}

}  // namespace fg::ui
