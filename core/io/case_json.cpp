#include "core/io/case_json.hpp"

#include <algorithm>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/json.hpp"

namespace fg {
namespace {

using nlohmann::json;

const json& require_field(const json& object, const char* key, const std::string& where) {
  if (!object.is_object()) throw InputError(where + " is not a JSON object");
  const auto it = object.find(key);
  if (it == object.end()) throw InputError(where + " has no \"" + key + "\"");
  return *it;
}

std::string string_field(const json& object, const char* key, const std::string& where) {
  const json& value = require_field(object, key, where);
  if (!value.is_string()) throw InputError(where + ": \"" + key + "\" must be a string");
  return value.get<std::string>();
}

int index_field(const json& value, const char* key, const std::string& where) {
  if (!value.is_number_integer() || value.get<long long>() < 0 ||
      value.get<long long>() > std::numeric_limits<int>::max()) {
    throw InputError(where + ": \"" + key + "\" must be a non-negative integer, not " +
                     value.dump());
  }
  return value.get<int>();
}

}  // namespace

MarkerSet read_markers_json(const std::filesystem::path& path) {
  const json root = parse_json_file(path);
  const json& list = require_field(root, "markers", path.string());
  if (!list.is_array()) throw InputError(path.string() + ": \"markers\" must be an array");
  MarkerSet set;
  set.markers.reserve(list.size());
  for (size_t i = 0; i < list.size(); ++i) {
    const json& item = list[i];
    const std::string where = path.string() + ": marker " + std::to_string(i);
    Marker m;
    m.name = string_field(item, "name", where);
    const std::string named = where + " '" + m.name + "'";
    m.region = string_field(item, "region", named);
    m.target_vertex =
        index_field(require_field(item, "target_vertex", named), "target_vertex", named);
    const bool has_vertex = item.contains("source_vertex");
    const bool has_marker = item.contains("source_marker");
    if (has_vertex == has_marker) {
      throw InputError(named + " needs exactly one of \"source_vertex\" and \"source_marker\"");
    }
    if (has_vertex) m.source_vertex = index_field(item["source_vertex"], "source_vertex", named);
    if (has_marker) m.source_marker = string_field(item, "source_marker", named);
    set.markers.push_back(std::move(m));
  }
  set.validate(path.string(), -1, -1);
  return set;
}

void write_markers_json(const std::filesystem::path& path, const MarkerSet& markers) {
  markers.validate(path.string(), -1, -1);
  json list = json::array();
  for (const Marker& m : markers.markers) {
    json item;
    item["name"] = m.name;
    if (m.source_vertex >= 0) {
      item["source_vertex"] = m.source_vertex;
    } else {
      item["source_marker"] = m.source_marker;
    }
    item["target_vertex"] = m.target_vertex;
    item["region"] = m.region;
    list.push_back(std::move(item));
  }
  json root;
  root["markers"] = std::move(list);
  write_file_atomically(path, root.dump(2) + "\n");
}

Regions read_regions_json(const std::filesystem::path& path) {
  const json root = parse_json_file(path);
  const json& names = require_field(root, "regions", path.string());
  const json& labels = require_field(root, "target_vertex_region", path.string());
  if (!names.is_array() || names.empty())
    throw InputError(path.string() + ": \"regions\" must be a non-empty array of names");
  if (!labels.is_array())
    throw InputError(path.string() + ": \"target_vertex_region\" must be an array");
  Regions regions;
  for (size_t r = 0; r < names.size(); ++r) {
    if (!names[r].is_string() || names[r].get<std::string>().empty())
      throw InputError(path.string() + ": region " + std::to_string(r) + " has no name");
    regions.names.push_back(names[r].get<std::string>());
    if (std::count(regions.names.begin(), regions.names.end(), regions.names.back()) > 1)
      throw InputError(path.string() + ": region '" + regions.names.back() + "' appears twice");
  }
  regions.vertex_region.reserve(labels.size());
  for (size_t v = 0; v < labels.size(); ++v) {
    const json& label = labels[v];
    if (!label.is_number_integer() || label.get<long long>() < 0 ||
        label.get<long long>() >= static_cast<long long>(regions.names.size())) {
      throw InputError(path.string() + ": target_vertex_region[" + std::to_string(v) +
                       "] = " + label.dump() + " is not a region index (there are " +
                       std::to_string(regions.names.size()) + " regions)");
    }
    regions.vertex_region.push_back(label.get<int>());
  }
  return regions;
}

void write_regions_json(const std::filesystem::path& path, const Regions& regions) {
  for (size_t v = 0; v < regions.vertex_region.size(); ++v) {
    const int r = regions.vertex_region[v];
    if (r < 0 || r >= static_cast<int>(regions.names.size())) {
      throw InputError(path.string() + ": vertex " + std::to_string(v) + " has region index " +
                       std::to_string(r) + " out of range (" +
                       std::to_string(regions.names.size()) + " regions)");
    }
  }
  // Hand-formatted so that the per-vertex list stays on one line (a pretty-printed dump would
  // spend a line per vertex).
  std::string out =
      "{\n  \"regions\": " + json(regions.names).dump() + ",\n  \"target_vertex_region\": [";
  for (size_t v = 0; v < regions.vertex_region.size(); ++v) {
    if (v > 0) out += ',';
    out += std::to_string(regions.vertex_region[v]);
  }
  out += "]\n}\n";
  write_file_atomically(path, out);
}

}  // namespace fg
