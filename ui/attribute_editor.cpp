#include "ui/attribute_editor.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QScrollArea>
#include <QSlider>
#include <QSpinBox>
#include <QToolButton>
#include <QVBoxLayout>
#include <QValidator>
#include <climits>
#include <cmath>
#include <limits>

#include "graph/error.hpp"
#include "nodes/face_nodes.hpp"
#include "ui/file_params.hpp"
#include "ui/graph_document.hpp"
#include "ui/rig_description_model.hpp"

namespace fg::ui {
namespace {

constexpr int kSliderSteps = 1000;

QString number_text(double v) {
  return QString::fromStdString(graph::format_real(v));
}

QString doubles_text(const std::vector<double>& values) {
  QStringList parts;
  for (double v : values) parts.push_back(number_text(v));
  return parts.join(", ");
}

// A spin box that shows numbers as typed: the shortest text that reads back as the value (0.1,
// 1e-06), not a fixed count of decimals, and that keeps every digit typed (QDoubleSpinBox rounds
// values to its decimals, so they are set to the most it allows).
class NumberSpinBox final : public QDoubleSpinBox {
 public:
  explicit NumberSpinBox(QWidget* parent) : QDoubleSpinBox(parent) {
    setDecimals(std::numeric_limits<double>::max_exponent10 +
                std::numeric_limits<double>::digits10);
  }
  QString textFromValue(double value) const override { return number_text(value); }
  double valueFromText(const QString& text) const override { return text.trimmed().toDouble(); }
  // Steps land on round numbers: 0.1 + 0.02 is 0.12, not 0.12000000000000001.
  void stepBy(int steps) override {
    const double stepped = value() + steps * singleStep();
    setValue(QString::number(stepped, 'g', std::numeric_limits<double>::digits10).toDouble());
    selectAll();
  }
  QValidator::State validate(QString& text, int&) const override {
    const QString t = text.trimmed();
    if (t.isEmpty() || t == "-" || t == "+" || t == "." || t.endsWith('e') || t.endsWith('E') ||
        t.endsWith("e-") || t.endsWith("e+"))
      return QValidator::Intermediate;
    bool ok = false;
    const double v = t.toDouble(&ok);
    if (!ok) return QValidator::Invalid;
    return v >= minimum() && v <= maximum() ? QValidator::Acceptable : QValidator::Intermediate;
  }
};

int to_slider(const graph::ParamSpec& spec, double value) {
  return static_cast<int>(
      std::lround((value - *spec.min) / (*spec.max - *spec.min) * kSliderSteps));
}

double from_slider(const graph::ParamSpec& spec, int position) {
  return *spec.min + (*spec.max - *spec.min) * position / kSliderSteps;
}

QString default_prompt_name(const QString& question, const QString& current) {
  return QInputDialog::getText(nullptr, "Exposed parameter", question, QLineEdit::Normal, current);
}

}  // namespace

AttributeEditor::AttributeEditor(GraphDocument& document, QWidget* parent)
    : QWidget(parent),
      document_(document),
      choose_path_(choose_path_with_dialog),
      prompt_name_(default_prompt_name),
      rig_model_(new RigDescriptionModel(document, this)),
      pick_shapes_(pick_shapes_with_dialog) {
  auto* outer = new QVBoxLayout(this);
  outer->setContentsMargins(0, 0, 0, 0);
  auto* scroll = new QScrollArea(this);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  outer->addWidget(scroll);
  body_ = new QWidget(scroll);
  scroll->setWidget(body_);
  form_ = new QFormLayout(body_);
  form_->setLabelAlignment(Qt::AlignRight);
  form_->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);

  connect(&document_, &GraphDocument::graph_reset, this, [this] { rebuild(); });
  connect(&document_, &GraphDocument::exposed_changed, this, [this] { rebuild(); });
  connect(&document_, &GraphDocument::node_replaced, this, [this](quint64 id) {
    if (id == current_id()) rebuild();  // an edited group: maybe other parameters
  });
  connect(&document_, &GraphDocument::node_removed, this, [this] {
    if (!node_.isEmpty() && current_id() == graph::kNoNode) show_node({});
  });
  connect(&document_, &GraphDocument::node_renamed, this, [this](quint64 id) {
    // The shown node is known by name: if that name is gone, the renamed node was ours.
    if (!name_edit_ || current_id() != graph::kNoNode) return;
    node_ = QString::fromStdString(document_.view().name(id));
    if (rig_editor_) rig_model_->set_node(node_);
    refreshing_ = true;
    name_edit_->setText(node_);
    refreshing_ = false;
  });
  connect(&document_, &GraphDocument::param_changed, this, [this](quint64 id, const QString& p) {
    if (id != current_id()) return;
    if (p == "enabled" && enabled_check_) {
      refreshing_ = true;
      enabled_check_->setChecked(document_.view().enabled(id));
      refreshing_ = false;
    } else {
      refresh(p);
    }
  });
  rebuild();
}

