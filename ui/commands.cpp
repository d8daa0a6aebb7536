#include "ui/commands.hpp"

#include <QFileInfo>
#include <filesystem>
#include <system_error>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"

#include "graph/error.hpp"
#include "graph/preset.hpp"
#include "ui/graph_document.hpp"
#include "ui/graph_fragment.hpp"

namespace fg::ui {

GraphCommand::GraphCommand(GraphDocument& document, const QString& text) : document_(document) {
  for (const QString& name : document.view_path()) level_.push_back(name.toStdString());
  setText(level_.empty()
              ? text
              : text + " in " + document.view_path().join(QString::fromUtf8(" \u203a ")));
}

void GraphCommand::redo() {
  if (applied_) {
    applied_ = false;  // the document applied it before the push
    return;
  }
  perform();
}

void GraphCommand::at_level(void (GraphCommand::*step)()) {
  document_.edit_at(level_, [this, step](graph::Graph& g) {
    editing_ = &g;
    try {
      (this->*step)();
    } catch (...) {
      editing_ = nullptr;
      throw;
    }
    editing_ = nullptr;
  });
}

void GraphCommand::perform() {
  at_level(&GraphCommand::apply);
}

void GraphCommand::unperform() {
  at_level(&GraphCommand::revert);
}

graph::Graph& GraphCommand::graph() const {
  if (!editing_) throw graph::EditError("internal: a command read its graph outside its edit");
  return *editing_;
}

const graph::Graph& GraphCommand::level_graph() const {
  return document_.graph_at(level_);
}

graph::Plug GraphCommand::plug(const NamedPlug& p) const {
  return graph::Plug{graph().id(p.node), p.port};
}

namespace {
QString in_quotes(const std::string& name) {
  return "'" + QString::fromStdString(name) + "'";
}
}  // namespace

AddNodeCommand::AddNodeCommand(GraphDocument& document, std::string type, QPointF position)
    : GraphCommand(document, "Add " + QString::fromStdString(type)),
      type_(std::move(type)),
      position_(position) {}

void AddNodeCommand::apply() {
  const graph::NodeId id = graph().add_node(type_, name_);
  name_ = graph().name(id);
  graph().set_position(id, position_.x(), position_.y());
  document_.notify_moved(graph(), id);
}

void AddNodeCommand::revert() {
  graph().remove_node(graph().id(name_));
}

AddReferenceCommand::AddReferenceCommand(GraphDocument& document, std::string path,
                                         QPointF position)
    : GraphCommand(document, "Reference " + in_quotes(path)),
      path_(std::move(path)),
      position_(position) {}

void AddReferenceCommand::apply() {
  std::unique_ptr<graph::Node> node =
      graph::make_reference_node(graph().registry(), path_, graph().base_dir());
  if (name_.empty()) {
    const std::string stem =
        QFileInfo(QString::fromStdString(path_)).completeBaseName().toStdString();
    name_ = graph().find(stem) == graph::kNoNode ? stem : std::string();
  }
  const graph::NodeId id = graph().add_node(std::move(node), name_);
  name_ = graph().name(id);
  graph().set_position(id, position_.x(), position_.y());
  document_.notify_moved(graph(), id);
}

void AddReferenceCommand::revert() {
  graph().remove_node(graph().id(name_));
}

void SnapshotCommand::perform() {
  before_ = document_.preset_text();
  const graph::Hash128 structure = document_.graph().structure_hash();
  try {
    GraphCommand::perform();
  } catch (...) {
    // Validation comes before any change; should a later step still fail, nothing stays half
    // done (inside a group, the edited copy is dropped anyway).
    if (document_.graph().structure_hash() != structure) document_.restore(before_);
    throw;
  }
}

void SnapshotCommand::revert() {
  document_.restore(before_);
}

RemoveNodesCommand::RemoveNodesCommand(GraphDocument& document, std::vector<std::string> names)
    : SnapshotCommand(document, names.size() == 1 ? "Delete " + in_quotes(names[0])
                                                  : QString("Delete %1 nodes").arg(names.size())),
      names_(std::move(names)) {}

void RemoveNodesCommand::change() {
  std::vector<graph::NodeId> ids;
  for (const std::string& name : names_) ids.push_back(graph().id(name));  // all known first
  for (graph::NodeId id : ids) graph().remove_node(id);
}

GroupCommand::GroupCommand(GraphDocument& document, std::vector<std::string> names)
    : SnapshotCommand(document, QString("Group %1 nodes").arg(names.size())),
      names_(std::move(names)) {}

void GroupCommand::change() {
  group_name_ = group_nodes(graph(), names_, group_name_);
  document_.notify_moved(graph(), graph().id(group_name_));
}

ConnectCommand::ConnectCommand(GraphDocument& document, NamedPlug from, NamedPlug to)
    : GraphCommand(document, "Connect " + QString::fromStdString(from.node + "." + from.port) +
                                 " to " + QString::fromStdString(to.node + "." + to.port)),
      from_(std::move(from)),
      to_(std::move(to)) {}

void ConnectCommand::apply() {
  const graph::Plug from = plug(from_), to = plug(to_);
  replaced_.reset();
  const std::optional<graph::Plug> old = graph().source(to);
  if (old) {
    if (*old == from)
      throw graph::EditError("'" + from_.node + "." + from_.port + "' is already wired to '" +
                             to_.node + "." + to_.port + "'");
    replaced_ = NamedPlug{graph().name(old->node), old->port};
    graph().disconnect(to);
  }
  try {
    graph().connect(from, to);
  } catch (...) {
    if (old) graph().connect(*old, to);
    throw;
  }
}

void ConnectCommand::revert() {
  const graph::Plug to = plug(to_);
  graph().disconnect(to);
  if (replaced_) graph().connect(plug(*replaced_), to);
}

DisconnectCommand::DisconnectCommand(GraphDocument& document, NamedPlug to)
    : GraphCommand(document, "Disconnect " + QString::fromStdString(to.node + "." + to.port)),
      to_(std::move(to)) {}

void DisconnectCommand::apply() {
  const graph::Plug to = plug(to_);
  const std::optional<graph::Plug> from = graph().source(to);
  if (!from) throw graph::EditError("input '" + to_.node + "." + to_.port + "' is not wired");
  from_ = NamedPlug{graph().name(from->node), from->port};
  graph().disconnect(to);
}

void DisconnectCommand::revert() {
  graph().connect(plug(from_), plug(to_));
}

MoveNodesCommand::MoveNodesCommand(GraphDocument& document,
                                   std::map<std::string, QPointF> positions)
    : GraphCommand(document, positions.size() == 1
                                 ? "Move " + in_quotes(positions.begin()->first)
                                 : QString("Move %1 nodes").arg(positions.size())),
      after_(std::move(positions)) {
  for (const auto& [name, xy] : after_) {
    const auto old = level_graph().position(level_graph().id(name));
    before_[name] = old ? QPointF((*old)[0], (*old)[1]) : xy;
  }
}

void MoveNodesCommand::place(const std::map<std::string, QPointF>& positions) {
  std::vector<graph::NodeId> ids;
  for (const auto& [name, xy] : positions) ids.push_back(graph().id(name));
  auto id = ids.begin();
  for (const auto& [name, xy] : positions) {
    graph().set_position(*id, xy.x(), xy.y());
    document_.notify_moved(graph(), *id++);
  }
}

void MoveNodesCommand::apply() {
  place(after_);
}
void MoveNodesCommand::revert() {
  place(before_);
}

RenameCommand::RenameCommand(GraphDocument& document, std::string name, std::string new_name)
    : GraphCommand(document, "Rename " + in_quotes(name) + " to " + in_quotes(new_name)),
      old_(std::move(name)),
      new_(std::move(new_name)) {}

void RenameCommand::apply() {
  const graph::NodeId id = graph().id(old_);
  if (graph().find(new_) == id) throw graph::EditError("the node is already named '" + new_ + "'");
  graph().rename_node(id, new_);
}

void RenameCommand::revert() {
  graph().rename_node(graph().id(new_), old_);
}

SetParamCommand::SetParamCommand(GraphDocument& document, std::string node, std::string param,
                                 graph::ParamValue value, bool merge)
    : GraphCommand(document, "Set " + QString::fromStdString(node + "." + param)),
      node_(std::move(node)),
      param_(std::move(param)),
      after_(std::move(value)),
      merge_(merge) {
  before_ = document_.param_at(level_, level_graph().id(node_), param_);
}

void SetParamCommand::apply() {
  const graph::NodeId id = graph().id(node_);
  graph().set_param(id, param_, after_);
  after_ = graph().param(id, param_);  // as coerced by the engine, so undo/redo compare equal
  if (after_ == before_)
    throw graph::EditError("node '" + node_ + "' parameter '" + param_ +
                           "' already has this value");
}

void SetParamCommand::revert() {
  graph().set_param(graph().id(node_), param_, before_);
}

bool SetParamCommand::mergeWith(const QUndoCommand* other) {
  const auto* next = dynamic_cast<const SetParamCommand*>(other);
  if (!next || !next->merge_ || next->level_ != level_ || next->node_ != node_ ||
      next->param_ != param_)
    return false;
  after_ = next->after_;
  return true;
}

SetEnabledCommand::SetEnabledCommand(GraphDocument& document, std::string node, bool enabled)
    : GraphCommand(document, (enabled ? "Enable " : "Bypass ") + in_quotes(node)),
      node_(std::move(node)),
      enabled_(enabled) {}

void SetEnabledCommand::apply() {
  const graph::NodeId id = graph().id(node_);
  if (graph().enabled(id) == enabled_)
    throw graph::EditError("node '" + node_ + "' is already " +
                           (enabled_ ? "enabled" : "bypassed"));
  graph().set_enabled(id, enabled_);
}

void SetEnabledCommand::revert() {
  graph().set_enabled(graph().id(node_), !enabled_);
}

ExposeCommand::ExposeCommand(GraphDocument& document, std::string node, std::string param,
                             std::string public_name)
    : GraphCommand(document,
                   "Expose " + in_quotes(node + "." + param) + " as " + in_quotes(public_name)),
      node_(std::move(node)),
      param_(std::move(param)),
      name_(std::move(public_name)) {}

void ExposeCommand::apply() {
  graph().expose(name_, graph().id(node_), param_);
  document_.notify_exposed();
}

void ExposeCommand::revert() {
  graph().unexpose(name_);
  document_.notify_exposed();
}

namespace {
const graph::ExposedParam& exposed_named(const std::vector<graph::ExposedParam>& all,
                                         const std::string& name) {
  for (const graph::ExposedParam& e : all)
    if (e.name == name) return e;
  throw graph::EditError("no exposed parameter named '" + name + "'");
}
}  // namespace

UnexposeCommand::UnexposeCommand(GraphDocument& document, std::string public_name)
    : SnapshotCommand(document, "Unexpose " + in_quotes(public_name)),
      name_(std::move(public_name)) {}

void UnexposeCommand::change() {
  exposed_named(graph().exposed(), name_);
  graph().unexpose(name_);
  document_.notify_exposed();
}

RenameExposedCommand::RenameExposedCommand(GraphDocument& document, std::string name,
                                           std::string new_name)
    : SnapshotCommand(document, "Rename exposed " + in_quotes(name) + " to " + in_quotes(new_name)),
      name_(std::move(name)),
      new_name_(std::move(new_name)) {}

void RenameExposedCommand::change() {
  const std::vector<graph::ExposedParam> all = graph().exposed();
  exposed_named(all, name_);
  if (new_name_.empty()) throw graph::EditError("an exposed parameter needs a name");
  for (const graph::ExposedParam& e : all)
    if (e.name == new_name_)
      throw graph::EditError("exposed parameter '" + new_name_ + "' already exists");
  // Re-exposed in the same order, the one renamed.
  for (const graph::ExposedParam& e : all) graph().unexpose(e.name);
  for (const graph::ExposedParam& e : all)
    graph().expose(e.name == name_ ? new_name_ : e.name, e.node, e.param);
  document_.notify_exposed();
}

SetOutputFolderCommand::SetOutputFolderCommand(GraphDocument& document, std::string folder)
    : GraphCommand(document, "Set output folder " + in_quotes(folder)), folder_(std::move(folder)) {
  level_.clear();  // a setting of the document: the root graph's, whatever is shown
  setText("Set output folder " + in_quotes(folder_));
}

void SetOutputFolderCommand::apply() {
  before_ = graph().ui_setting(GraphDocument::kOutputFolderSetting);
  if (before_ == folder_) throw graph::EditError("the output folder is already '" + folder_ + "'");
  graph().set_ui_setting(GraphDocument::kOutputFolderSetting, folder_);
  document_.apply_output_folder();
}

void SetOutputFolderCommand::revert() {
  graph().set_ui_setting(GraphDocument::kOutputFolderSetting, before_);
  document_.apply_output_folder();
}

PasteCommand::PasteCommand(GraphDocument& document, std::string fragment, QPointF offset)
    : GraphCommand(document, "Paste"), fragment_(std::move(fragment)), offset_(offset) {}

void PasteCommand::apply() {
  pasted_ = paste_fragment(graph(), fragment_, offset_.x(), offset_.y());
  for (const std::string& name : pasted_) document_.notify_moved(graph(), graph().id(name));
}

void PasteCommand::revert() {
  for (auto it = pasted_.rbegin(); it != pasted_.rend(); ++it) graph().remove_node(graph().id(*it));
}

WriteFileCommand::WriteFileCommand(GraphDocument& document, std::string node, std::string path,
                                   std::string content, const QString& text)
    : GraphCommand(document, text),
      node_(std::move(node)),
      path_(std::move(path)),
      after_(std::move(content)) {
  if (std::filesystem::exists(path_)) before_ = read_file(path_);
}

namespace {
std::optional<std::string> file_bytes(const std::string& path) {
  if (!std::filesystem::exists(path)) return std::nullopt;
  return read_file(path);
}
}  // namespace

void WriteFileCommand::put(const std::optional<std::string>& expected,
                           const std::optional<std::string>& content) {
  const graph::NodeId id = graph().id(node_);  // first: an unknown node writes nothing
  try {
    if (done_once_ && file_bytes(path_) != expected)
      throw InputError(path_ + ": changed on disk since the edit '" + text().toStdString() +
                       "'; left as it is, and the edit is dropped from the undo history");
    if (content) {
      write_file_atomically(path_, *content);
    } else {
      std::error_code ec;
      std::filesystem::remove(path_, ec);
      if (ec) throw InputError(path_ + ": cannot remove (" + ec.message() + ")");
    }
  } catch (const std::exception& e) {
    if (!done_once_) throw;  // the document refuses the edit
    // From the undo stack, which cannot take an exception: the file stays as it is, and an edit
    // that no longer matches it cannot be undone or redone.
    setObsolete(true);
    emit document_.edit_failed(QString::fromUtf8(e.what()));
    return;
  }
  done_once_ = true;
  graph().touch(id);
  document_.notify_file_written(QString::fromStdString(path_));
}

void WriteFileCommand::apply() {
  put(before_, after_);
}

void WriteFileCommand::revert() {
  put(after_, before_);
}

}  // namespace fg::ui
