#include "ui/graph_document.hpp"

#include <QDir>
#include <QFileInfo>
#include <QMetaObject>
#include <QThread>
#include <algorithm>

#include "core/io/atomic_file.hpp"
#include "graph/builtin_nodes.hpp"
#include "graph/error.hpp"
#include "graph/preset.hpp"
#include "ui/auto_layout.hpp"
#include "ui/autosave.hpp"
#include "ui/commands.hpp"
#include "ui/evaluation_worker.hpp"
#include "ui/graph_fragment.hpp"

namespace fg::ui {

namespace {
constexpr int kDefaultAutosaveMs = 30000;

std::vector<std::string> to_std(const QStringList& names) {
  std::vector<std::string> out;
  for (const QString& n : names) out.push_back(n.toStdString());
  return out;
}
}  // namespace

// Forwards the engine's callbacks as the document's signals, on the document's thread, while
// its graph is the one shown. Edits made on the GUI thread notify synchronously (views update
// before the edit call returns); evaluation callbacks from workers are queued and dropped if
// another graph is shown by then.
class GraphDocument::Observer final : public graph::GraphObserver {
 public:
  Observer(GraphDocument& document, std::uint64_t serial) : document_(document), serial_(serial) {}
  std::uint64_t serial() const { return serial_; }
  void node_added(graph::NodeId id) override {
    post([id](GraphDocument& d) { emit d.node_added(id); });
  }
  void node_removed(graph::NodeId id, const std::string&) override {
    post([id](GraphDocument& d) { emit d.node_removed(id); });
  }
  void node_renamed(graph::NodeId id, const std::string&) override {
    post([id](GraphDocument& d) { emit d.node_renamed(id); });
  }
  void node_replaced(graph::NodeId id) override {
    post([id](GraphDocument& d) { emit d.node_replaced(id); });
  }
  void wire_changed(const graph::Wire& w, bool connected) override {
    post([w, connected](GraphDocument& d) {
      emit d.wire_changed(w.from.node, QString::fromStdString(w.from.port), w.to.node,
                          QString::fromStdString(w.to.port), connected);
    });
  }
  void param_changed(graph::NodeId id, const std::string& param) override {
    post(
        [id, p = QString::fromStdString(param)](GraphDocument& d) { emit d.param_changed(id, p); });
  }
  void evaluation_state_changed(graph::NodeId id, graph::NodeState state) override {
    post([id, state](GraphDocument& d) { emit d.state_changed(id, static_cast<int>(state)); });
  }
  void node_progress(graph::NodeId id, double fraction) override {
    post([id, fraction](GraphDocument& d) { emit d.progress_changed(id, fraction); });
  }

