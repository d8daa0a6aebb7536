#include "core/io/weights.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/csv.hpp"
#include "core/io/text.hpp"

namespace fg {

Weights read_weights_csv(const std::filesystem::path& path) {
  const CsvTable table = read_numeric_csv(path);
  const int frame_column = table.find_column("frame");
  if (frame_column != 0) {
    throw InputError(file_line(path, 1) + ": the first column must be 'frame' (found '" +
                     (table.columns.empty() ? std::string() : table.columns[0]) + "')");
  }
  Weights weights;
  weights.shape_names.assign(table.columns.begin() + 1, table.columns.end());
  weights.frame_numbers = table.integer_column(0, path);
  weights.W = table.values.rightCols(table.values.cols() - 1);
  return weights;
}

void write_weights_csv(const std::filesystem::path& path, const Weights& weights) {
  if (static_cast<size_t>(weights.W.cols()) != weights.shape_names.size() ||
      static_cast<size_t>(weights.W.rows()) != weights.frame_numbers.size()) {
    throw InputError(path.string() + ": weights are " + std::to_string(weights.W.rows()) + "×" +
                     std::to_string(weights.W.cols()) + " but there are " +
                     std::to_string(weights.frame_numbers.size()) + " frame numbers and " +
                     std::to_string(weights.shape_names.size()) + " shape names");
  }
  for (Eigen::Index f = 0; f < weights.W.rows(); ++f)
    for (Eigen::Index k = 0; k < weights.W.cols(); ++k)
      if (!std::isfinite(weights.W(f, k)))
        throw InputError(path.string() + ": refusing to write NaN or infinite weights (shape '" +
                         weights.shape_names[static_cast<size_t>(k)] + "' at frame " +
                         std::to_string(weights.frame_numbers[static_cast<size_t>(f)]) + ")");
  std::string out = "frame";
  for (const std::string& name : weights.shape_names) {
    if (name.find_first_of(",\"\n\r") != std::string::npos)
      throw InputError(path.string() + ": shape name '" + name + "' cannot be a CSV column");
    if (name == "frame")  // the file's own first column: read back, the shape would vanish
      throw InputError(path.string() + ": shape name 'frame' collides with the frame column");
    out += ',';
    out += name;
  }
  out += '\n';
  for (Eigen::Index f = 0; f < weights.W.rows(); ++f) {
    out += std::to_string(weights.frame_numbers[static_cast<size_t>(f)]);
    for (Eigen::Index k = 0; k < weights.W.cols(); ++k) {
      out += ',';
      append_double(out, weights.W(f, k));
    }
    out += '\n';
  }
  write_file_atomically(path, out);
}

}  // namespace fg

namespace fg {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

void add_mapping(NameMapping& mapping, const std::string& from, const std::string& to) {
  auto it = std::find_if(mapping.begin(), mapping.end(),
                         [&](const auto& entry) { return entry.first == from; });
  if (it == mapping.end()) {
    mapping.push_back({from, {}});
    it = mapping.end() - 1;
  }
  if (!to.empty()) it->second.push_back(to);
}

NameMapping read_json_mapping(const std::filesystem::path& path, const std::string& text) {
  nlohmann::json root;
  try {
    root = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    const size_t byte = std::min(static_cast<size_t>(e.byte), text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + byte, '\n'));
    throw InputError(file_line(path, line) + ": malformed JSON (" + e.what() + ")");
  } catch (const nlohmann::json::exception& e) {  // e.g. a number too large for a double
    throw InputError(path.string() + ": malformed JSON (" + e.what() + ")");
  }
  NameMapping mapping;
  const auto add_target = [&](const std::string& from, const nlohmann::json& to,
                              const std::string& where) {
    if (to.is_string()) {
      add_mapping(mapping, from, to.get<std::string>());
    } else if (to.is_array()) {
      add_mapping(mapping, from, "");
      for (const nlohmann::json& t : to) {
        if (!t.is_string()) throw InputError(where + ": targets must be strings");
        add_mapping(mapping, from, t.get<std::string>());
      }
    } else {
      throw InputError(where + ": the target must be a name or a list of names");
    }
  };
  if (root.is_object()) {
    for (const auto& [from, to] : root.items())
      add_target(from, to, path.string() + ": \"" + from + "\"");
  } else if (root.is_array()) {
    for (size_t i = 0; i < root.size(); ++i) {
      const std::string where = path.string() + ": entry " + std::to_string(i);
      const nlohmann::json& entry = root[i];
      if (!entry.is_object() || !entry.contains("from") || !entry["from"].is_string() ||
          !entry.contains("to"))
        throw InputError(where + " needs \"from\" (a name) and \"to\"");
      add_target(entry["from"].get<std::string>(), entry["to"], where);
    }
  } else {
    throw InputError(path.string() + ": a mapping is a JSON object or array");
  }
  return mapping;
}

}  // namespace

