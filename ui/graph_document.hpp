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
#include <functional>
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
  // The preset differs from the one last opened or saved. Edits of the files nodes read (a rig's
  // description, WriteFileCommand) are on disk already and leave it unmodified, though undoable.
  bool is_modified() const { return modified_; }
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
  // Writes `content` to the input file `path` of `node` (atomically) as one undoable edit named
  // `text`: the node and its downstream become dirty; undo restores the file (ui/commands.hpp,
  // WriteFileCommand). Refused, with edit_failed naming the file, if it cannot be read or written.
  bool write_node_file(const QString& node, const QString& path, const std::string& content,
                       const QString& text);

  // --- the level the node editor shows: the root graph, or the graph inside a Group or
  // Reference node dived into, named by the nodes' names from the root. The scene, the attribute
  // editor and the Performance panel show view(), and the per-node signals below are about it.
  // An edit is made at the level shown when it is made (and undone there, whatever is shown
  // then): inside a group, graph::edit_group replaces the group by the edited one, so the edit
  // dirties it and everything downstream. ---
  const graph::Graph& view() const { return *view_graph_; }
  // The view, kept alive for work on other threads (the groups dived into hold it).
  std::shared_ptr<const graph::Graph> shared_view() const;
  QStringList view_path() const;
  // Shows the graph inside the Group or Reference `node` of the view; false, with edit_failed,
  // for any other node.
  bool dive(const QString& node);
  // Shows the level `depth` nodes deep (0: the root); false if already there.
  bool go_to_level(int depth);
  bool go_up();  // one level; false at the root
  // Why the view cannot be edited, or "": it is (inside) a Reference, whose graph is its preset
  // file's. Edits there are refused with this message.
  QString view_read_only() const;
  // The graph `path` levels deep (EditError naming the missing level).
  const graph::Graph& graph_at(const std::vector<std::string>& path) const;
  // A parameter's value at that level. Inside a group, an exposed parameter's value is the
  // group's (the group's compute sets it; its graph holds it only once evaluated or edited).
  graph::ParamValue param_at(const std::vector<std::string>& path, graph::NodeId id,
                             const std::string& param) const;
  graph::ParamValue view_param(graph::NodeId id, const std::string& param) const {
    return param_at(view_path_, id, param);
  }
  // For commands: runs `change` on the graph `path` levels deep, through graph::edit_group at
  // every level, as one edit of the root graph; throwing changes nothing.
  void edit_at(const std::vector<std::string>& path,
               const std::function<void(graph::Graph&)>& change);

  // For commands: replaces the graph by one loaded from preset text (same file and base folder).
  void restore(const std::string& preset_text);
  // For commands: tells the views a node of `graph` moved (positions are not engine edits).
  void notify_moved(const graph::Graph& graph, graph::NodeId id) {
    if (&graph == view_graph_) emit node_moved(id);
  }
  // For commands: the exposed set changed (the engine has no notification for it).
  void notify_exposed() { emit exposed_changed(); }
  // For commands: a file a node reads was written (or removed) by an edit or its undo.
  void notify_file_written(const QString& path) { emit file_written(path); }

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
  void graph_reset();              // a new graph object (or another level shown): views rebuild
  void view_changed();             // the level shown changed (after graph_reset)
  void node_replaced(quint64 id);  // a new node object, maybe with other ports (a group edited)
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
  void file_written(QString path);

 private:
  struct Holder;
  class Observer;
  void install(std::unique_ptr<graph::Graph> graph);
  // Walks view_path_ from the root again (levels that are gone are left) and moves the view's
  // observer; views rebuild if the graph shown changed or `reset`.
  void resolve_view(bool reset);
  void observe_view(const graph::Graph& graph, bool same_level);
  void edit_level(graph::Graph& outer, const std::vector<std::string>& path, std::size_t depth,
                  const std::function<void(graph::Graph&)>& change);
  template <class Command>
  bool push(std::unique_ptr<Command> command);
  template <class Command, class... Args>
  bool make_and_push(Args&&... args);
  void set_file_path(const QString& path);
  void discard_recovery_of(const QString& path);

  const graph::Registry& registry_;
  graph::Cache cache_;
  // Observers of the inner graphs shown (the root's is in holder_), kept until the document
  // goes: a worker may still be calling one after the view moved on. Before holder_: the graphs
  // go first.
  std::vector<std::unique_ptr<Observer>> level_observers_;
  std::shared_ptr<Holder> holder_;
  std::uint64_t serial_ = 0;  // of the last observer made
  // Of the observer of the graph shown: callbacks of any other (a replaced graph, another
  // level) are dropped.
  std::uint64_t view_serial_ = 0;
  std::vector<std::string> view_path_;
  std::vector<std::shared_ptr<const graph::Node>> view_chain_;  // the groups dived into
  const graph::Graph* view_graph_ = nullptr;
  Observer* view_observer_ = nullptr;
  QUndoStack* undo_stack_;
  QString file_path_;
  QTimer autosave_timer_;
  int autosaved_index_ = 0;
  bool autosaved_once_ = false;
  // The preset as last opened or saved (empty: none, e.g. a recovered copy), and whether the
  // graph's preset differs from it, checked at every step of the undo history.
  std::string saved_preset_;
  bool modified_ = false;
  void update_modified();
  void mark_saved();
  std::unique_ptr<EvaluationWorker> worker_;  // last member: joined first on destruction
};

}  // namespace fg::ui
