// Every edit of the editor is one of these QUndoCommands. Each applies a validated engine edit
// (graph::Graph throws EditError and changes nothing) and names nodes by name, never by NodeId:
// undoing a structural edit rebuilds the graph, and names stay stable across undo/redo.
// The engine has no "insert at position" edit, so commands that remove nodes (remove, group)
// undo by restoring the preset text from before: node order, and with it structure_hash(), is
// then exactly as it was.
#pragma once

#include <QPointF>
#include <QUndoCommand>
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "graph/graph.hpp"

namespace fg::ui {

class GraphDocument;

struct NamedPlug {
  std::string node, port;
};

// A command edits the level of the document shown when it was made (GraphDocument::view_path):
// the root graph, or the graph inside a group, which is then replaced by the edited group
// (GraphDocument::edit_at). Undo and redo edit that level whatever is shown then.
class GraphCommand : public QUndoCommand {
 public:
  GraphCommand(GraphDocument& document, const QString& text);
  // Applies the edit at its level, throwing (and changing nothing) if the engine refuses it.
  // The document calls this once before pushing; QUndoStack's first redo() then does nothing.
  virtual void perform();
  virtual void unperform();  // undo
  void mark_applied() { applied_ = true; }
  void redo() final;
  void undo() final { unperform(); }

  // The edit and its inverse on graph() (called by perform / unperform).
  virtual void apply() = 0;
  virtual void revert() = 0;

 protected:
  // The graph being edited (inside apply / revert; a copy when the level is a group's).
  graph::Graph& graph() const;
  // The level's graph as it is, for reading before the edit (constructors).
  const graph::Graph& level_graph() const;
  graph::Plug plug(const NamedPlug& p) const;
  void at_level(void (GraphCommand::*step)());
  GraphDocument& document_;
  std::vector<std::string> level_;  // GraphDocument::view_path when made

 private:
  bool applied_ = false;
  graph::Graph* editing_ = nullptr;
};

class AddNodeCommand : public GraphCommand {
 public:
  AddNodeCommand(GraphDocument& document, std::string type, QPointF position);
  void apply() override;
  void revert() override;
  const std::string& name() const { return name_; }

 private:
  std::string type_, name_;  // name_ is chosen by the engine on the first apply
  QPointF position_;
};

// A Reference node for the preset at `path` (named after the file when the name is free).
class AddReferenceCommand : public GraphCommand {
 public:
  AddReferenceCommand(GraphDocument& document, std::string path, QPointF position);
  void apply() override;
  void revert() override;
  const std::string& name() const { return name_; }

 private:
  std::string path_, name_;
  QPointF position_;
};

// Undone by restoring the preset text of the whole document from before (see the file
// comment), whatever level is shown.
class SnapshotCommand : public GraphCommand {
 public:
  using GraphCommand::GraphCommand;
  void perform() final;
  void unperform() final { revert(); }
  void apply() final { change(); }
  void revert() final;

 protected:
  virtual void change() = 0;

 private:
  std::string before_;
};

class RemoveNodesCommand : public SnapshotCommand {
 public:
  RemoveNodesCommand(GraphDocument& document, std::vector<std::string> names);

 protected:
  void change() override;

 private:
  std::vector<std::string> names_;
};

class GroupCommand : public SnapshotCommand {
 public:
  GroupCommand(GraphDocument& document, std::vector<std::string> names);
  const std::string& group_name() const { return group_name_; }

 protected:
  void change() override;

 private:
  std::vector<std::string> names_;
  std::string group_name_;  // chosen on the first apply, reused by redo
};

class ConnectCommand : public GraphCommand {
 public:
  ConnectCommand(GraphDocument& document, NamedPlug from, NamedPlug to);
  void apply() override;
  void revert() override;

 private:
  NamedPlug from_, to_;
  std::optional<NamedPlug> replaced_;  // the wire that was on `to` before
};

class DisconnectCommand : public GraphCommand {
 public:
  DisconnectCommand(GraphDocument& document, NamedPlug to);
  void apply() override;
  void revert() override;

