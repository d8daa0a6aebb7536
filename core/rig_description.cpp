#include "core/rig_description.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/io_json.hpp"

namespace fg {
namespace {

using nlohmann::json;

std::string lower_first(std::string s) {
  if (!s.empty()) s[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(s[0])));
  return s;
}

// Index of the shape spelled `name` up to the case of its first letter (ARKit exports differ:
// "eyeBlinkLeft", "EyeBlinkLeft"), or -1.
int find_spelling(const std::vector<std::string>& names, const std::string& name) {
  for (size_t k = 0; k < names.size(); ++k)
    if (lower_first(names[k]) == lower_first(name)) return static_cast<int>(k);
  return -1;
}

int find_exact(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

// The other side of a left/right name ("browDown_L" → "browDown_R", "eyeBlinkLeft" →
// "eyeBlinkRight"), or "" when `name` names no left side.
std::string right_of_left(const std::string& name) {
  auto ends = [&](const std::string& s) {
    return name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0;
  };
  if (ends("_L")) return name.substr(0, name.size() - 2) + "_R";
  if (ends("Left")) return name.substr(0, name.size() - 4) + "Right";
  return "";
}

// The default exclusive pairs: {base names, with "#" where the side goes}.
// clang-format off
const std::vector<std::pair<std::string, std::string>> kDefaultExclusive = {
    {"eyeBlink#", "eyeWide#"},
    {"mouthSmile#", "mouthFrown#"},
    {"jawLeft", "jawRight"},
    {"mouthLeft", "mouthRight"},
};
// clang-format on

// The spellings of a default name: ICT "_L"/"_R" and ARKit "Left"/"Right" for sided names.
std::vector<std::string> spellings(const std::string& pattern, bool left) {
  const size_t at = pattern.find('#');
  if (at == std::string::npos) return {pattern};
  const std::string stem = pattern.substr(0, at);
  return {stem + (left ? "_L" : "_R"), stem + (left ? "Left" : "Right")};
}

int find_any_spelling(const std::vector<std::string>& names,
                      const std::vector<std::string>& candidates) {
  for (const std::string& c : candidates)
    if (const int k = find_spelling(names, c); k >= 0) return k;
  return -1;
}

// ---- reading --------------------------------------------------------------------------------

struct Reader {
  const std::filesystem::path& path;
  const std::vector<std::string>& shape_names;

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path.string() + ": " + what);
  }

  std::string shape_name(const json& value, const std::string& where) const {
    if (!value.is_string()) fail(where + " must be a shape name (a string), not " + value.dump());
    const std::string name = value.get<std::string>();
    if (find_exact(shape_names, name) < 0)
      fail(where + " names shape '" + name + "', which the rig does not have");
    return name;
  }

  double number(const json& object, const char* key, double fallback,
                const std::string& where) const {
    const auto it = object.find(key);
    if (it == object.end()) return fallback;
    if (!it->is_number() || !std::isfinite(it->get<double>()))
      fail(where + ": \"" + key + "\" must be a finite number, not " + it->dump());
    return it->get<double>();
  }

  void only_keys(const json& object, std::initializer_list<const char*> keys,
                 const std::string& where) const {
    for (const auto& item : object.items()) {
      // A named local, not a structured binding: clang 14's lambdas cannot capture bindings.
      const std::string& key = item.key();
      if (std::none_of(keys.begin(), keys.end(), [&](const char* k) { return key == k; })) {
        std::string known;
        for (const char* k : keys) {
          if (!known.empty()) known += ", ";
          known += k;
        }
        fail(where + " has an unknown key \"" + key + "\" (known: " + known + ")");
      }
    }
  }

