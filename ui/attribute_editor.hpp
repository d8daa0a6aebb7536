// The attribute editor: the selected node's name, bypass switch and parameters, one widget per
// graph::ParamSpec — check box (Bool), spin box plus slider when ranged (Int, Double), combo box
// (Enum), line edit (String, Doubles as "1, 2, 3"), line edit with a file / folder dialog
// (Path), and for a Load Rig node the Rig Description section (ui/rig_description_editor.hpp)
// editing the JSON file beside the rig. The doc string is the tooltip; parameters exposed
// (promoted) on the graph are marked with their public name (a label's right-click menu exposes,
// renames or unexposes it). Every change is a document edit, so it is undoable; slider drags merge
// into one undo step. Widgets follow the model (undo, other views) without echoing edits back.
#pragma once

#include <QString>
#include <QWidget>
#include <functional>
#include <map>
#include <string>

#include "graph/graph.hpp"
#include "graph/param.hpp"
#include "ui/file_params.hpp"
#include "ui/rig_description_editor.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QFormLayout;
class QLabel;
class QLineEdit;
class QMenu;
class QSlider;
class QSpinBox;
class QToolButton;

namespace fg::ui {

class GraphDocument;

class AttributeEditor : public QWidget {
  Q_OBJECT
 public:
  using PathChooser = ui::PathChooser;  // file_params.hpp

  explicit AttributeEditor(GraphDocument& document, QWidget* parent = nullptr);
  ~AttributeEditor() override;

  void show_node(const QString& name);  // "" shows nothing
  QString node() const { return node_; }
  // A file dialog by default; tests substitute their own.
  void set_path_chooser(PathChooser chooser) { choose_path_ = std::move(chooser); }
  // Asks for a public name (expose, rename); "" cancels. A text dialog by default.
  using NamePrompt = std::function<QString(const QString& question, const QString& current)>;
  void set_name_prompt(NamePrompt prompt) { prompt_name_ = std::move(prompt); }
  // The right-click menu of a parameter's label: Expose... when it is not exposed, else Rename
  // Exposed Name... and Unexpose; each an undoable document edit. The caller owns the menu.
  QMenu* parameter_menu(const QString& param);

  // The widgets of one parameter (null where the kind has none), for tests and tooling.
  struct Row {
    graph::ParamSpec spec;
    QLabel* label = nullptr;
    QCheckBox* check = nullptr;
    QSpinBox* int_spin = nullptr;
    QDoubleSpinBox* double_spin = nullptr;
    QSlider* slider = nullptr;
    bool slider_direct = false;  // Int with a small range: one slider step per value
    QComboBox* combo = nullptr;
    QLineEdit* line = nullptr;
    QToolButton* browse = nullptr;
    QString exposed_as;  // public name when exposed
  };
  const Row* row(const QString& param) const;
  QLineEdit* name_edit() const { return name_edit_; }
  // The Rig Description section under a Load Rig node's parameters (null for other nodes), and
  // its model (ui/rig_description_model.hpp).
  RigDescriptionEditor* rig_description_editor() const { return rig_editor_; }
  RigDescriptionModel& rig_description_model() const { return *rig_model_; }
  // The section's shape picker (a dialog by default); tests substitute their own.
  void set_shape_picker(RigDescriptionEditor::ShapePicker picker);
  QCheckBox* enabled_check() const { return enabled_check_; }

 private:
  void rebuild();
  void refresh(const QString& param);  // one row ("" all) from the model
  void build_row(const graph::ParamSpec& spec, const QString& exposed_as);
  void commit(const QString& param, const graph::ParamValue& value, bool merge = false);
  void commit_text(const QString& param, const QString& text);
  void browse(const QString& param, bool folder);
  graph::NodeId current_id() const;

  GraphDocument& document_;
  QString node_;
  QWidget* body_ = nullptr;
  QFormLayout* form_ = nullptr;
  QLineEdit* name_edit_ = nullptr;
  QLabel* type_label_ = nullptr;
  QCheckBox* enabled_check_ = nullptr;
  std::map<QString, Row> rows_;
  PathChooser choose_path_;
  NamePrompt prompt_name_;
  RigDescriptionModel* rig_model_ = nullptr;  // a child: kept while nodes are selected
  RigDescriptionEditor* rig_editor_ = nullptr;
  RigDescriptionEditor::ShapePicker pick_shapes_;
  bool refreshing_ = false;  // widgets being set from the model: not an edit
};

}  // namespace fg::ui
