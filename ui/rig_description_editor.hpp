// The attribute editor's Rig Description section, shown under a Load Rig node's parameters: a
// view of RigDescriptionModel (ui/rig_description_model.hpp), which holds the file and makes
// every edit (one undo step each, written to the file at once, like any parameter edit).
//   Shapes     one row per rig shape: active, min, max, multiplier, offset (typed in the cells)
//   Exclusive  the file's groups; Add / Edit pick shapes from the rig's, Remove drops one
//   Symmetry   the file's pairs: left and right picked from the rig's shapes, weight typed
//   Effective  what the solve uses: the file's relations and the ARKit/ICT defaults it keeps
// with the "default relations" switch above them, the file's path, and a red line naming the file
// and the problem when the rig or the file cannot be read (editing is off until it is fixed).
#pragma once

#include <QStringList>
#include <QWidget>
#include <functional>

class QCheckBox;
class QLabel;
class QListWidget;
class QPushButton;
class QTableWidget;
class QTableWidgetItem;
class QTabWidget;
class QTreeWidget;

namespace fg::ui {

class RigDescriptionModel;

class RigDescriptionEditor : public QWidget {
  Q_OBJECT
 public:
  // Picks shapes from `shapes` (at least `minimum`, at most `maximum`, 0: no limit), `current`
  // checked to start with; an empty list cancels. A dialog with a filter by default.
  using ShapePicker =
      std::function<QStringList(const QString& title, const QStringList& shapes,
                                const QStringList& current, int minimum, int maximum)>;
  explicit RigDescriptionEditor(RigDescriptionModel& model, QWidget* parent = nullptr);
  void set_shape_picker(ShapePicker picker) { pick_ = std::move(picker); }

  // The widgets, for tests. Shapes columns: kShape, kActive, kMin, kMax, kMultiplier, kOffset.
  enum ShapeColumn { kShape, kActive, kMin, kMax, kMultiplier, kOffset };
  QTableWidget* shapes_table() const { return shapes_; }
  QListWidget* exclusive_list() const { return exclusive_; }
  QTableWidget* symmetry_table() const { return symmetry_; }  // left, right, weight
  QTreeWidget* effective_tree() const { return effective_; }
  QCheckBox* default_relations_check() const { return defaults_check_; }
  QLabel* error_label() const { return error_; }
  QLabel* file_label() const { return file_; }
  QTabWidget* tabs() const { return tabs_; }
  QPushButton* add_exclusive_button() const { return add_exclusive_; }
  QPushButton* remove_exclusive_button() const { return remove_exclusive_; }
  QPushButton* add_symmetry_button() const { return add_symmetry_; }
  QPushButton* remove_symmetry_button() const { return remove_symmetry_; }

 private:
  QWidget* build_shapes_tab();
  QWidget* build_exclusive_tab();
  QWidget* build_symmetry_tab();
  void refresh();  // every widget from the model
  void fill_shapes();
  void fill_exclusive();
  void fill_symmetry();
  void fill_effective();
  void shape_edited(QTableWidgetItem* item);
  void symmetry_edited(int row);
  void pick_exclusive(int index);  // -1 adds a group
  void add_symmetry();
  QStringList shape_list() const;

  RigDescriptionModel& model_;
  ShapePicker pick_;
  QLabel* file_ = nullptr;
  QLabel* error_ = nullptr;
  QCheckBox* defaults_check_ = nullptr;
  QTabWidget* tabs_ = nullptr;
  QTableWidget* shapes_ = nullptr;
  QListWidget* exclusive_ = nullptr;
  QTableWidget* symmetry_ = nullptr;
  QTreeWidget* effective_ = nullptr;
  QPushButton* add_exclusive_ = nullptr;
  QPushButton* remove_exclusive_ = nullptr;
  QPushButton* add_symmetry_ = nullptr;
  QPushButton* remove_symmetry_ = nullptr;
  bool refreshing_ = false;  // widgets being set from the model: not an edit
};

// The default ShapePicker: a dialog listing the shapes as check boxes, with a filter line.
QStringList pick_shapes_with_dialog(const QString& title, const QStringList& shapes,
                                    const QStringList& current, int minimum, int maximum);

}  // namespace fg::ui
