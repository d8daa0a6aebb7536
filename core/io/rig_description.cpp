#include "core/io/rig_description.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/json.hpp"

namespace fg {
namespace {

using nlohmann::json;

struct Reader {
  const std::filesystem::path& path;
  const std::vector<std::string>& shape_names;

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path.string() + ": " + what);
  }

  std::string shape_name(const json& value, const std::string& where) const {
    if (!value.is_string()) fail(where + " must be a shape name (a string), not " + value.dump());
    const std::string name = value.get<std::string>();
    if (std::find(shape_names.begin(), shape_names.end(), name) == shape_names.end())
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

std::filesystem::path rig_description_path(const std::filesystem::path& rig_path) {
  if (std::filesystem::is_directory(rig_path)) return rig_path / "rig.json";
  return rig_path.parent_path() / (rig_path.stem().string() + ".rig.json");
}

std::filesystem::path rig_description_file(const std::filesystem::path& rig_path,
                                           const std::filesystem::path& given) {
  return given.empty() ? rig_description_path(rig_path) : given;
}

RigDescription read_rig_description(const std::filesystem::path& path,
                                    const std::vector<std::string>& shape_names) {
  return Reader{path, shape_names}.read(parse_json_file(path));
}

RigDescription parse_rig_description(const std::string& text, const std::filesystem::path& path,
                                     const std::vector<std::string>& shape_names) {
  return Reader{path, shape_names}.read(parse_json_text(text, path));
}

std::string rig_description_text(const RigDescription& d) {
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
  return root.dump(2) + "\n";
}

void write_rig_description(const std::filesystem::path& path, const RigDescription& d) {
  write_file_atomically(path, rig_description_text(d));
}

}  // namespace fg
