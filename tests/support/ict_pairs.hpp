// Test and benchmark support: held-out ICT-FaceKit identity pairs (issue 13's acceptance bench),
// built in memory from ../shared/data (ict-face/ and performance/; see its README).
//
// A pair, from its seed alone:
//   source person  = neutral + Σ_i a_i (identity00i − neutral), a_i uniform in [−2.5, 2.5];
//   target person  = the same with its own b_i, scaled by s uniform in [0.9, 1.2] about the origin;
//   performance    = the real ARKit capture (180 frames) × gain 1.5 (weights pass 1, as real
//                    performances exceed a rig's range);
//   target rig     = 33 of the 53 expressions: 20 dropped at random (each pair its own set);
//   truth          = the target person posed with all 53 expressions and the same weights;
//   markers        = the 68 Multi-PIE landmarks; upper = brows, eyes, nose (17–47), lower = jaw
//                    line and mouth.
// Each pair is also a marker-only capture of the same performance: the source's landmarks with a
// smooth rigid head motion (up to ±8° about each axis, ±1 cm), Gaussian noise (σ = 0.2 mm; the
// data is in cm) and a separate neutral capture (own head pose and noise); stable markers on the
// nose bridge and the eye corners.
//
// The seeds are split once, before any tuning: kTuningPairSeeds may be looked at while choosing
// methods; kHeldOutPairSeeds are only reported (and asserted by the tests).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "tests/support/ict_case.hpp"

