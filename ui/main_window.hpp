// The editor's main window: the node editor in the middle, the attribute editor and the
// inspector docked right, the log and performance panels below; File (New / Open / Open Recent /
// Save / Save As), Edit (undo, redo and the node editor's actions), View and Evaluate menus; a
// status bar with evaluation progress and Cancel. Evaluation runs on the document's worker thread,
// so the UI never blocks; what the inspector shows is fetched there too.
#pragma once

#include <QMainWindow>
#include <QMessageBox>
#include <QStringList>
#include <functional>

namespace fg::graph {
class Registry;
}

class QLabel;
class QMenu;
class QPlainTextEdit;
class QProgressBar;
class QPushButton;

namespace fg::ui {

class AttributeEditor;
class GraphDocument;
class GraphScene;
class BreadcrumbBar;
class GraphView;
class InspectorPanel;
class PerformancePanel;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  // Over the face node types and plugins, as the command line sees them.
  explicit MainWindow(QWidget* parent = nullptr);
  explicit MainWindow(const graph::Registry& registry, QWidget* parent = nullptr);
  ~MainWindow() override;

  // false + the message in the log panel on error. Offers to recover unsaved edits of `path`
  // if the last session left a newer recovery file (see set_prompt).
  bool open_preset(const QString& path);
  bool save_preset();  // Save (asks for a file if there is none yet)
  bool save_preset_as(const QString& path);
  void new_document();  // after the unsaved-changes prompt
  void evaluate();      // async: evaluates every output/export node
  void cancel_evaluation();
  bool evaluating() const;
  void select_node(const QString& node_name);  // selects in the scene -> inspector updates
  // If the untitled document of a crashed session left a recovery file, offer it.
  void offer_untitled_recovery();

  InspectorPanel* inspector() const;
  GraphDocument* document() const;
  GraphScene* scene() const { return scene_; }
  GraphView* view() const { return view_; }
  BreadcrumbBar* breadcrumb() const { return breadcrumb_; }
  AttributeEditor* attribute_editor() const { return attributes_; }
  PerformancePanel* performance_panel() const { return performance_; }
  QPlainTextEdit* log_panel() const { return log_; }
  QStringList recent_files() const;
  void log(const QString& message);

  // Questions the window asks (unsaved changes, recovery): a QMessageBox by default; tests and
  // scripted runs answer themselves. Returns the button pressed.
  using Prompt = std::function<QMessageBox::StandardButton(
      const QString& title, const QString& question, QMessageBox::StandardButtons buttons)>;
  void set_prompt(Prompt prompt) { prompt_ = std::move(prompt); }
  // Save / Discard / Cancel when there are unsaved edits; false means "stay".
  bool maybe_save();
  // File > Output Folder...: picks a folder (a dialog by default; "" keeps the current one).
  using FolderChooser = std::function<QString(const QString& current)>;
  void set_folder_chooser(FolderChooser chooser) { choose_folder_ = std::move(chooser); }
  void choose_output_folder();
  QLabel* output_folder_label() const { return output_label_; }

 signals:
  void evaluation_finished(bool ok);
  void inspection_shown();  // after inspector()->inspect(...) ran

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  void build_menus();
  void build_docks();
  void add_recent(const QString& path);
  void rebuild_recent_menu();
  void update_title();
  void update_progress();
  void request_inspection();
  void choose_and_open();
  bool choose_and_save();

  const graph::Registry& registry_;
  GraphDocument* document_;
  GraphScene* scene_;
  GraphView* view_;
  BreadcrumbBar* breadcrumb_;
  AttributeEditor* attributes_;
  InspectorPanel* inspector_ = nullptr;
  PerformancePanel* performance_;
  QPlainTextEdit* log_;
  QProgressBar* progress_;
  QPushButton* cancel_button_;
  QLabel* status_label_;
  QLabel* output_label_;
  QMenu* recent_menu_ = nullptr;
  Prompt prompt_;
  FolderChooser choose_folder_;
  bool evaluating_ = false;
  std::vector<std::uint64_t> evaluated_nodes_;  // the nodes the running evaluation had to compute
  std::uint64_t evaluation_serial_ = 0;         // only the latest evaluate() reports
  std::uint64_t inspection_serial_ = 0;         // only the latest request is shown
};

}  // namespace fg::ui