Capture read_capture_csv(const std::filesystem::path& path) {
  const CsvTable table = read_numeric_csv(path);
  Capture capture;
  int frame_column = -1;
  int fps_column = -1;
  std::vector<int> weight_columns;
  for (size_t c = 0; c < table.columns.size(); ++c) {
    const std::string name = lower(table.columns[c]);
    if (name == "frame" || name == "frame_number") {
      frame_column = static_cast<int>(c);
    } else if (name == "fps") {
      fps_column = static_cast<int>(c);
    } else if (name != "sub_frame" && name != "timecode" && name != "blendshapecount") {
      weight_columns.push_back(static_cast<int>(c));
      capture.weights.shape_names.push_back(table.columns[c]);
    }
  }
  if (frame_column < 0)
    throw InputError(file_line(path, 1) + ": no 'frame' or 'frame_number' column");
  capture.weights.frame_numbers = table.integer_column(frame_column, path);
  for (size_t r = 1; r < capture.weights.frame_numbers.size(); ++r) {
    if (capture.weights.frame_numbers[r] <= capture.weights.frame_numbers[r - 1])
      throw InputError(file_line(path, table.lines[r]) + ": frame " +
                       std::to_string(capture.weights.frame_numbers[r]) +
                       " does not follow frame " +
                       std::to_string(capture.weights.frame_numbers[r - 1]));
  }
  capture.weights.W.resize(table.values.rows(), static_cast<Eigen::Index>(weight_columns.size()));
  for (size_t k = 0; k < weight_columns.size(); ++k)
    capture.weights.W.col(static_cast<Eigen::Index>(k)) = table.values.col(weight_columns[k]);
  if (fps_column >= 0) {
    capture.fps = table.values(0, fps_column);
    if (!(capture.fps > 0.0))
      throw InputError(file_line(path, table.lines[0]) + ": fps must be positive");
  }
  return capture;
}

std::string arkit_rule_name(const std::string& arkit_name) {
  std::string name = arkit_name;
  if (!name.empty()) name[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(name[0])));
  if (name.ends_with("Left") && name.size() > 4) return name.substr(0, name.size() - 4) + "_L";
  if (name.ends_with("Right") && name.size() > 5) return name.substr(0, name.size() - 5) + "_R";
  return name;
}

NameMapping read_name_mapping(const std::filesystem::path& path) {
  const std::string text = read_file(path);
  const size_t first = text.find_first_not_of(" \t\r\n\xEF\xBB\xBF");
  if (first != std::string::npos && (text[first] == '{' || text[first] == '['))
    return read_json_mapping(path, text);

  NameMapping mapping;
  const std::vector<std::string_view> lines = split_lines(text);
  for (size_t l = 0; l < lines.size(); ++l) {
    if (is_blank(lines[l]) || lines[l].front() == '#') continue;
    const std::vector<std::string_view> fields = split_fields(lines[l], ',');
    if (fields.size() != 2 || fields[0].empty()) {
      throw InputError(file_line(path, static_cast<int>(l) + 1) + ": expected 'from,to', found " +
                       std::to_string(fields.size()) + " fields");
    }
    if (mapping.empty() && lower(std::string(fields[0])) == "from" &&
        lower(std::string(fields[1])) == "to")
      continue;  // header
    add_mapping(mapping, std::string(fields[0]), std::string(fields[1]));
  }
  return mapping;
}

