// Test and benchmark support: the ICT-FaceKit retargeting case of issue 3, built in memory from
// ../shared/data (ict-face/ and performance/; see its README):
//   source  = neutral + (identity000 − neutral) − (identity002 − neutral), all 53 expressions,
//             driven by performance/dao_arkit_weights.csv (180 frames);
//   target  = 1.15 × (neutral − (identity001 − neutral) + (identity003 − neutral)) with 33 of
//             the 53 expressions (the 20 of kIctDroppedExpressions removed);
//   truth   = the target person posed with all 53 expressions and the same weights;
//   markers = the 68 Multi-PIE landmarks, upper = brows, eyes, nose (17–47), lower = jaw line and
//             mouth (0–16, 48–67).
// The oracle is the same target with all 53 shapes.
#pragma once

#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/csv.hpp"
#include "core/io/obj.hpp"
#include "core/retarget_case.hpp"

namespace fg::testing {

inline const std::vector<std::string>& ict_dropped_expressions() {
  static const std::vector<std::string> dropped = {
      "mouthPucker",    "mouthFunnel",     "cheekPuff_L",     "cheekPuff_R",   "mouthRollLower",
      "mouthRollUpper", "mouthShrugLower", "mouthShrugUpper", "noseSneer_L",   "noseSneer_R",
      "mouthDimple_L",  "mouthDimple_R",   "mouthPress_L",    "mouthPress_R",  "mouthStretch_L",
      "mouthStretch_R", "jawForward",      "browInnerUp_L",   "browInnerUp_R", "cheekSquint_L"};
  return dropped;
}

// The JSON array after "key": as integers or strings (landmarks.json is flat and simple; a full
// JSON parser would pull a heavy header into every test and bench using this).
inline std::vector<std::string> ict_json_array(const std::string& text, const std::string& key) {
  const size_t at = text.find("\"" + key + "\"");
  if (at == std::string::npos) throw InputError("landmarks.json: no \"" + key + "\"");
  const size_t open = text.find('[', at), close = text.find(']', open);
  std::vector<std::string> items;
  std::string item;
  for (size_t i = open + 1; i <= close; ++i) {
    const char ch = text[i];
    if (ch == ',' || ch == ']') {
      if (!item.empty()) items.push_back(item);
      item.clear();
    } else if (ch != '"' && !std::isspace(static_cast<unsigned char>(ch))) {
      item += ch;
    }
  }
  return items;
}

// ARKit capture column → ICT shape names ("MouthSmileLeft" → mouthSmile_L; BrowInnerUp and
// CheekPuff drive both halves; columns without an ICT shape drive nothing).
inline std::vector<std::string> ict_shapes_of_arkit(const std::string& column) {
  if (column.empty()) return {};
  std::string name = column;
  name[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(name[0])));
  auto ends = [&](const std::string& s) {
    return name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0;
  };
  if (ends("Left")) return {name.substr(0, name.size() - 4) + "_L"};
  if (ends("Right")) return {name.substr(0, name.size() - 5) + "_R"};
  if (name == "browInnerUp" || name == "cheekPuff") return {name + "_L", name + "_R"};
  return {name};
}

// The 68 Multi-PIE landmarks (vertex indices, the same on source and target) as markers "lmI":
// upper = brows, eyes, nose (17–47), lower = jaw line and mouth.
inline MarkerSet ict_landmark_markers(const std::vector<int>& landmarks) {
  MarkerSet out;
  for (size_t i = 0; i < landmarks.size(); ++i) {
    Marker m;
    m.name = "lm" + std::to_string(i);
    m.source_vertex = m.target_vertex = landmarks[i];
    m.region = (i >= 17 && i <= 47) ? "upper" : "lower";
    out.markers.push_back(m);
  }
  return out;
}

struct IctCase {
  RetargetCase c;           // target with the 33 kept shapes
  Rig oracle_target;        // the target with all 53 shapes
  Eigen::MatrixXd weights;  // #F×53 performance weights, columns in `expressions` order
  std::vector<std::string> expressions;  // the 53 names
};

