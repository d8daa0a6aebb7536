#include "ui/rig_description_editor.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QSet>
#include <QTabWidget>
#include <QTableWidget>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <set>
#include <utility>

#include "graph/param.hpp"
#include "ui/rig_description_model.hpp"

namespace fg::ui {
namespace {

QString text_of(double v) {
  return QString::fromStdString(graph::format_real(v));
}

QString qs(const std::string& s) {
  return QString::fromStdString(s);
}

std::vector<std::string> to_std(const QStringList& names) {
  std::vector<std::string> out;
  for (const QString& n : names) out.push_back(n.toStdString());
  return out;
}

QString joined(const std::vector<std::string>& names, const char* separator) {
  QStringList parts;
  for (const std::string& n : names) parts.push_back(qs(n));
  return parts.join(QString::fromUtf8(separator));
}

QTableWidgetItem* read_only_item(const QString& text) {
  auto* item = new QTableWidgetItem(text);
  item->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
  return item;
}

QTreeWidgetItem* section(QTreeWidget* tree, const QString& title, int count) {
  auto* item = new QTreeWidgetItem(tree, {QString("%1 (%2)").arg(title).arg(count)});
  item->setExpanded(true);
  item->setFirstColumnSpanned(true);
  return item;
}

}  // namespace

RigDescriptionEditor::RigDescriptionEditor(RigDescriptionModel& model, QWidget* parent)
    : QWidget(parent), model_(model), pick_(pick_shapes_with_dialog) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* title = new QLabel("<b>Rig Description</b>", this);
  layout->addWidget(title);
  file_ = new QLabel(this);
  file_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  file_->setWordWrap(true);
  layout->addWidget(file_);
  error_ = new QLabel(this);
  error_->setWordWrap(true);
  error_->setStyleSheet("color: #e05050;");
  error_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(error_);
  auto* top = new QHBoxLayout;
  defaults_check_ = new QCheckBox("Default relations (ARKit/ICT)", this);
  defaults_check_->setToolTip(
      "Also use the default relations for ARKit/ICT names: eyeBlink/eyeWide and "
      "mouthSmile/mouthFrown exclusive per side, jawLeft/jawRight, mouthLeft/mouthRight, and "
      "every left/right pair symmetric (weight 1). Entries of the file for the same shapes win.");
  connect(defaults_check_, &QCheckBox::toggled, this, [this](bool on) {
    if (!refreshing_) model_.set_default_relations(on);
  });
  top->addWidget(defaults_check_, 1);
  auto* reload = new QPushButton("Reload", this);
  reload->setToolTip("Read the rig and the description file again");
  connect(reload, &QPushButton::clicked, this, [this] { model_.reload(); });
  top->addWidget(reload);
  layout->addLayout(top);

  tabs_ = new QTabWidget(this);
  tabs_->addTab(build_shapes_tab(), "Shapes");
  tabs_->addTab(build_exclusive_tab(), "Exclusive");
  tabs_->addTab(build_symmetry_tab(), "Symmetry");
  effective_ = new QTreeWidget(this);
  effective_->setColumnCount(3);
  effective_->setHeaderLabels({"Relation", "From", "Value"});
  effective_->setToolTip("What the solve uses: the file's relations and the defaults it keeps");
  tabs_->addTab(effective_, "Effective");
  tabs_->setMinimumHeight(320);
  layout->addWidget(tabs_, 1);

  // Queued: an edit's refresh must not replace the cell or combo box whose signal made it.
  connect(&model_, &RigDescriptionModel::changed, this, &RigDescriptionEditor::refresh,
          Qt::QueuedConnection);
  refresh();
}

QWidget* RigDescriptionEditor::build_shapes_tab() {
  shapes_ = new QTableWidget(0, 6, this);
  shapes_->setHorizontalHeaderLabels({"Shape", "Active", "Min", "Max", "Multiplier", "Offset"});
  shapes_->horizontalHeader()->setSectionResizeMode(kShape, QHeaderView::Stretch);
  shapes_->verticalHeader()->hide();
  shapes_->setToolTip(
      "The output weight is multiplier·w + offset, kept within [min, max] by the solve. "
      "An inactive shape is held at its rest value.");
  connect(shapes_, &QTableWidget::itemChanged, this,
          [this](QTableWidgetItem* item) { shape_edited(item); });
  return shapes_;
}

