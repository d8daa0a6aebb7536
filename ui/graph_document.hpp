// The editor's model: the graph being edited, its file, its undo history and its autosave. The
// scene and the attribute editor are views of it; every edit goes through one of its methods,
// which pushes a QUndoCommand (ui/commands.hpp) applying a validated engine edit. GraphObserver
// callbacks (worker threads during evaluation) arrive here as Qt signals on the GUI thread.
#pragma once

#include <QObject>
#include <QPointF>
#include <QString>
#include <QStringList>
#include <QTimer>
#include <QUndoStack>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "graph/cache.hpp"
#include "graph/graph.hpp"

namespace fg::ui {

class EvaluationWorker;

class GraphDocument : public QObject {
  Q_OBJECT
 public:
  // `registry` outlives the document (fg::nodes::face_registry() in the application).
  explicit GraphDocument(const graph::Registry& registry, QObject* parent = nullptr);
  ~GraphDocument() override;

  const graph::Registry& registry() const { return registry_; }
  // The current graph. Open, New and the undo of structural edits (remove, group) replace it:
  // hold NodeIds only until graph_reset().
  graph::Graph& graph() const;
  // The same graph, kept alive for work on other threads after a replacement.
  std::shared_ptr<graph::Graph> shared_graph() const;
  graph::Cache& cache() { return cache_; }
  EvaluationWorker& worker() const { return *worker_; }
  QUndoStack* undo_stack() const { return undo_stack_; }

  // --- files (each throws graph::PresetError / fg::InputError naming the file; the document is
  // unchanged then) ---
  void new_document();
  void open(const QString& path);
  void save_as(const QString& path);
  void save();  // to file_path(); EditError if the document has none yet
  QString file_path() const { return file_path_; }
  bool is_modified() const { return !undo_stack_->isClean(); }
  std::string preset_text() const;

  // --- autosave and crash recovery (ui/autosave.hpp says where the files go) ---
  // Writes the recovery copy now if there are edits it does not hold yet.
  void autosave_now();
  void set_autosave_interval(int milliseconds);  // 0 turns the timer off
  // Opens the recovery copy of `path` ("" for the untitled document) as a modified document
  // whose file is still `path`.
  void recover(const QString& path);
  // Removes the recovery copy (after a save, or when the user discards the edits).
  void discard_recovery();

  // --- edits: each pushes one undo command, or, if the engine refuses it, emits edit_failed
  // with the engine's message, changes nothing and returns false ---
  bool add_node(const QString& type, QPointF position, QString* created = nullptr);
  // A Reference node for the preset file at `path` (PresetError etc. are refusals).
  bool add_reference(const QString& path, QPointF position, QString* created = nullptr);
  bool remove_nodes(const QStringList& names);
  // Replaces an existing wire into `to` (like dropping a new wire on an occupied input).
  bool connect_ports(const QString& from_node, const QString& from_port, const QString& to_node,
                     const QString& to_port);
  bool disconnect_port(const QString& to_node, const QString& to_port);
  bool move_nodes(const std::map<QString, QPointF>& positions);
  bool rename_node(const QString& name, const QString& new_name);
  // `merge` joins consecutive edits of the same parameter into one undo step (slider drags).
  bool set_param(const QString& node, const QString& param, const graph::ParamValue& value,
                 bool merge = false);
  bool set_enabled(const QString& node, bool enabled);
  bool paste(const QString& fragment, QPointF offset, QStringList* pasted = nullptr);
  bool group(const QStringList& names, QString* group_name = nullptr);
  QString copy(const QStringList& names) const;
  // Promote a parameter to the graph's exposed set, un-promote it, rename its public name.
  bool expose_param(const QString& node, const QString& param, const QString& public_name);
  bool unexpose_param(const QString& public_name);
  bool rename_exposed(const QString& public_name, const QString& new_name);

  // For commands: replaces the graph by one loaded from preset text (same file and base folder).
  void restore(const std::string& preset_text);
  // For commands: tells the views a node moved (positions are not engine edits).
  void notify_moved(graph::NodeId id) { emit node_moved(id); }
  // For commands: the exposed set changed (the engine has no notification for it).
  void notify_exposed() { emit exposed_changed(); }

  // --- the output folder: where Export nodes (and every ParamSpec::writes_file parameter) put
  // relative paths, never the process's current folder. A setting of the document, saved in the
  // preset's ui section as typed: relative to the preset's folder, or absolute. ---
  static constexpr const char* kOutputFolderSetting = "output_folder";
  static constexpr const char* kDefaultOutputFolder = "out";  // when the setting is absent
  QString output_folder_setting() const;                      // as saved; "" for the default
  // The absolute folder, or "" for an untitled document whose setting is not absolute.
  QString output_folder() const;
  // Undoable; "" goes back to the default. A folder inside the preset's is stored relative.
  bool set_output_folder(const QString& folder);
  // Why evaluating would write into the process's folder, or "": the nodes writing a relative
  // path while the document has no output folder (untitled, setting not absolute).
  QString unplaced_outputs() const;
  // For commands and file changes: points the graph's output folder at output_folder().
  void apply_output_folder();

 signals:
  void graph_reset();  // a new graph object: views rebuild
  void node_added(quint64 id);
  void node_removed(quint64 id);
  void node_renamed(quint64 id);
  void node_moved(quint64 id);
  void wire_changed(quint64 from_node, QString from_port, quint64 to_node, QString to_port,
                    bool connected);
  void param_changed(quint64 id, QString param);  // "enabled" for bypass
  void state_changed(quint64 id, int state);      // graph::NodeState
  void progress_changed(quint64 id, double fraction);
  void edit_failed(QString message);
  void modified_changed(bool modified);
  void file_path_changed(QString path);
  void autosaved(QString recovery_file);
  void output_folder_changed(QString folder);
  void exposed_changed();  // output_folder(), after any change

 private:
  struct Holder;
  class Observer;
  void install(std::unique_ptr<graph::Graph> graph);
  template <class Command>
  bool push(std::unique_ptr<Command> command);
  template <class Command, class... Args>
  bool make_and_push(Args&&... args);
  void set_file_path(const QString& path);
  void discard_recovery_of(const QString& path);

  const graph::Registry& registry_;
  graph::Cache cache_;
  std::shared_ptr<Holder> holder_;
  std::uint64_t generation_ = 0;  // of holder_: late callbacks of a replaced graph are dropped
  QUndoStack* undo_stack_;
  QString file_path_;
  QTimer autosave_timer_;
  int autosaved_index_ = 0;
  bool autosaved_once_ = false;
  std::unique_ptr<EvaluationWorker> worker_;  // last member: joined first on destruction
};

}  // namespace fg::ui