 private:
  template <class Emit>
  void post(Emit emit_signal) {
    if (QThread::currentThread() == document_.thread()) {
      if (document_.view_serial_ == serial_) emit_signal(document_);
      return;
    }
    QMetaObject::invokeMethod(
        &document_,
        [d = &document_, serial = serial_, emit_signal] {
          if (d->view_serial_ == serial) emit_signal(*d);
        },
        Qt::QueuedConnection);
  }
  GraphDocument& document_;
  std::uint64_t serial_;
};

// The graph with its observer: destroyed together, graph first, when the last user (the
// document or a worker still evaluating it) lets go.
struct GraphDocument::Holder {
  std::unique_ptr<Observer> observer;
  std::unique_ptr<graph::Graph> graph;
  ~Holder() { graph.reset(); }
};

GraphDocument::GraphDocument(const graph::Registry& registry, QObject* parent)
    : QObject(parent),
      registry_(registry),
      undo_stack_(new QUndoStack(this)),
      worker_(std::make_unique<EvaluationWorker>(cache_)) {
  install(std::make_unique<graph::Graph>(registry_));
  connect(undo_stack_, &QUndoStack::cleanChanged, this, &GraphDocument::update_modified);
  connect(undo_stack_, &QUndoStack::indexChanged, this, &GraphDocument::update_modified);
  connect(&autosave_timer_, &QTimer::timeout, this, &GraphDocument::autosave_now);
  bool ok = false;
  const int interval = qEnvironmentVariableIntValue("FACEGRAPH_EDITOR_AUTOSAVE_MS", &ok);
  set_autosave_interval(ok ? interval : kDefaultAutosaveMs);
  mark_saved();
}

GraphDocument::~GraphDocument() {
  worker_.reset();  // no worker thread may outlive the document its callbacks post to
  undo_stack_->disconnect(this);
  undo_stack_->clear();
}

graph::Graph& GraphDocument::graph() const {
  return *holder_->graph;
}

std::shared_ptr<graph::Graph> GraphDocument::shared_graph() const {
  return std::shared_ptr<graph::Graph>(holder_, holder_->graph.get());
}

void GraphDocument::install(std::unique_ptr<graph::Graph> graph) {
  if (holder_) holder_->graph->cancel_evaluations();
  if (view_chain_.empty()) {  // the root shown goes with its holder (an inner view is kept)
    view_graph_ = nullptr;
    view_observer_ = nullptr;
  }
  auto holder = std::make_shared<Holder>();
  holder->observer = std::make_unique<Observer>(*this, ++serial_);
  holder->graph = std::move(graph);
  holder->graph->add_observer(holder->observer.get());
  holder_ = std::move(holder);
  apply_output_folder();
  resolve_view(true);
}

// --- the level shown ---

std::shared_ptr<const graph::Graph> GraphDocument::shared_view() const {
  if (view_chain_.empty()) return shared_graph();
  return std::shared_ptr<const graph::Graph>(view_chain_.back(), view_graph_);
}

QStringList GraphDocument::view_path() const {
  QStringList path;
  for (const std::string& name : view_path_) path.push_back(QString::fromStdString(name));
  return path;
}

bool GraphDocument::dive(const QString& node) {
  const graph::NodeId id = view().find(node.toStdString());
  const auto inner = id == graph::kNoNode ? nullptr : view().node(id);
  if (!dynamic_cast<const graph::GroupNode*>(inner.get())) {
    emit edit_failed("cannot dive into '" + node + "': only a Group or a Reference has a graph");
    return false;
  }
  view_path_.push_back(node.toStdString());
  resolve_view(true);
  return true;
}

bool GraphDocument::go_to_level(int depth) {
  if (depth < 0 || static_cast<std::size_t>(depth) >= view_path_.size()) return false;
  view_path_.resize(static_cast<std::size_t>(depth));
  resolve_view(true);
  return true;
}

bool GraphDocument::go_up() {
  return go_to_level(static_cast<int>(view_path_.size()) - 1);
}

QString GraphDocument::view_read_only() const {
  for (std::size_t i = 0; i < view_chain_.size(); ++i)
    if (const auto* ref = dynamic_cast<const graph::ReferenceNode*>(view_chain_[i].get()))
      return QString::fromStdString("'" + view_path_[i] + "' is a Reference to '" + ref->path() +
                                    "': its graph is the preset file's and cannot be edited here");
  return {};
}

const graph::Graph& GraphDocument::graph_at(const std::vector<std::string>& path) const {
  const graph::Graph* g = &graph();
  for (const std::string& name : path) {
    const auto* group = dynamic_cast<const graph::GroupNode*>(g->node(g->id(name)).get());
    if (!group) throw graph::EditError("'" + name + "' is not a Group");
    g = &group->inner();
  }
  return *g;
}

graph::ParamValue GraphDocument::param_at(const std::vector<std::string>& path, graph::NodeId id,
                                          const std::string& param) const {
  std::vector<std::string> level = path;
  const graph::Graph* g = &graph_at(level);
  std::string name = param;
  while (!level.empty()) {
    const std::vector<graph::ExposedParam> exposed = g->exposed();
    const auto e = std::find_if(exposed.begin(), exposed.end(), [&](const graph::ExposedParam& x) {
      return x.node == id && x.param == name;
    });
    if (e == exposed.end()) break;
    const std::string group = level.back();
    level.pop_back();
    g = &graph_at(level);
    id = g->id(group);
    name = e->name;
  }
  return g->param(id, name);
}

// Moves the view's observer to `graph` (the root's own, or a level observer). A level keeps its
// observer while its graph is swapped for an edited copy; another level gets a new one, so
// that callbacks the last one left queued are dropped.
void GraphDocument::observe_view(const graph::Graph& graph, bool same_level) {
  const bool was_level = view_graph_ && !view_chain_.empty();
  if (was_level) view_graph_->remove_observer(view_observer_);
  if (&graph == holder_->graph.get()) {
    view_observer_ = holder_->observer.get();
  } else {
    if (!same_level || !was_level) {
      level_observers_.push_back(std::make_unique<Observer>(*this, ++serial_));
      view_observer_ = level_observers_.back().get();
    }
    graph.add_observer(view_observer_);
  }
  view_serial_ = view_observer_->serial();
  view_graph_ = &graph;
}

void GraphDocument::resolve_view(bool reset) {
  std::vector<std::shared_ptr<const graph::Node>> chain;
  const graph::Graph* g = holder_->graph.get();
  std::size_t depth = 0;
  for (; depth < view_path_.size(); ++depth) {
    const graph::NodeId id = g->find(view_path_[depth]);
    auto node = id == graph::kNoNode ? nullptr : g->node(id);
    const auto* group = dynamic_cast<const graph::GroupNode*>(node.get());
    if (!group) break;
    g = &group->inner();
    chain.push_back(std::move(node));
  }
  const bool moved = g != view_graph_ || depth != view_path_.size();
  if (g != view_graph_) observe_view(*g, false);
  view_path_.resize(depth);
  view_chain_ = std::move(chain);  // after observe_view: the old view lives until here
  if (moved || reset) {
    emit graph_reset();
    emit view_changed();
  }
}

void GraphDocument::edit_at(const std::vector<std::string>& path,
                            const std::function<void(graph::Graph&)>& change) {
  if (path.empty()) {
    change(graph());
    if (!view_path_.empty()) resolve_view(false);  // the group shown may be gone
    return;
  }
  try {
    edit_level(graph(), path, 0, change);
  } catch (...) {
    resolve_view(true);  // the view may have heard of changes to a copy now discarded
    throw;
  }
  resolve_view(false);
}

void GraphDocument::edit_level(graph::Graph& outer, const std::vector<std::string>& path,
                               std::size_t depth,
                               const std::function<void(graph::Graph&)>& change) {
  graph::edit_group(outer, outer.id(path[depth]), [&](graph::Graph& inner) {
    // The copy of the graph shown is shown while it is edited: the views follow the edit as at
    // the root, and the copy is the new group's graph afterwards.
    const bool shown = view_path_.size() == depth + 1 &&
                       std::equal(view_path_.begin(), view_path_.end(), path.begin());
    const graph::Graph* before = view_graph_;
    if (shown) observe_view(inner, true);
    try {
      if (depth + 1 == path.size())
        change(inner);
      else
        edit_level(inner, path, depth + 1, change);
    } catch (...) {
      if (shown) observe_view(*before, true);
      throw;
    }
  });
}

void GraphDocument::set_file_path(const QString& path) {
  if (path == file_path_) return;
  file_path_ = path;
  apply_output_folder();
  emit file_path_changed(path);
}

void GraphDocument::update_modified() {
  // A clean stack is the saved preset; past it, only the preset's text can tell.
  const bool now = !undo_stack_->isClean() && preset_text() != saved_preset_;
  if (now == modified_) return;
  modified_ = now;
  emit modified_changed(now);
}

void GraphDocument::mark_saved() {
  saved_preset_ = preset_text();
  undo_stack_->setClean();
  update_modified();
}

void GraphDocument::new_document() {
  view_path_.clear();
  install(std::make_unique<graph::Graph>(registry_));
  undo_stack_->clear();
  set_file_path({});
  mark_saved();
  autosaved_once_ = false;
}

void GraphDocument::open(const QString& path) {
  auto graph = graph::load_preset_file(registry_, path.toStdString());
  place_unpositioned_nodes(*graph);  // not an edit: only where the editor draws the nodes
  view_path_.clear();
  install(std::move(graph));
  undo_stack_->clear();
  set_file_path(QFileInfo(path).absoluteFilePath());
  mark_saved();
  autosaved_once_ = false;
}

void GraphDocument::save_as(const QString& path) {
  const QString absolute = QFileInfo(path).absoluteFilePath();
  const std::string folder = QFileInfo(absolute).absolutePath().toStdString();
  // Relative paths in the preset mean "beside the preset", as when it is loaded again.
  graph().set_base_dir(folder);
  graph::save_preset_file(graph(), absolute.toStdString());
  const QString old = file_path_;
  set_file_path(absolute);
  mark_saved();
  discard_recovery_of(old);
  discard_recovery();
}

void GraphDocument::save() {
  if (file_path_.isEmpty()) throw graph::EditError("the document has no file yet: use Save As");
  save_as(file_path_);
}

std::string GraphDocument::preset_text() const {
  return graph::save_preset(graph());
}

void GraphDocument::restore(const std::string& preset_text) {
  install(graph::load_preset(registry_, preset_text,
                             file_path_.isEmpty() ? "<document>" : file_path_.toStdString(),
                             graph().base_dir()));
}

void GraphDocument::autosave_now() {
  if (!is_modified()) return;
  if (autosaved_once_ && autosaved_index_ == undo_stack_->index()) return;
  try {
    write_recovery(file_path_, preset_text());
  } catch (const std::exception& e) {
    emit edit_failed(QString("autosave: ") + e.what());
    return;
  }
  autosaved_once_ = true;
  autosaved_index_ = undo_stack_->index();
  emit autosaved(recovery_file(file_path_));
}

void GraphDocument::set_autosave_interval(int milliseconds) {
  autosave_timer_.stop();
  if (milliseconds > 0) autosave_timer_.start(milliseconds);
}

void GraphDocument::recover(const QString& path) {
  const QString recovery = recovery_file(path);
  const std::string base_dir =
      path.isEmpty() ? std::string() : QFileInfo(path).absolutePath().toStdString();
  view_path_.clear();
  install(graph::load_preset(registry_, read_file(recovery.toStdString()), recovery.toStdString(),
                             base_dir));
  undo_stack_->clear();
  set_file_path(path.isEmpty() ? QString() : QFileInfo(path).absoluteFilePath());
  saved_preset_.clear();  // modified: the recovered edits are not in the preset yet
  undo_stack_->resetClean();
  update_modified();
  autosaved_once_ = false;
}

void GraphDocument::discard_recovery() {
  discard_recovery_of(file_path_);
}

void GraphDocument::discard_recovery_of(const QString& path) {
  ui::discard_recovery(path);
}

template <class Command>
bool GraphDocument::push(std::unique_ptr<Command> command) {
  try {
    command->perform();
  } catch (const std::exception& e) {
    emit edit_failed(QString::fromUtf8(e.what()));
    return false;
  }
  command->mark_applied();
  undo_stack_->push(command.release());
  return true;
}

// Commands that read old values in their constructors throw there for an unknown node.
template <class Command, class... Args>
bool GraphDocument::make_and_push(Args&&... args) {
  std::unique_ptr<Command> command;
  try {
    command = std::make_unique<Command>(*this, std::forward<Args>(args)...);
  } catch (const std::exception& e) {
    emit edit_failed(QString::fromUtf8(e.what()));
    return false;
  }
  return push(std::move(command));
}

bool GraphDocument::add_node(const QString& type, QPointF position, QString* created) {
  auto command = std::make_unique<AddNodeCommand>(*this, type.toStdString(), position);
  AddNodeCommand* raw = command.get();
  if (!push(std::move(command))) return false;
  if (created) *created = QString::fromStdString(raw->name());
  return true;
}

bool GraphDocument::add_reference(const QString& path, QPointF position, QString* created) {
  auto command = std::make_unique<AddReferenceCommand>(*this, path.toStdString(), position);
  AddReferenceCommand* raw = command.get();
  if (!push(std::move(command))) return false;
  if (created) *created = QString::fromStdString(raw->name());
  return true;
}

bool GraphDocument::remove_nodes(const QStringList& names) {
  if (names.isEmpty()) return false;
  return push(std::make_unique<RemoveNodesCommand>(*this, to_std(names)));
}

bool GraphDocument::connect_ports(const QString& from_node, const QString& from_port,
                                  const QString& to_node, const QString& to_port) {
  return push(std::make_unique<ConnectCommand>(
      *this, NamedPlug{from_node.toStdString(), from_port.toStdString()},
      NamedPlug{to_node.toStdString(), to_port.toStdString()}));
}

bool GraphDocument::disconnect_port(const QString& to_node, const QString& to_port) {
  return push(std::make_unique<DisconnectCommand>(
      *this, NamedPlug{to_node.toStdString(), to_port.toStdString()}));
}

bool GraphDocument::move_nodes(const std::map<QString, QPointF>& positions) {
  if (positions.empty()) return false;
  std::map<std::string, QPointF> named;
  for (const auto& [name, xy] : positions) named[name.toStdString()] = xy;
  return make_and_push<MoveNodesCommand>(std::move(named));
}

bool GraphDocument::rename_node(const QString& name, const QString& new_name) {
  return push(std::make_unique<RenameCommand>(*this, name.toStdString(), new_name.toStdString()));
}

bool GraphDocument::set_param(const QString& node, const QString& param,
                              const graph::ParamValue& value, bool merge) {
  return make_and_push<SetParamCommand>(node.toStdString(), param.toStdString(), value, merge);
}

bool GraphDocument::set_enabled(const QString& node, bool enabled) {
  return push(std::make_unique<SetEnabledCommand>(*this, node.toStdString(), enabled));
}

bool GraphDocument::paste(const QString& fragment, QPointF offset, QStringList* pasted) {
  auto command = std::make_unique<PasteCommand>(*this, fragment.toStdString(), offset);
  PasteCommand* raw = command.get();
  if (!push(std::move(command))) return false;
  if (pasted) {
    pasted->clear();
    for (const std::string& name : raw->pasted()) pasted->push_back(QString::fromStdString(name));
  }
  return true;
}

bool GraphDocument::group(const QStringList& names, QString* group_name) {
  auto command = std::make_unique<GroupCommand>(*this, to_std(names));
  GroupCommand* raw = command.get();
  if (!push(std::move(command))) return false;
  if (group_name) *group_name = QString::fromStdString(raw->group_name());
  return true;
}

bool GraphDocument::expose_param(const QString& node, const QString& param,
                                 const QString& public_name) {
  return push(std::make_unique<ExposeCommand>(*this, node.toStdString(), param.toStdString(),
                                              public_name.toStdString()));
}

bool GraphDocument::unexpose_param(const QString& public_name) {
  return push(std::make_unique<UnexposeCommand>(*this, public_name.toStdString()));
}

bool GraphDocument::rename_exposed(const QString& public_name, const QString& new_name) {
  return push(std::make_unique<RenameExposedCommand>(*this, public_name.toStdString(),
                                                     new_name.toStdString()));
}

bool GraphDocument::write_node_file(const QString& node, const QString& path,
                                    const std::string& content, const QString& text) {
  return make_and_push<WriteFileCommand>(node.toStdString(), path.toStdString(), content, text);
}

QString GraphDocument::output_folder_setting() const {
  return QString::fromStdString(graph().ui_setting(kOutputFolderSetting));
}

QString GraphDocument::output_folder() const {
  const QString setting = output_folder_setting();
  const QString folder = setting.isEmpty() ? QString(kDefaultOutputFolder) : setting;
  if (QDir::isAbsolutePath(folder)) return QDir::cleanPath(folder);
  if (file_path_.isEmpty()) return {};
  return QDir::cleanPath(QFileInfo(file_path_).absoluteDir().filePath(folder));
}

bool GraphDocument::set_output_folder(const QString& folder) {
  QString stored = folder;
  if (!file_path_.isEmpty() && QDir::isAbsolutePath(folder)) {
    // Inside the preset's folder: relative, so the preset still works when moved.
    const QDir preset_dir = QFileInfo(file_path_).absoluteDir();
    const QString relative = preset_dir.relativeFilePath(folder);
    if (!relative.startsWith("..") && !QDir::isAbsolutePath(relative))
      stored = relative.isEmpty() ? QString(".") : relative;
  }
  return push(std::make_unique<SetOutputFolderCommand>(*this, stored.toStdString()));
}

QString GraphDocument::unplaced_outputs() const {
  if (!output_folder().isEmpty()) return {};
  const graph::Graph& g = graph();
  QStringList writers;
  for (graph::NodeId id : g.nodes()) {
    const auto node = g.node(id);
    for (const graph::ParamSpec& spec : node->params()) {
      if (!spec.output_file) continue;
      const graph::ParamValue param = g.param(id, spec.name);
      const auto* value = std::get_if<std::string>(&param);
      if (value && !value->empty() && QDir::isRelativePath(QString::fromStdString(*value)))
        writers.push_back(
            QString::fromStdString(g.name(id) + " (" + spec.name + " '" + *value + "')"));
    }
  }
  if (writers.isEmpty()) return {};
  return "the untitled document has no output folder for " + writers.join(", ") +
         ": choose one (File > Output Folder...) or save the preset (its outputs then go to " +
         kDefaultOutputFolder + "/ beside it)";
}

void GraphDocument::apply_output_folder() {
  if (!holder_) return;
  const QString folder = output_folder();
  graph().set_output_dir(folder.toStdString());
  emit output_folder_changed(folder);
}

QString GraphDocument::copy(const QStringList& names) const {
  return QString::fromStdString(copy_fragment(graph(), to_std(names)));
}

}  // namespace fg::ui