  RigDescription read(const json& root) const {
    if (!root.is_object()) fail("a rig description must be a JSON object");
    only_keys(root, {"shapes", "exclusive", "symmetry", "inactive", "default_relations"},
              "the rig description");
    RigDescription d;
    if (const auto it = root.find("default_relations"); it != root.end()) {
      if (!it->is_boolean()) fail("\"default_relations\" must be true or false");
      d.default_relations = it->get<bool>();
    }
    if (const auto it = root.find("shapes"); it != root.end()) {
      if (!it->is_object()) fail("\"shapes\" must be an object {shape name: {min, max, ...}}");
      for (const auto& [name, entry] : it->items()) {
        const std::string where = "shape '" + name + "'";
        shape_name(json(name), "\"shapes\"");
        if (!entry.is_object()) fail(where + " must be an object {min, max, multiplier, offset}");
        only_keys(entry, {"min", "max", "multiplier", "offset"}, where);
        ShapeLimit l;
        l.min = number(entry, "min", l.min, where);
        l.max = number(entry, "max", l.max, where);
        l.multiplier = number(entry, "multiplier", l.multiplier, where);
        l.offset = number(entry, "offset", l.offset, where);
        if (l.min > l.max) {
          std::ostringstream msg;
          msg << where << ": min " << l.min << " is above max " << l.max;
          fail(msg.str());
        }
        if (l.multiplier == 0.0) fail(where + ": \"multiplier\" must not be 0");
        d.shapes[name] = l;
      }
    }
    if (const auto it = root.find("exclusive"); it != root.end()) {
      if (!it->is_array()) fail("\"exclusive\" must be an array of groups of shape names");
      for (size_t g = 0; g < it->size(); ++g) {
        const json& group = (*it)[g];
        const std::string where = "exclusive group " + std::to_string(g);
        if (!group.is_array() || group.size() < 2)
          fail(where + " must be an array of at least 2 shape names, not " + group.dump());
        std::vector<std::string> names;
        for (const json& n : group) {
          const std::string name = shape_name(n, where);
          if (std::find(names.begin(), names.end(), name) != names.end())
            fail(where + " names shape '" + name + "' twice");
          names.push_back(name);
        }
        d.exclusive.push_back(std::move(names));
      }
    }
    if (const auto it = root.find("symmetry"); it != root.end()) {
      if (!it->is_array()) fail("\"symmetry\" must be an array of {left, right, weight}");
      for (size_t p = 0; p < it->size(); ++p) {
        const json& pair = (*it)[p];
        const std::string where = "symmetry pair " + std::to_string(p);
        if (!pair.is_object()) fail(where + " must be an object {left, right, weight}");
        only_keys(pair, {"left", "right", "weight"}, where);
        if (!pair.contains("left") || !pair.contains("right"))
          fail(where + " needs \"left\" and \"right\"");
        SymmetryPair s;
        s.left = shape_name(pair["left"], where + " \"left\"");
        s.right = shape_name(pair["right"], where + " \"right\"");
        if (s.left == s.right) fail(where + " pairs shape '" + s.left + "' with itself");
        s.weight = number(pair, "weight", s.weight, where);
        if (s.weight < 0) fail(where + ": \"weight\" must be >= 0");
        d.symmetry.push_back(std::move(s));
      }
    }
    if (const auto it = root.find("inactive"); it != root.end()) {
      if (!it->is_array()) fail("\"inactive\" must be an array of shape names");
      for (const json& n : *it) d.inactive.push_back(shape_name(n, "\"inactive\""));
    }
    return d;
  }
};

}  // namespace

bool ShapeRelations::default_limits() const {
  for (int k = 0; k < size(); ++k)
    if (lower[k] != 0.0 || upper[k] != 1.0 || multiplier[k] != 1.0 || offset[k] != 0.0 ||
        !active[static_cast<size_t>(k)])
      return false;
  return true;
}

RigDescription default_rig_description(const std::vector<std::string>& names) {
  RigDescription d;
  d.default_relations = false;
  for (const auto& [a, b] : kDefaultExclusive) {
    for (bool left : {true, false}) {
      if (a.find('#') == std::string::npos && !left) continue;  // unsided: once
      const int i = find_any_spelling(names, spellings(a, left));
      const int j = find_any_spelling(names, spellings(b, left));
      if (i >= 0 && j >= 0)
        d.exclusive.push_back({names[static_cast<size_t>(i)], names[static_cast<size_t>(j)]});
    }
  }
  for (const std::string& name : names) {
    const std::string right = right_of_left(name);
    if (right.empty()) continue;
    const int j = find_exact(names, right);
    if (j < 0) continue;
    // Mirror shapes that exclude each other (jawLeft, jawRight) are no symmetry pair.
    const std::vector<std::string> pair = {name, names[static_cast<size_t>(j)]};
    if (std::find(d.exclusive.begin(), d.exclusive.end(), pair) == d.exclusive.end())
      d.symmetry.push_back({pair[0], pair[1], 1.0});
  }
  return d;
}