namespace fg::testing {

inline constexpr std::array<std::uint64_t, 3> kTuningPairSeeds = {11, 12, 13};
inline constexpr std::array<std::uint64_t, 4> kHeldOutPairSeeds = {101, 102, 103, 104};

struct IctPairOptions {
  double gain = 1.5;          // on the ARKit weights
  int dropped = 20;           // expressions the target lacks
  double head_degrees = 8.0;  // mocap: peak rotation about each axis
  double head_cm = 1.0;       // mocap: peak translation along each axis
  double noise_cm = 0.02;     // mocap: σ of the marker noise (0.2 mm)
  int frames = 0;             // ≤ 0: all 180
};

struct IctPair {
  std::uint64_t seed = 0;
  double scale = 1;
  std::vector<std::string> dropped;  // the expressions the target lacks
  RetargetCase mesh;                 // full-mesh source (with its neutral), truth attached
  RetargetCase mocap;                // marker-only source of the same performance, truth attached
  Positions mocap_neutral;           // #M×3 the separate neutral capture
  std::vector<std::string> stable_markers;
  Rig oracle_target;  // the target with all 53 shapes
  std::string label() const { return "pair " + std::to_string(seed); }
};

// The shared data, read once per process.
struct IctData {
  Mesh neutral;
  std::array<Positions, 5> identities;   // identity00i − neutral
  std::vector<std::string> expressions;  // the 53 names
  std::vector<Positions> deltas;         // #53, each #V×3
  Eigen::MatrixXd weights;               // #F×53 the capture's weights (gain 1)
  std::vector<int> landmarks;            // #68 vertex indices
};

inline const IctData& ict_data() {
  static const std::unique_ptr<IctData> data = [] {
    auto d = std::make_unique<IctData>();
    const auto ict = ict_data_dir() / "ict-face";
    d->neutral = read_obj(ict / "generic_neutral_mesh.obj");
    for (int i = 0; i < 5; ++i)
      d->identities[static_cast<size_t>(i)] =
          read_obj(ict / ("identity00" + std::to_string(i) + ".obj")).V - d->neutral.V;
    const std::string landmarks_text = read_file(ict / "landmarks.json");
    d->expressions = ict_json_array(landmarks_text, "expressions");
    for (const std::string& e : d->expressions)
      d->deltas.push_back(read_obj(ict / "expressions" / (e + ".obj")).V - d->neutral.V);
    for (const std::string& v : ict_json_array(landmarks_text, "landmarks_multipie68"))
      d->landmarks.push_back(std::stoi(v));
    const CsvTable csv = read_numeric_csv(ict_data_dir() / "performance" / "dao_arkit_weights.csv");
    d->weights =
        Eigen::MatrixXd::Zero(csv.values.rows(), static_cast<Eigen::Index>(d->expressions.size()));
    for (size_t col = 0; col < csv.columns.size(); ++col)
      for (const std::string& shape : ict_shapes_of_arkit(csv.columns[col]))
        for (size_t k = 0; k < d->expressions.size(); ++k)
          if (d->expressions[k] == shape)
            d->weights.col(static_cast<Eigen::Index>(k)) =
                csv.values.col(static_cast<Eigen::Index>(col));
    return d;
  }();
  return *data;
}

// A portable uniform and normal generator (std:: distributions differ between libraries).
class PairRandom {
 public:
  explicit PairRandom(std::uint64_t seed) : engine_(seed * 0x9E3779B97F4A7C15ull + 1) {}
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(engine_() >> 11) * 0x1.0p-53;
  }
  double normal() {  // Box–Muller
    const double u1 = std::max(uniform(0, 1), 1e-300), u2 = uniform(0, 1);
    return std::sqrt(-2 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  std::mt19937_64 engine_;
};

// Smooth head motion over F frames: per axis, two sinusoids of random phase and period, scaled so
// the peak is `peak` (the trajectory's shape is random, its extent fixed).
inline Eigen::MatrixXd smooth_motion(PairRandom& rng, int F, double peak) {
  Eigen::MatrixXd out(F, 3);
  for (int axis = 0; axis < 3; ++axis) {
    const double p1 = rng.uniform(60, 200), p2 = rng.uniform(15, 50);
    const double f1 = rng.uniform(0, 6.3), f2 = rng.uniform(0, 6.3), mix = rng.uniform(0.2, 0.5);
    for (int t = 0; t < F; ++t)
      out(t, axis) = std::sin(6.283185307179586 * t / p1 + f1) +
                     mix * std::sin(6.283185307179586 * t / p2 + f2);
    const double m = out.col(axis).cwiseAbs().maxCoeff();
    if (m > 0) out.col(axis) *= peak / m;
  }
  return out;
}

inline IctPair make_ict_pair(std::uint64_t seed, const IctPairOptions& o = {}) {
  const IctData& d = ict_data();
  PairRandom rng(seed);
  IctPair p;
  p.seed = seed;
  const Positions& N = d.neutral.V;
  Positions source_person = N, target_person = N;
  for (int i = 0; i < 5; ++i) source_person += rng.uniform(-2.5, 2.5) * d.identities[size_t(i)];
  for (int i = 0; i < 5; ++i) target_person += rng.uniform(-2.5, 2.5) * d.identities[size_t(i)];
  p.scale = rng.uniform(0.9, 1.2);
  const double s = p.scale;

  // The dropped set: a seeded shuffle of the 53.
  std::vector<int> order(d.expressions.size());
  std::iota(order.begin(), order.end(), 0);
  for (size_t i = order.size(); i > 1; --i) {
    const size_t j = static_cast<size_t>(rng.uniform(0, 1) * static_cast<double>(i)) % i;
    std::swap(order[i - 1], order[j]);
  }
  std::vector<char> drop(d.expressions.size(), 0);
  for (int i = 0; i < o.dropped && i < static_cast<int>(order.size()); ++i) {
    drop[static_cast<size_t>(order[static_cast<size_t>(i)])] = 1;
    p.dropped.push_back(d.expressions[static_cast<size_t>(order[static_cast<size_t>(i)])]);
  }

  const int F = o.frames > 0 ? std::min<int>(o.frames, static_cast<int>(d.weights.rows()))
                             : static_cast<int>(d.weights.rows());
  RetargetCase& c = p.mesh;
  c.source_neutral = with_positions(d.neutral, source_person);
  c.target.neutral = with_positions(d.neutral, s * target_person);
  p.oracle_target.neutral = c.target.neutral;
  for (size_t k = 0; k < d.deltas.size(); ++k) {
    p.oracle_target.add_shape_delta(d.expressions[k], s * d.deltas[k], "ict");
    if (!drop[k]) c.target.add_shape_delta(d.expressions[k], s * d.deltas[k], "ict");
  }
  c.source.kind = Animation::Kind::FullMesh;
  c.source.fps = 60;
  Animation truth;
  truth.fps = 60;
  for (int f = 0; f < F; ++f) {
    Positions expression = Positions::Zero(N.rows(), 3);
    for (size_t k = 0; k < d.deltas.size(); ++k) {
      const double w = o.gain * d.weights(f, static_cast<Eigen::Index>(k));
      if (w != 0.0) expression += w * d.deltas[k];
    }
    c.source.frame_numbers.push_back(f + 1);
    c.source.frames.push_back(source_person + expression);
    truth.frame_numbers.push_back(f + 1);
    truth.frames.push_back(s * (target_person + expression));
  }
  c.truth = truth;
  c.markers = ict_landmark_markers(d.landmarks);

  // The marker-only capture of the same performance.
  RetargetCase& mc = p.mocap;
  mc.target = c.target;
  mc.truth = c.truth;
  mc.markers = c.markers;
  mc.source.kind = Animation::Kind::MarkersOnly;
  mc.source.fps = 60;
  mc.source.frame_numbers = c.source.frame_numbers;
  for (Marker& m : mc.markers.markers) {
    m.source_marker = m.name;
    m.source_vertex = -1;
    mc.source.marker_names.push_back(m.name);
  }
  const Eigen::RowVector3d pivot = source_person.colwise().mean();
  const double deg = 3.141592653589793 / 180;
  auto capture = [&](const Positions& mesh_frame, const Eigen::Vector3d& angles,
                     const Eigen::Vector3d& shift) {
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(angles.z(), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(angles.y(), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(angles.x(), Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    Positions out(static_cast<Eigen::Index>(d.landmarks.size()), 3);
    for (size_t i = 0; i < d.landmarks.size(); ++i) {
      const Eigen::RowVector3d x = mesh_frame.row(d.landmarks[i]) - pivot;
      Eigen::RowVector3d y = (R * x.transpose()).transpose() + pivot + shift.transpose();
      for (int a = 0; a < 3; ++a) y(a) += o.noise_cm * rng.normal();
      out.row(static_cast<Eigen::Index>(i)) = y;
    }
    return out;
  };
  const Eigen::MatrixXd angles = smooth_motion(rng, F, o.head_degrees * deg);
  const Eigen::MatrixXd shifts = smooth_motion(rng, F, o.head_cm);
  for (int f = 0; f < F; ++f)
    mc.source.frames.push_back(capture(c.source.frames[static_cast<size_t>(f)],
                                       angles.row(f).transpose(), shifts.row(f).transpose()));
  const Eigen::Vector3d neutral_angles(rng.uniform(-3, 3) * deg, rng.uniform(-3, 3) * deg,
                                       rng.uniform(-3, 3) * deg);
  const Eigen::Vector3d neutral_shift(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5),
                                      rng.uniform(-0.5, 0.5));
  p.mocap_neutral = capture(source_person, neutral_angles, neutral_shift);
  // Nose bridge (27–30) and the eye corners (36, 39, 42, 45).
  for (int i : {27, 28, 29, 30, 36, 39, 42, 45})
    p.stable_markers.push_back("lm" + std::to_string(i));
  return p;
}

// The same pair with the oracle rig (all 53 shapes) as the target of its mesh case.
inline RetargetCase ict_pair_oracle_case(const IctPair& p) {
  RetargetCase c = p.mesh;
  c.target = p.oracle_target;
  return c;
}

}  // namespace fg::testing