QWidget* RigDescriptionEditor::build_exclusive_tab() {
  auto* box = new QWidget(this);
  auto* layout = new QVBoxLayout(box);
  exclusive_ = new QListWidget(box);
  exclusive_->setToolTip("At most one shape of a group is above 0. Double-click to edit.");
  connect(exclusive_, &QListWidget::itemDoubleClicked, this,
          [this](QListWidgetItem* item) { pick_exclusive(exclusive_->row(item)); });
  layout->addWidget(exclusive_, 1);
  auto* buttons = new QHBoxLayout;
  add_exclusive_ = new QPushButton("Add...", box);
  connect(add_exclusive_, &QPushButton::clicked, this, [this] { pick_exclusive(-1); });
  auto* edit = new QPushButton("Edit...", box);
  connect(edit, &QPushButton::clicked, this, [this] {
    if (exclusive_->currentRow() >= 0) pick_exclusive(exclusive_->currentRow());
  });
  remove_exclusive_ = new QPushButton("Remove", box);
  connect(remove_exclusive_, &QPushButton::clicked, this, [this] {
    if (exclusive_->currentRow() >= 0) model_.remove_exclusive(exclusive_->currentRow());
  });
  buttons->addWidget(add_exclusive_);
  buttons->addWidget(edit);
  buttons->addWidget(remove_exclusive_);
  buttons->addStretch(1);
  layout->addLayout(buttons);
  return box;
}

QWidget* RigDescriptionEditor::build_symmetry_tab() {
  auto* box = new QWidget(this);
  auto* layout = new QVBoxLayout(box);
  symmetry_ = new QTableWidget(0, 3, box);
  symmetry_->setHorizontalHeaderLabels({"Left", "Right", "Weight"});
  symmetry_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  symmetry_->verticalHeader()->hide();
  symmetry_->setToolTip(
      "A soft pull of the two weights together: ½·s·weight·(w_left − w_right)², s the solve's "
      "symmetry strength");
  connect(symmetry_, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* item) {
    if (!refreshing_) symmetry_edited(item->row());
  });
  layout->addWidget(symmetry_, 1);
  auto* buttons = new QHBoxLayout;
  add_symmetry_ = new QPushButton("Add...", box);
  connect(add_symmetry_, &QPushButton::clicked, this, [this] { add_symmetry(); });
  remove_symmetry_ = new QPushButton("Remove", box);
  connect(remove_symmetry_, &QPushButton::clicked, this, [this] {
    if (symmetry_->currentRow() >= 0) model_.remove_symmetry(symmetry_->currentRow());
  });
  buttons->addWidget(add_symmetry_);
  buttons->addWidget(remove_symmetry_);
  buttons->addStretch(1);
  layout->addLayout(buttons);
  return box;
}

QStringList RigDescriptionEditor::shape_list() const {
  QStringList out;
  for (const std::string& n : model_.shape_names()) out.push_back(qs(n));
  return out;
}

void RigDescriptionEditor::refresh() {
  refreshing_ = true;
  const bool exists = model_.file_exists();
  file_->setText(model_.file().isEmpty() ? QString()
                 : exists                ? model_.file()
                                         : model_.file() + "  (not written yet)");
  error_->setText(model_.error());
  error_->setVisible(!model_.error().isEmpty());
  defaults_check_->setChecked(model_.description().default_relations);
  fill_shapes();
  fill_exclusive();
  fill_symmetry();
  fill_effective();
  const bool editable = model_.editable();
  for (QWidget* w :
       std::initializer_list<QWidget*>{defaults_check_, shapes_, add_exclusive_, remove_exclusive_,
                                       exclusive_, symmetry_, add_symmetry_, remove_symmetry_})
    w->setEnabled(editable);
  refreshing_ = false;
}

void RigDescriptionEditor::fill_shapes() {
  const auto& names = model_.shape_names();
  shapes_->setRowCount(static_cast<int>(names.size()));
  for (int r = 0; r < static_cast<int>(names.size()); ++r) {
    const std::string& name = names[static_cast<std::size_t>(r)];
    const ShapeLimit l = model_.limit(name);
    shapes_->setItem(r, kShape, read_only_item(qs(name)));
    auto* active = new QTableWidgetItem;
    active->setFlags(Qt::ItemIsEnabled | Qt::ItemIsUserCheckable | Qt::ItemIsSelectable);
    active->setCheckState(model_.active(name) ? Qt::Checked : Qt::Unchecked);
    shapes_->setItem(r, kActive, active);
    const double values[] = {l.min, l.max, l.multiplier, l.offset};
    for (int c = kMin; c <= kOffset; ++c) {
      auto* item = new QTableWidgetItem(text_of(values[c - kMin]));
      item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      shapes_->setItem(r, c, item);
    }
  }
}