ShapeRelations resolve_shape_relations(const RigDescription& d,
                                       const std::vector<std::string>& names) {
  const Eigen::Index K = static_cast<Eigen::Index>(names.size());
  ShapeRelations r;
  r.lower = Eigen::VectorXd::Zero(K);
  r.upper = Eigen::VectorXd::Ones(K);
  r.multiplier = Eigen::VectorXd::Ones(K);
  r.offset = Eigen::VectorXd::Zero(K);
  r.active.assign(static_cast<size_t>(K), 1);
  for (const auto& [name, l] : d.shapes) {
    const int k = find_exact(names, name);
    if (k < 0) continue;
    r.lower[k] = l.min;
    r.upper[k] = l.max;
    r.multiplier[k] = l.multiplier;
    r.offset[k] = l.offset;
  }
  for (const std::string& name : d.inactive)
    if (const int k = find_exact(names, name); k >= 0) r.active[static_cast<size_t>(k)] = 0;

  // Explicit relations first; a default one joins unless it repeats an explicit one.
  std::set<std::vector<int>> groups;
  auto add_group = [&](const std::vector<std::string>& group) {
    std::vector<int> ids;
    for (const std::string& name : group)
      if (const int k = find_exact(names, name); k >= 0) ids.push_back(k);
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    if (ids.size() >= 2 && groups.insert(ids).second) r.exclusive.push_back(ids);
  };
  std::set<std::pair<int, int>> pairs;
  auto add_pair = [&](const SymmetryPair& s) {
    const int a = find_exact(names, s.left), b = find_exact(names, s.right);
    if (a < 0 || b < 0 || a == b) return;
    if (pairs.insert({std::min(a, b), std::max(a, b)}).second)
      r.symmetry.push_back({a, b, s.weight});
  };
  for (const auto& g : d.exclusive) add_group(g);
  for (const SymmetryPair& s : d.symmetry) add_pair(s);
  if (d.default_relations) {
    const RigDescription defaults = default_rig_description(names);
    for (const auto& g : defaults.exclusive) add_group(g);
    for (const SymmetryPair& s : defaults.symmetry) add_pair(s);
  }
  return r;
}

std::filesystem::path rig_description_path(const std::filesystem::path& rig_path) {
  if (std::filesystem::is_directory(rig_path)) return rig_path / "rig.json";
  return rig_path.parent_path() / (rig_path.stem().string() + ".rig.json");
}

RigDescription read_rig_description(const std::filesystem::path& path,
                                    const std::vector<std::string>& shape_names) {
  return Reader{path, shape_names}.read(parse_json_file(path));
}

void write_rig_description(const std::filesystem::path& path, const RigDescription& d) {
  json root = json::object();
  if (!d.default_relations) root["default_relations"] = false;
  if (!d.shapes.empty()) {
    json shapes = json::object();
    for (const auto& [name, l] : d.shapes) {
      const ShapeLimit defaults;
      json entry = json::object();
      if (l.min != defaults.min) entry["min"] = l.min;
      if (l.max != defaults.max) entry["max"] = l.max;
      if (l.multiplier != defaults.multiplier) entry["multiplier"] = l.multiplier;
      if (l.offset != defaults.offset) entry["offset"] = l.offset;
      shapes[name] = entry;
    }
    root["shapes"] = shapes;
  }
  if (!d.exclusive.empty()) root["exclusive"] = d.exclusive;
  if (!d.symmetry.empty()) {
    json list = json::array();
    for (const SymmetryPair& s : d.symmetry)
      list.push_back({{"left", s.left}, {"right", s.right}, {"weight", s.weight}});
    root["symmetry"] = list;
  }
  if (!d.inactive.empty()) root["inactive"] = d.inactive;
  write_file_atomically(path, root.dump(2) + "\n");
}

}  // namespace fg