AttributeEditor::~AttributeEditor() = default;

graph::NodeId AttributeEditor::current_id() const {
  return node_.isEmpty() ? graph::kNoNode : document_.view().find(node_.toStdString());
}

const AttributeEditor::Row* AttributeEditor::row(const QString& param) const {
  auto it = rows_.find(param);
  return it == rows_.end() ? nullptr : &it->second;
}

void AttributeEditor::show_node(const QString& name) {
  node_ = name;
  rebuild();
}

void AttributeEditor::set_shape_picker(RigDescriptionEditor::ShapePicker picker) {
  pick_shapes_ = std::move(picker);
  if (rig_editor_) rig_editor_->set_shape_picker(pick_shapes_);
}

void AttributeEditor::rebuild() {
  rows_.clear();
  rig_editor_ = nullptr;
  name_edit_ = nullptr;
  type_label_ = nullptr;
  enabled_check_ = nullptr;
  while (form_->rowCount() > 0) form_->removeRow(0);
  const graph::NodeId id = current_id();
  if (id == graph::kNoNode) {
    node_.clear();
    rig_model_->set_node({});
    return;
  }
  const graph::Graph& g = document_.view();
  const auto node = g.node(id);

  name_edit_ = new QLineEdit(node_, body_);
  connect(name_edit_, &QLineEdit::editingFinished, this, [this] {
    if (refreshing_ || name_edit_->text() == node_) return;
    const QString old = node_, wanted = name_edit_->text();
    if (document_.rename_node(old, wanted))
      node_ = wanted;
    else
      name_edit_->setText(old);
  });
  form_->addRow("Name", name_edit_);
  type_label_ = new QLabel(QString::fromStdString(node->type_info().name), body_);
  type_label_->setToolTip(QString::fromStdString(node->type_info().doc));
  form_->addRow("Type", type_label_);
  enabled_check_ = new QCheckBox("Enabled", body_);
  enabled_check_->setChecked(g.enabled(id));
  enabled_check_->setEnabled(node->pass_through().has_value());
  enabled_check_->setToolTip(node->pass_through()
                                 ? "Off bypasses the node (its input passes through)"
                                 : "This node type cannot be bypassed");
  connect(enabled_check_, &QCheckBox::toggled, this, [this](bool on) {
    if (!refreshing_ && !document_.set_enabled(node_, on)) refresh({});
  });
  form_->addRow("", enabled_check_);

  std::map<std::string, std::string> exposed;  // param -> public name
  for (const graph::ExposedParam& e : g.exposed())
    if (e.node == id) exposed[e.param] = e.name;
  for (const graph::ParamSpec& spec : node->params()) {
    auto it = exposed.find(spec.name);
    build_row(spec, it == exposed.end() ? QString() : QString::fromStdString(it->second));
  }
  const bool is_rig = node->type_info().name == nodes::kLoadRig;
  rig_model_->set_node(is_rig ? node_ : QString());
  if (is_rig) {
    rig_editor_ = new RigDescriptionEditor(*rig_model_, body_);
    rig_editor_->set_shape_picker(pick_shapes_);
    form_->addRow(rig_editor_);
  }
  refresh({});
}