void RigDescriptionEditor::fill_exclusive() {
  exclusive_->clear();
  for (const auto& group : model_.description().exclusive)
    exclusive_->addItem(joined(group, " \u00b7 "));
}

void RigDescriptionEditor::fill_symmetry() {
  const auto& pairs = model_.description().symmetry;
  symmetry_->setRowCount(static_cast<int>(pairs.size()));
  const QStringList shapes = shape_list();
  for (int r = 0; r < static_cast<int>(pairs.size()); ++r) {
    const SymmetryPair& p = pairs[static_cast<std::size_t>(r)];
    for (int c = 0; c < 2; ++c) {
      auto* combo = new QComboBox(symmetry_);
      combo->addItems(shapes);
      combo->setCurrentText(qs(c == 0 ? p.left : p.right));
      connect(combo, &QComboBox::currentTextChanged, this, [this, r] {
        if (!refreshing_) symmetry_edited(r);
      });
      symmetry_->setCellWidget(r, c, combo);
    }
    symmetry_->setItem(r, 2, new QTableWidgetItem(text_of(p.weight)));
  }
}

void RigDescriptionEditor::fill_effective() {
  effective_->clear();
  const ShapeRelations rel = model_.effective();
  const auto& names = model_.shape_names();
  const auto name = [&](int k) { return qs(names[static_cast<std::size_t>(k)]); };
  // Which resolved relations the file names (the rest come from the defaults).
  const RigDescription& file = model_.description();
  std::set<std::vector<int>> file_groups;
  std::set<std::pair<int, int>> file_pairs;
  {
    RigDescription explicit_only = file;
    explicit_only.default_relations = false;
    const ShapeRelations own = resolve_shape_relations(explicit_only, names);
    file_groups.insert(own.exclusive.begin(), own.exclusive.end());
    for (const auto& s : own.symmetry)
      file_pairs.insert({std::min(s.left, s.right), std::max(s.left, s.right)});
  }
  QTreeWidgetItem* groups = section(effective_, "Exclusive groups", int(rel.exclusive.size()));
  for (const std::vector<int>& g : rel.exclusive) {
    QStringList members;
    for (int k : g) members.push_back(name(k));
    new QTreeWidgetItem(groups, {members.join(QString::fromUtf8(" \u00b7 ")),
                                 file_groups.count(g) ? "file" : "default"});
  }
  QTreeWidgetItem* pairs = section(effective_, "Symmetry pairs", int(rel.symmetry.size()));
  for (const auto& s : rel.symmetry) {
    const bool own = file_pairs.count({std::min(s.left, s.right), std::max(s.left, s.right)});
    new QTreeWidgetItem(pairs, {name(s.left) + QString::fromUtf8(" \u2194 ") + name(s.right),
                                own ? "file" : "default", "weight " + text_of(s.weight)});
  }
  std::vector<int> limited, inactive;
  for (int k = 0; k < rel.size(); ++k) {
    if (!rel.active[static_cast<std::size_t>(k)]) inactive.push_back(k);
    if (rel.lower[k] != 0 || rel.upper[k] != 1 || rel.multiplier[k] != 1 || rel.offset[k] != 0)
      limited.push_back(k);
  }
  QTreeWidgetItem* limits = section(effective_, "Limits and gains", int(limited.size()));
  for (int k : limited)
    new QTreeWidgetItem(
        limits, {name(k), "file",
                 QString("[%1, %2]  \u00d7%3  %4%5")
                     .arg(text_of(rel.lower[k]), text_of(rel.upper[k]), text_of(rel.multiplier[k]),
                          rel.offset[k] < 0 ? "" : "+", text_of(rel.offset[k]))});
  QTreeWidgetItem* off = section(effective_, "Inactive", int(inactive.size()));
  for (int k : inactive) new QTreeWidgetItem(off, {name(k), "file"});
  effective_->resizeColumnToContents(0);
}