namespace {

// The shapes the naming rule sends capture column `column` to, by `shape_index` (name → index or
// −1): "JawLeft" is a direction, not a side, so a rig shape "jawLeft" wins over the _L rule; then
// the rule's name; then both halves of a pair; then the column's own name.
template <typename ShapeIndex>
std::vector<int> rule_targets(const std::string& column, const ShapeIndex& shape_index) {
  std::string lowered = column;
  if (!lowered.empty())
    lowered[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(lowered[0])));
  const std::string rule = arkit_rule_name(column);
  if (const int direct = shape_index(lowered); direct >= 0) return {direct};
  if (const int k = shape_index(rule); k >= 0) return {k};
  if (shape_index(rule + "_L") >= 0 && shape_index(rule + "_R") >= 0)
    return {shape_index(rule + "_L"), shape_index(rule + "_R")};
  if (const int own = shape_index(column); own >= 0) return {own};
  return {};
}

}  // namespace

MappedWeights map_weights_to_rig(const Weights& capture, const std::vector<std::string>& rig_shapes,
                                 const NameMapping& mapping, const std::string& context) {
  const auto shape_index = [&](const std::string& name) {
    const auto it = std::find(rig_shapes.begin(), rig_shapes.end(), name);
    return it == rig_shapes.end() ? -1 : static_cast<int>(it - rig_shapes.begin());
  };
  MappedWeights out;
  out.weights.shape_names = rig_shapes;
  out.weights.frame_numbers = capture.frame_numbers;
  out.weights.W =
      Eigen::MatrixXd::Zero(capture.W.rows(), static_cast<Eigen::Index>(rig_shapes.size()));
  std::vector<int> driver(rig_shapes.size(), -1);

  for (int c = 0; c < capture.num_shapes(); ++c) {
    const std::string& column = capture.shape_names[static_cast<size_t>(c)];
    std::vector<int> targets;
    const auto listed = std::find_if(mapping.begin(), mapping.end(),
                                     [&](const auto& entry) { return entry.first == column; });
    if (listed != mapping.end()) {
      if (listed->second.empty()) continue;  // ignored on purpose
      for (const std::string& name : listed->second)
        if (const int k = shape_index(name); k >= 0) targets.push_back(k);
    } else {
      targets = rule_targets(column, shape_index);
    }
    if (targets.empty()) {
      out.unmapped_columns.push_back(column);
      continue;
    }
    for (const int k : targets) {
      if (driver[static_cast<size_t>(k)] >= 0) {
        throw InputError(context + ": columns '" +
                         capture.shape_names[static_cast<size_t>(driver[static_cast<size_t>(k)])] +
                         "' and '" + column + "' both drive shape '" +
                         rig_shapes[static_cast<size_t>(k)] + "'");
      }
      driver[static_cast<size_t>(k)] = c;
      out.weights.W.col(k) = capture.W.col(c);
    }
  }
  for (size_t k = 0; k < rig_shapes.size(); ++k)
    if (driver[k] < 0) out.undriven_shapes.push_back(rig_shapes[k]);
  return out;
}

const std::vector<std::string>& arkit_channel_names() {
  // clang-format off
  static const std::vector<std::string> names = {
      "EyeBlinkLeft", "EyeLookDownLeft", "EyeLookInLeft", "EyeLookOutLeft", "EyeLookUpLeft",
      "EyeSquintLeft", "EyeWideLeft", "EyeBlinkRight", "EyeLookDownRight", "EyeLookInRight",
      "EyeLookOutRight", "EyeLookUpRight", "EyeSquintRight", "EyeWideRight", "JawForward",
      "JawLeft", "JawRight", "JawOpen", "MouthClose", "MouthFunnel", "MouthPucker", "MouthLeft",
      "MouthRight", "MouthSmileLeft", "MouthSmileRight", "MouthFrownLeft", "MouthFrownRight",
      "MouthDimpleLeft", "MouthDimpleRight", "MouthStretchLeft", "MouthStretchRight",
      "MouthRollLower", "MouthRollUpper", "MouthShrugLower", "MouthShrugUpper", "MouthPressLeft",
      "MouthPressRight", "MouthLowerDownLeft", "MouthLowerDownRight", "MouthUpperUpLeft",
      "MouthUpperUpRight", "BrowDownLeft", "BrowDownRight", "BrowInnerUp", "BrowOuterUpLeft",
      "BrowOuterUpRight", "CheekPuff", "CheekSquintLeft", "CheekSquintRight", "NoseSneerLeft",
      "NoseSneerRight", "TongueOut"};
  // clang-format on
  return names;
}