 private:
  NamedPlug to_, from_;
};

class MoveNodesCommand : public GraphCommand {
 public:
  MoveNodesCommand(GraphDocument& document, std::map<std::string, QPointF> positions);
  void apply() override;
  void revert() override;

 private:
  void place(const std::map<std::string, QPointF>& positions);
  std::map<std::string, QPointF> after_, before_;
};

class RenameCommand : public GraphCommand {
 public:
  RenameCommand(GraphDocument& document, std::string name, std::string new_name);
  void apply() override;
  void revert() override;

 private:
  std::string old_, new_;
};

class SetParamCommand : public GraphCommand {
 public:
  SetParamCommand(GraphDocument& document, std::string node, std::string param,
                  graph::ParamValue value, bool merge);
  void apply() override;
  void revert() override;
  int id() const override { return merge_ ? 1 : -1; }
  bool mergeWith(const QUndoCommand* other) override;

 private:
  std::string node_, param_;
  graph::ParamValue before_, after_;
  bool merge_;
};

class SetEnabledCommand : public GraphCommand {
 public:
  SetEnabledCommand(GraphDocument& document, std::string node, bool enabled);
  void apply() override;
  void revert() override;

 private:
  std::string node_;
  bool enabled_;
};

// Promoting a node's parameter to the graph's exposed set under a public name; undone by
// unexposing it (it was appended last).
class ExposeCommand : public GraphCommand {
 public:
  ExposeCommand(GraphDocument& document, std::string node, std::string param,
                std::string public_name);
  void apply() override;
  void revert() override;

 private:
  std::string node_, param_, name_;
};

// Un-promoting, and renaming a public name in place (the exposed order is kept); undone from the
// preset text, which holds the order.
class UnexposeCommand : public SnapshotCommand {
 public:
  UnexposeCommand(GraphDocument& document, std::string public_name);

 protected:
  void change() override;

 private:
  std::string name_;
};

class RenameExposedCommand : public SnapshotCommand {
 public:
  RenameExposedCommand(GraphDocument& document, std::string name, std::string new_name);

 protected:
  void change() override;

 private:
  std::string name_, new_name_;
};

// The document's output folder (GraphDocument::set_output_folder), a setting in the preset's
// ui section: "" is the default.
class SetOutputFolderCommand : public GraphCommand {
 public:
  SetOutputFolderCommand(GraphDocument& document, std::string folder);
  void apply() override;
  void revert() override;

 private:
  std::string folder_, before_;
};

// An edit of a file a node reads (a rig's description): writes `content` to `path` atomically
// and touches the node, so it and everything downstream re-evaluate; undo puts the file back as
// it was (its bytes, or no file) and touches the node again. The preset itself is unchanged.
// Made while the file is readable (the constructor throws InputError naming it otherwise).
// Undo and redo write only over the bytes this edit left: a file changed on disk since (another
// tool, a text editor) is kept as it is, edit_failed names it, and the edit leaves the history.
class WriteFileCommand : public GraphCommand {
 public:
  WriteFileCommand(GraphDocument& document, std::string node, std::string path, std::string content,
                   const QString& text);
  void apply() override;
  void revert() override;

 private:
  // Replaces `expected` (what the file should hold now) with `content`.
  void put(const std::optional<std::string>& expected, const std::optional<std::string>& content);
  bool done_once_ = false;  // the first apply (the push) throws on failure; undo and redo report
  std::string node_, path_;
  std::optional<std::string> before_, after_;
};

class PasteCommand : public GraphCommand {
 public:
  PasteCommand(GraphDocument& document, std::string fragment, QPointF offset);
  void apply() override;
  void revert() override;
  const std::vector<std::string>& pasted() const { return pasted_; }

 private:
  std::string fragment_;
  QPointF offset_;
  std::vector<std::string> pasted_;
};

}  // namespace fg::ui