void RigDescriptionEditor::shape_edited(QTableWidgetItem* item) {
  if (refreshing_) return;
  const int r = item->row();
  const std::string name = model_.shape_names().at(static_cast<std::size_t>(r));
  if (item->column() == kActive) {
    model_.set_active(name, item->checkState() == Qt::Checked);
    return;
  }
  bool ok = false;
  const double v = item->text().trimmed().toDouble(&ok);
  ShapeLimit l = model_.limit(name);
  double* fields[] = {&l.min, &l.max, &l.multiplier, &l.offset};
  if (!ok || item->column() < kMin) {
    emit model_.changed();  // not a number: the view shows the model's value again
    return;
  }
  *fields[item->column() - kMin] = v;
  model_.set_limit(name, l);  // a refusal refreshes the view from the model
}

void RigDescriptionEditor::symmetry_edited(int row) {
  const auto* left = qobject_cast<QComboBox*>(symmetry_->cellWidget(row, 0));
  const auto* right = qobject_cast<QComboBox*>(symmetry_->cellWidget(row, 1));
  const QTableWidgetItem* weight = symmetry_->item(row, 2);
  if (!left || !right || !weight) return;
  bool ok = false;
  SymmetryPair p{left->currentText().toStdString(), right->currentText().toStdString(),
                 weight->text().trimmed().toDouble(&ok)};
  if (!ok) {
    emit model_.changed();
    return;
  }
  model_.set_symmetry(row, p);
}

void RigDescriptionEditor::pick_exclusive(int index) {
  QStringList current;
  if (index >= 0)
    for (const std::string& n : model_.description().exclusive.at(static_cast<std::size_t>(index)))
      current.push_back(qs(n));
  const QStringList chosen = pick_(index < 0 ? "Add an exclusive group" : "Edit exclusive group",
                                   shape_list(), current, 2, 0);
  if (chosen.isEmpty()) return;
  if (index < 0)
    model_.add_exclusive(to_std(chosen));
  else
    model_.set_exclusive(index, to_std(chosen));
}

void RigDescriptionEditor::add_symmetry() {
  const QStringList chosen =
      pick_("Add a symmetry pair (left, then right)", shape_list(), {}, 2, 2);
  if (chosen.size() != 2) return;
  model_.add_symmetry({chosen[0].toStdString(), chosen[1].toStdString(), 1.0});
}

QStringList pick_shapes_with_dialog(const QString& title, const QStringList& shapes,
                                    const QStringList& current, int minimum, int maximum) {
  QDialog dialog;
  dialog.setWindowTitle(title);
  auto* layout = new QVBoxLayout(&dialog);
  auto* filter = new QLineEdit(&dialog);
  filter->setPlaceholderText("Filter shapes");
  layout->addWidget(filter);
  auto* list = new QListWidget(&dialog);
  for (const QString& s : shapes) {
    auto* item = new QListWidgetItem(s, list);
    item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
    item->setCheckState(current.contains(s) ? Qt::Checked : Qt::Unchecked);
  }
  layout->addWidget(list, 1);
  QObject::connect(filter, &QLineEdit::textChanged, list, [list](const QString& text) {
    for (int i = 0; i < list->count(); ++i)
      list->item(i)->setHidden(!list->item(i)->text().contains(text, Qt::CaseInsensitive));
  });
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
  layout->addWidget(buttons);
  QObject::connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  QObject::connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  // Checked order is the order of checking: a symmetry pair's left is checked first.
  QStringList order = current;
  QObject::connect(list, &QListWidget::itemChanged, &dialog, [&order](QListWidgetItem* item) {
    order.removeAll(item->text());
    if (item->checkState() == Qt::Checked) order.push_back(item->text());
  });
  const auto count_ok = [&] {
    const int n = static_cast<int>(order.size());
    return n >= minimum && (maximum == 0 || n <= maximum);
  };
  buttons->button(QDialogButtonBox::Ok)->setEnabled(count_ok());
  QObject::connect(list, &QListWidget::itemChanged, &dialog,
                   [&] { buttons->button(QDialogButtonBox::Ok)->setEnabled(count_ok()); });
  if (dialog.exec() != QDialog::Accepted) return {};
  return order;
}

}  // namespace fg::ui