ArkitWeights weights_to_arkit(const Weights& w) {
  const auto shape_index = [&](const std::string& name) { return w.find_shape(name); };
  const std::vector<std::string>& channels = arkit_channel_names();
  ArkitWeights out;
  out.weights.shape_names = channels;
  out.weights.frame_numbers = w.frame_numbers;
  out.weights.W = Eigen::MatrixXd::Zero(w.W.rows(), static_cast<Eigen::Index>(channels.size()));
  std::vector<bool> carried(static_cast<size_t>(w.num_shapes()), false);
  for (size_t c = 0; c < channels.size(); ++c) {
    const std::vector<int> targets = rule_targets(channels[c], shape_index);
    if (targets.empty()) out.undriven_channels.push_back(channels[c]);
    if (targets.size() > 1) out.merged_channels.push_back(channels[c]);
    for (const int k : targets) {
      out.weights.W.col(static_cast<Eigen::Index>(c)) +=
          w.W.col(k) / static_cast<double>(targets.size());
      carried[static_cast<size_t>(k)] = true;
    }
  }
  for (size_t k = 0; k < carried.size(); ++k)
    if (!carried[k]) out.uncarried_shapes.push_back(w.shape_names[k]);
  return out;
}

ArkitWeights write_arkit_csv(const std::filesystem::path& path, const Weights& w, double fps) {
  if (!(fps > 0.0) || !std::isfinite(fps))
    throw InputError(path.string() + ": fps must be positive");
  if (static_cast<size_t>(w.W.cols()) != w.shape_names.size() ||
      static_cast<size_t>(w.W.rows()) != w.frame_numbers.size())
    throw InputError(path.string() + ": the weights' frame numbers or shape names do not match W");
  ArkitWeights arkit = weights_to_arkit(w);
  for (Eigen::Index f = 0; f < arkit.weights.W.rows(); ++f)
    for (Eigen::Index c = 0; c < arkit.weights.W.cols(); ++c)
      if (!std::isfinite(arkit.weights.W(f, c)))
        throw InputError(path.string() + ": refusing to write a NaN or infinite weight (channel '" +
                         arkit.weights.shape_names[static_cast<size_t>(c)] + "' at frame " +
                         std::to_string(w.frame_numbers[static_cast<size_t>(f)]) + ")");
  static const char* const pose[] = {"HeadYaw",     "HeadPitch",     "HeadRoll",
                                     "LeftEyeYaw",  "LeftEyePitch",  "LeftEyeRoll",
                                     "RightEyeYaw", "RightEyePitch", "RightEyeRoll"};
  std::string out = "frame_number,sub_frame,fps";
  for (const std::string& name : arkit.weights.shape_names) out += "," + name;
  for (const char* name : pose) out += std::string(",") + name;
  out += '\n';
  for (Eigen::Index f = 0; f < arkit.weights.W.rows(); ++f) {
    out += std::to_string(w.frame_numbers[static_cast<size_t>(f)]) + ",0,";
    append_double(out, fps);
    for (Eigen::Index c = 0; c < arkit.weights.W.cols(); ++c) {
      out += ',';
      append_double(out, arkit.weights.W(f, c));
    }
    for (size_t p = 0; p < std::size(pose); ++p) out += ",0";
    out += '\n';
  }
  write_file_atomically(path, out);
  return arkit;
}

}  // namespace fg
