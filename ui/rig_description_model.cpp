#include "ui/rig_description_model.hpp"

#include <algorithm>
#include <exception>

#include "core/io/rig.hpp"
#include "core/io/rig_description.hpp"
#include "nodes/face_nodes.hpp"
#include "ui/file_params.hpp"
#include "ui/graph_document.hpp"

namespace fg::ui {
namespace {

namespace fs = std::filesystem;

const graph::ParamSpec& param_spec(const graph::Node& node, const char* name) {
  return node.params()[static_cast<std::size_t>(node.param_index(name))];
}

}  // namespace

RigDescriptionModel::RigDescriptionModel(GraphDocument& document, QObject* parent)
    : QObject(parent), document_(document) {
  connect(&document_, &GraphDocument::file_written, this, [this](const QString& path) {
    if (!node_.isEmpty() && path == file_) reload();
  });
  connect(&document_, &GraphDocument::param_changed, this, [this](quint64 id, const QString& p) {
    if (node_.isEmpty() || (p != "path" && p != "description")) return;
    if (id == document_.view().find(node_.toStdString())) reload();
  });
}

void RigDescriptionModel::set_node(const QString& node) {
  node_ = node;
  load(false);
}

void RigDescriptionModel::reload() {
  load(true);
}

void RigDescriptionModel::load(bool reread_rig) {
  file_.clear();
  error_.clear();
  file_exists_ = false;
  description_ = {};
  const graph::Graph& g = document_.view();
  const graph::NodeId id = node_.isEmpty() ? graph::kNoNode : g.find(node_.toStdString());
  if (id == graph::kNoNode || g.node(id)->type_info().name != nodes::kLoadRig) {
    node_.clear();
    shapes_.clear();
    rig_path_.clear();
    emit changed();
    return;
  }
  const graph::Node& node = *g.node(id);
  const std::string rig = resolved_path(document_, g, id, param_spec(node, "path")).toStdString();
  const std::string given =
      resolved_path(document_, g, id, param_spec(node, "description")).toStdString();
  if (rig.empty()) {
    error_ = "parameter 'path' is empty: give the rig to describe";
    shapes_.clear();
    rig_path_.clear();
    emit changed();
    return;
  }
  file_ = QString::fromStdString(rig_description_file(rig, given).string());
  try {
    if (reread_rig || rig != rig_path_) {
      rig_path_.clear();  // until read: a failed read leaves no stale shapes behind
      shapes_ = read_rig_geometry(rig).shape_names;
      rig_path_ = rig;
    }
    file_exists_ = fs::exists(file_.toStdString());
    if (file_exists_) description_ = read_rig_description(file_.toStdString(), shapes_);
  } catch (const std::exception& e) {
    error_ = QString::fromUtf8(e.what());
    if (rig_path_.empty()) shapes_.clear();
  }
  emit changed();
}

ShapeRelations RigDescriptionModel::effective() const {
  return resolve_shape_relations(description_, shapes_);
}

RigDescription RigDescriptionModel::defaults() const {
  return default_rig_description(shapes_);
}

ShapeLimit RigDescriptionModel::limit(const std::string& shape) const {
  const auto it = description_.shapes.find(shape);
  return it == description_.shapes.end() ? ShapeLimit{} : it->second;
}

bool RigDescriptionModel::active(const std::string& shape) const {
  const auto& off = description_.inactive;
  return std::find(off.begin(), off.end(), shape) == off.end();
}

bool RigDescriptionModel::refuse(const QString& why) {
  emit document_.edit_failed(why);
  emit changed();  // views drop what was typed
  return false;
}

bool RigDescriptionModel::commit(const RigDescription& after, const QString& what) {
  if (!editable())
    return refuse(error_.isEmpty() ? "no rig description to edit" : "cannot edit: " + error_);
  if (after == description_) return false;
  const std::string text = rig_description_text(after);
  try {
    parse_rig_description(text, file_.toStdString(), shapes_);  // the reader's checks, as saved
  } catch (const std::exception& e) {
    return refuse(QString::fromUtf8(e.what()));
  }
  const QString label = "Rig description: " + what;
  if (!document_.write_node_file(node_, file_, text, label)) {
    emit changed();
    return false;
  }
  return true;
}

bool RigDescriptionModel::set_limit(const std::string& shape, const ShapeLimit& limit) {
  RigDescription after = description_;
  if (limit.is_default())
    after.shapes.erase(shape);
  else
    after.shapes[shape] = limit;
  return commit(after, "limits of " + QString::fromStdString(shape));
}

bool RigDescriptionModel::set_active(const std::string& shape, bool on) {
  RigDescription after = description_;
  auto& off = after.inactive;
  off.erase(std::remove(off.begin(), off.end(), shape), off.end());
  if (!on) off.push_back(shape);
  return commit(after, (on ? "activate " : "deactivate ") + QString::fromStdString(shape));
}

bool RigDescriptionModel::set_default_relations(bool on) {
  RigDescription after = description_;
  after.default_relations = on;
  return commit(after, on ? "default relations on" : "default relations off");
}

bool RigDescriptionModel::add_exclusive(const std::vector<std::string>& group) {
  RigDescription after = description_;
  after.exclusive.push_back(group);
  return commit(after, "add exclusive group");
}

namespace {

// Entry `index` of `list` replaced by `value`, or removed when there is none; false when the index
// is out of range.
template <class T>
bool edit_entry(std::vector<T>& list, int index, const T* value) {
  if (index < 0 || index >= static_cast<int>(list.size())) return false;
  if (value)
    list[static_cast<std::size_t>(index)] = *value;
  else
    list.erase(list.begin() + index);
  return true;
}

}  // namespace

bool RigDescriptionModel::set_exclusive(int index, const std::vector<std::string>& group) {
  RigDescription after = description_;
  return edit_entry(after.exclusive, index, &group) &&
         commit(after, "edit exclusive group " + QString::number(index));
}

bool RigDescriptionModel::remove_exclusive(int index) {
  RigDescription after = description_;
  return edit_entry<std::vector<std::string>>(after.exclusive, index, nullptr) &&
         commit(after, "remove exclusive group " + QString::number(index));
}

bool RigDescriptionModel::add_symmetry(const SymmetryPair& pair) {
  RigDescription after = description_;
  after.symmetry.push_back(pair);
  return commit(after, "add symmetry pair");
}

bool RigDescriptionModel::set_symmetry(int index, const SymmetryPair& pair) {
  RigDescription after = description_;
  return edit_entry(after.symmetry, index, &pair) &&
         commit(after, "edit symmetry pair " + QString::number(index));
}

bool RigDescriptionModel::remove_symmetry(int index) {
  RigDescription after = description_;
  return edit_entry<SymmetryPair>(after.symmetry, index, nullptr) &&
         commit(after, "remove symmetry pair " + QString::number(index));
}

}  // namespace fg::ui
