// The ICT capture problem of the solver benchmarks: the ICT rig's 53 expressions at its 68
// landmarks (B, 204×53, xyz interleaved), driven by the real ARKit capture (the capture's weights
// on the same rig plus a fixed identity offset the rig cannot explain). Empty B when the shared
// data (FACEGRAPH_DATA_DIR) is absent.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/io/csv.hpp"
#include "core/io/obj.hpp"

namespace fg::bench {

struct IctCaptureProblem {
  std::string name = "ict_204x53_capture";
  Eigen::MatrixXd B;  // #rows×#K
  Eigen::MatrixXd D;  // #rows×#F frames in time order
  double l2 = 0;
  std::vector<std::string> shape_names;  // #K
};

inline std::string arkit_to_ict(std::string name) {
  auto ends_with = [&](const std::string& s) {
    return name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0;
  };
  if (ends_with("Left")) name = name.substr(0, name.size() - 4) + "_L";
  if (ends_with("Right")) name = name.substr(0, name.size() - 5) + "_R";
  name[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(name[0])));
  return name;
}

inline IctCaptureProblem ict_capture_problem() {
  const std::filesystem::path ict = std::filesystem::path(FACEGRAPH_DATA_DIR) / "ict-face";
  const std::filesystem::path capture =
      std::filesystem::path(FACEGRAPH_DATA_DIR) / "performance" / "dao_arkit_weights.csv";
  IctCaptureProblem p;
  if (!std::filesystem::exists(ict / "landmarks.json") || !std::filesystem::exists(capture))
    return p;
  std::ifstream in(ict / "landmarks.json");
  const nlohmann::json meta = nlohmann::json::parse(in);
  const std::vector<int> landmarks = meta["landmarks_multipie68"];
  const std::vector<std::string> names = meta["expressions"];
  p.shape_names = names;
  const auto at_landmarks = [&](const fg::Mesh& m) {
    Eigen::VectorXd v(3 * landmarks.size());
    for (size_t i = 0; i < landmarks.size(); ++i)
      v.segment<3>(static_cast<Eigen::Index>(3 * i)) = m.V.row(landmarks[i]).transpose();
    return v;
  };
  const Eigen::VectorXd neutral = at_landmarks(fg::read_obj(ict / "generic_neutral_mesh.obj"));
  const Eigen::VectorXd identity = at_landmarks(fg::read_obj(ict / "identity001.obj")) - neutral;
  p.B.resize(static_cast<Eigen::Index>(3 * landmarks.size()),
             static_cast<Eigen::Index>(names.size()));
  for (size_t k = 0; k < names.size(); ++k) {
    p.B.col(static_cast<Eigen::Index>(k)) =
        at_landmarks(fg::read_obj(ict / "expressions" / (names[k] + ".obj"))) - neutral;
  }
  const fg::CsvTable table = fg::read_numeric_csv(capture);
  Eigen::MatrixXd W =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(names.size()), table.values.rows());
  for (size_t c = 0; c < table.columns.size(); ++c) {
    const std::string base = arkit_to_ict(table.columns[c]);
    for (const std::string& target : {base, base + "_L", base + "_R"}) {
      const auto it = std::find(names.begin(), names.end(), target);
      if (it != names.end() &&
          (target == base || std::find(names.begin(), names.end(), base) == names.end())) {
        W.row(it - names.begin()) = table.values.col(static_cast<Eigen::Index>(c)).transpose();
      }
    }
  }
  p.D = (p.B * W).colwise() + 0.2 * identity;
  // Some columns barely move the landmarks (eye looks): λ keeps the optimum unique.
  p.l2 = 1e-6 * p.B.colwise().squaredNorm().mean();
  return p;
}

}  // namespace fg::bench