void AttributeEditor::build_row(const graph::ParamSpec& spec, const QString& exposed_as) {
  const QString param = QString::fromStdString(spec.name);
  Row row;
  row.spec = spec;
  row.exposed_as = exposed_as;
  QString tip = QString::fromStdString(spec.doc);
  if (spec.min && spec.max)
    tip += QString("\nrange %1 .. %2").arg(number_text(*spec.min), number_text(*spec.max));
  if (!exposed_as.isEmpty()) tip += "\nexposed as '" + exposed_as + "'";
  row.label =
      new QLabel(exposed_as.isEmpty() ? param : QString::fromUtf8("\u25C6 ") + param, body_);
  row.label->setToolTip(tip.trimmed());
  row.label->setContextMenuPolicy(Qt::CustomContextMenu);
  connect(row.label, &QLabel::customContextMenuRequested, this, [this, param](QPoint at) {
    const Row* r = this->row(param);
    if (!r) return;
    QMenu* menu = parameter_menu(param);
    menu->setAttribute(Qt::WA_DeleteOnClose);
    menu->popup(r->label->mapToGlobal(at));
  });
  if (!exposed_as.isEmpty()) row.label->setStyleSheet("color: #e0b050; font-weight: bold;");

  QWidget* field = nullptr;
  const bool ranged = spec.min && spec.max && *spec.max > *spec.min;
  switch (spec.kind) {
    case graph::ParamKind::Bool: {
      row.check = new QCheckBox(body_);
      connect(row.check, &QCheckBox::toggled, this, [this, param](bool on) { commit(param, on); });
      field = row.check;
      break;
    }
    case graph::ParamKind::Int:
    case graph::ParamKind::Double: {
      auto* box = new QWidget(body_);
      auto* layout = new QHBoxLayout(box);
      layout->setContentsMargins(0, 0, 0, 0);
      const bool is_int = spec.kind == graph::ParamKind::Int;
      if (is_int) {
        row.int_spin = new QSpinBox(box);
        row.int_spin->setRange(
            spec.min ? static_cast<int>(std::max(*spec.min, double(INT_MIN))) : INT_MIN,
            spec.max ? static_cast<int>(std::min(*spec.max, double(INT_MAX))) : INT_MAX);
        row.int_spin->setKeyboardTracking(false);  // one edit per Enter, not per keystroke
        connect(row.int_spin, &QSpinBox::valueChanged, this,
                [this, param](int v) { commit(param, std::int64_t{v}); });
        layout->addWidget(row.int_spin);
      } else {
        row.double_spin = new NumberSpinBox(box);
        row.double_spin->setRange(spec.min.value_or(-1e12), spec.max.value_or(1e12));
        row.double_spin->setSingleStep(ranged ? (*spec.max - *spec.min) / 100 : 0.1);
        row.double_spin->setKeyboardTracking(false);
        connect(row.double_spin, &QDoubleSpinBox::valueChanged, this,
                [this, param](double v) { commit(param, v); });
        layout->addWidget(row.double_spin);
      }
      if (ranged) {
        row.slider = new QSlider(Qt::Horizontal, box);
        const bool direct = is_int && *spec.max - *spec.min <= kSliderSteps;
        row.slider_direct = direct;
        row.slider->setRange(direct ? static_cast<int>(*spec.min) : 0,
                             direct ? static_cast<int>(*spec.max) : kSliderSteps);
        connect(row.slider, &QSlider::valueChanged, this, [this, param, direct](int position) {
          const Row& r = rows_.at(param);
          // A drag is one undo step: moves while the slider is held merge.
          const bool merge = r.slider->isSliderDown();
          if (r.spec.kind == graph::ParamKind::Int)
            commit(
                param,
                std::int64_t{direct ? position
                                    : static_cast<int>(std::lround(from_slider(r.spec, position)))},
                merge);
          else
            commit(param, from_slider(r.spec, position), merge);
        });
        layout->addWidget(row.slider, 1);
      }
      field = box;
      break;
    }
    case graph::ParamKind::Enum: {
      row.combo = new QComboBox(body_);
      for (const std::string& c : spec.choices) row.combo->addItem(QString::fromStdString(c));
      connect(row.combo, &QComboBox::currentTextChanged, this,
              [this, param](const QString& text) { commit(param, text.toStdString()); });
      field = row.combo;
      break;
    }
    case graph::ParamKind::String:
    case graph::ParamKind::Doubles: {
      row.line = new QLineEdit(body_);
      connect(row.line, &QLineEdit::editingFinished, this,
              [this, param] { commit_text(param, rows_.at(param).line->text()); });
      field = row.line;
      break;
    }
    case graph::ParamKind::Path: {
      auto* box = new QWidget(body_);
      auto* layout = new QHBoxLayout(box);
      layout->setContentsMargins(0, 0, 0, 0);
      row.line = new QLineEdit(box);
      connect(row.line, &QLineEdit::editingFinished, this,
              [this, param] { commit_text(param, rows_.at(param).line->text()); });
      row.browse = new QToolButton(box);
      row.browse->setText(QString::fromUtf8("\u2026"));
      row.browse->setToolTip("Browse");
      const bool folder_too = allows_folder(spec);
      if (folder_too) {
        auto* menu = new QMenu(row.browse);
        menu->addAction("File...", this, [this, param] { browse(param, false); });
        menu->addAction("Folder...", this, [this, param] { browse(param, true); });
        row.browse->setMenu(menu);
        row.browse->setPopupMode(QToolButton::InstantPopup);
      } else {
        connect(row.browse, &QToolButton::clicked, this, [this, param] { browse(param, false); });
      }
      layout->addWidget(row.line, 1);
      layout->addWidget(row.browse);
      field = box;
      break;
    }
  }
  field->setToolTip(tip.trimmed());
  form_->addRow(row.label, field);
  rows_.emplace(param, std::move(row));
}

