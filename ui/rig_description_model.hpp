// The rig description (core/rig_description.hpp) of a Load Rig node, as the attribute editor's
// Rig Description section edits it: the rig's shapes, the file's description, and the relations
// the solve will use (defaults resolved). Every edit is checked with the file reader's own checks
// and written to the file as one undoable document edit (GraphDocument::write_node_file), so Load
// Rig and everything downstream re-evaluate and undo puts the file back. The view
// (ui/rig_description_editor.hpp) only shows this model and calls its edits.
#pragma once

#include <QObject>
#include <QString>
#include <filesystem>
#include <string>
#include <vector>

#include "core/rig_description.hpp"

namespace fg::ui {

class GraphDocument;

class RigDescriptionModel : public QObject {
  Q_OBJECT
 public:
  explicit RigDescriptionModel(GraphDocument& document, QObject* parent = nullptr);

  // Shows the description of the Load Rig node `node` of the level shown ("" none), reading the
  // rig's shapes (kept while the rig files are unchanged) and the description file.
  void set_node(const QString& node);
  // Reads the rig's shapes and the file again (after the parameters or the file changed).
  void reload();
  QString node() const { return node_; }
  // The description file (absolute; it may not exist yet), "" when the rig has no path.
  QString file() const { return file_; }
  bool file_exists() const { return file_exists_; }
  // Why the rig or the file cannot be read, naming the file ("" when both read). Edits are
  // refused then: writing would overwrite what the user must fix first.
  QString error() const { return error_; }
  bool editable() const { return error_.isEmpty() && !file_.isEmpty(); }

  const std::vector<std::string>& shape_names() const { return shapes_; }
  const RigDescription& description() const { return description_; }
  // The relations the solve uses: the description resolved against the shapes, with the
  // ARKit/ICT defaults when default_relations is on (resolve_shape_relations).
  ShapeRelations effective() const;
  // The default relations alone, to tell the effective ones that come from them.
  RigDescription defaults() const;
  ShapeLimit limit(const std::string& shape) const;  // the default limit when absent
  bool active(const std::string& shape) const;

  // --- edits: each one undo step; false (with the document's edit_failed naming the file and
  // the shape) if refused: min above max, a zero multiplier, a group of one, ... ---
  bool set_limit(const std::string& shape, const ShapeLimit& limit);
  bool set_active(const std::string& shape, bool active);
  bool set_default_relations(bool on);
  bool add_exclusive(const std::vector<std::string>& group);
  bool set_exclusive(int index, const std::vector<std::string>& group);
  bool remove_exclusive(int index);
  bool add_symmetry(const SymmetryPair& pair);
  bool set_symmetry(int index, const SymmetryPair& pair);
  bool remove_symmetry(int index);

 signals:
  void changed();  // reloaded (another node, an edit, its undo): views refresh

 private:
  void load(bool reread_rig);
  bool commit(const RigDescription& after, const QString& what);
  bool refuse(const QString& why);

  GraphDocument& document_;
  QString node_, file_, error_;
  bool file_exists_ = false;
  std::vector<std::string> shapes_;
  RigDescription description_;
  // The rig read last and its files' stamp: selecting the node again does not read it again.
  std::string rig_path_, rig_stamp_;
};

}  // namespace fg::ui