inline std::filesystem::path ict_data_dir() {
  return std::filesystem::path(FACEGRAPH_DATA_DIR);
}

inline bool ict_data_available() {
  const auto d = ict_data_dir();
  return std::filesystem::exists(d / "ict-face" / "generic_neutral_mesh.obj") &&
         std::filesystem::exists(d / "performance" / "dao_arkit_weights.csv");
}

// frames ≤ 0: all 180.
inline IctCase make_ict_case(int frames = 0, double scale = 1.15) {
  const auto ict = ict_data_dir() / "ict-face";
  IctCase out;
  const Mesh neutral = read_obj(ict / "generic_neutral_mesh.obj");
  auto identity = [&](int i) {
    return read_obj(ict / ("identity00" + std::to_string(i) + ".obj")).V;
  };
  const Positions& N = neutral.V;
  const Positions source_person = N + (identity(0) - N) - (identity(2) - N);
  const Positions target_person = N - (identity(1) - N) + (identity(3) - N);

  const std::string landmarks_text = read_file(ict / "landmarks.json");
  out.expressions = ict_json_array(landmarks_text, "expressions");
  std::vector<Positions> deltas;
  for (const std::string& e : out.expressions)
    deltas.push_back(read_obj(ict / "expressions" / (e + ".obj")).V - N);

  const CsvTable csv = read_numeric_csv(ict_data_dir() / "performance" / "dao_arkit_weights.csv");
  const int F = frames > 0 ? std::min<int>(frames, static_cast<int>(csv.values.rows()))
                           : static_cast<int>(csv.values.rows());
  out.weights = Eigen::MatrixXd::Zero(F, static_cast<Eigen::Index>(out.expressions.size()));
  for (size_t col = 0; col < csv.columns.size(); ++col)
    for (const std::string& shape : ict_shapes_of_arkit(csv.columns[col]))
      for (size_t k = 0; k < out.expressions.size(); ++k)
        if (out.expressions[k] == shape)
          out.weights.col(static_cast<Eigen::Index>(k)) =
              csv.values.col(static_cast<Eigen::Index>(col)).head(F);

  RetargetCase& c = out.c;
  Mesh source_neutral = with_positions(neutral, source_person);
  Mesh target_neutral = with_positions(neutral, scale * target_person);
  c.source_neutral = source_neutral;
  c.target.neutral = target_neutral;
  out.oracle_target.neutral = target_neutral;
  const auto& dropped = ict_dropped_expressions();
  for (size_t k = 0; k < deltas.size(); ++k) {
    out.oracle_target.add_shape_delta(out.expressions[k], scale * deltas[k], "ict");
    if (std::find(dropped.begin(), dropped.end(), out.expressions[k]) == dropped.end())
      c.target.add_shape_delta(out.expressions[k], scale * deltas[k], "ict");
  }

  c.source.kind = Animation::Kind::FullMesh;
  c.source.fps = 60;
  Animation truth;
  truth.fps = 60;
  for (int f = 0; f < F; ++f) {
    Positions expression = Positions::Zero(N.rows(), 3);
    for (size_t k = 0; k < deltas.size(); ++k) {
      const double w = out.weights(f, static_cast<Eigen::Index>(k));
      if (w != 0.0) expression += w * deltas[k];
    }
    c.source.frame_numbers.push_back(f + 1);
    c.source.frames.push_back(source_person + expression);
    truth.frame_numbers.push_back(f + 1);
    truth.frames.push_back(scale * (target_person + expression));
  }
  c.truth = truth;

  std::vector<int> landmarks;
  for (const std::string& v : ict_json_array(landmarks_text, "landmarks_multipie68"))
    landmarks.push_back(std::stoi(v));
  c.markers = ict_landmark_markers(landmarks);
  return out;
}

// The same case with the oracle rig (all 53 shapes) as the target.
inline RetargetCase ict_oracle_case(const IctCase& ict) {
  RetargetCase c = ict.c;
  c.target = ict.oracle_target;
  return c;
}

}  // namespace fg::testing