void AttributeEditor::refresh(const QString& param) {
  const graph::NodeId id = current_id();
  if (id == graph::kNoNode) return;
  refreshing_ = true;
  if (param.isEmpty() && enabled_check_) enabled_check_->setChecked(document_.view().enabled(id));
  for (auto& [name, row] : rows_) {
    if (!param.isEmpty() && name != param) continue;
    const graph::ParamValue value = document_.view_param(id, row.spec.name);
    switch (row.spec.kind) {
      case graph::ParamKind::Bool:
        row.check->setChecked(std::get<bool>(value));
        break;
      case graph::ParamKind::Int: {
        const auto v = std::get<std::int64_t>(value);
        row.int_spin->setValue(static_cast<int>(v));
        if (row.slider)
          row.slider->setValue(row.slider_direct ? static_cast<int>(v)
                                                 : to_slider(row.spec, static_cast<double>(v)));
        break;
      }
      case graph::ParamKind::Double: {
        const double v = std::get<double>(value);
        row.double_spin->setValue(v);
        if (row.slider && !row.slider->isSliderDown()) row.slider->setValue(to_slider(row.spec, v));
        break;
      }
      case graph::ParamKind::Enum:
        row.combo->setCurrentText(QString::fromStdString(std::get<std::string>(value)));
        break;
      case graph::ParamKind::String:
      case graph::ParamKind::Path:
        row.line->setText(QString::fromStdString(std::get<std::string>(value)));
        break;
      case graph::ParamKind::Doubles:
        row.line->setText(doubles_text(std::get<std::vector<double>>(value)));
        break;
    }
  }
  refreshing_ = false;
}

void AttributeEditor::commit(const QString& param, const graph::ParamValue& value, bool merge) {
  if (refreshing_ || node_.isEmpty()) return;
  const graph::NodeId id = current_id();
  if (id == graph::kNoNode) return;
  if (document_.view_param(id, param.toStdString()) == value) return;
  // A refused value (the document logs why) snaps the widget back to the model.
  if (!document_.set_param(node_, param, value, merge)) refresh(param);
}

void AttributeEditor::commit_text(const QString& param, const QString& text) {
  const Row& row = rows_.at(param);
  graph::ParamValue value;
  try {
    value =
        graph::parse_param(row.spec, text.toStdString(),
                           "node '" + node_.toStdString() + "' parameter '" + row.spec.name + "'");
  } catch (const std::exception& e) {
    emit document_.edit_failed(QString::fromUtf8(e.what()));
    refresh(param);
    return;
  }
  commit(param, value);
}

QMenu* AttributeEditor::parameter_menu(const QString& param) {
  auto* menu = new QMenu(this);
  const Row* r = row(param);
  if (!r) return menu;
  const QString node = node_, exposed = r->exposed_as;
  if (exposed.isEmpty()) {
    menu->addAction("Expose...", this, [this, node, param] {
      const QString name = prompt_name_("Expose " + node + "." + param + " as", param);
      if (!name.isEmpty()) document_.expose_param(node, param, name);
    });
  } else {
    menu->addAction("Rename Exposed Name...", this, [this, exposed] {
      const QString name = prompt_name_("Rename the exposed '" + exposed + "' to", exposed);
      if (!name.isEmpty() && name != exposed) document_.rename_exposed(exposed, name);
    });
    menu->addAction("Unexpose", this, [this, exposed] { document_.unexpose_param(exposed); });
  }
  return menu;
}

void AttributeEditor::browse(const QString& param, bool folder) {
  const Row& row = rows_.at(param);
  const QString chosen = choose_path_(row.spec, row.line->text(), folder);
  if (chosen.isEmpty()) return;
  commit(param, chosen.toStdString());
}

}  // namespace fg::ui
