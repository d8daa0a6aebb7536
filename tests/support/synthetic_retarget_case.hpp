// Test support: a small retargeting case built from core types with a known answer. The target is
// a dome-shaped grid with six local "expressions" (three per region); the source has other
// proportions (a smooth non-affine map S of the target) and two more expressions the target lacks,
// each peaking at one known frame. Ground truth: the target posed with all eight expressions.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "core/retarget_case.hpp"
#include "tests/support/grid_mesh.hpp"

namespace fg::testing {

struct SyntheticRetargetCase {
  RetargetCase c;
  std::vector<int> missing_peak_frames;      // frame index where each missing expression peaks
  std::vector<std::string> missing_regions;  // its region
};

struct SyntheticRetargetOptions {
  int cells = 24;  // grid cells per side ((cells+1)² vertices)
  int frames = 40;
  int marker_step = 3;               // a marker every `marker_step` grid vertices
  bool triangulated_source = false;  // the source's faces differ from the target's
};

// The source's proportions: a smooth non-affine map (what the TPS has to learn).
inline Eigen::RowVector3d synthetic_source_map(const Eigen::RowVector3d& p) {
  return {1.15 * p.x() + 0.03 * p.y() * p.y() + 0.2, 0.95 * p.y() + 0.02 * p.x() * p.x() - 0.1,
          1.1 * p.z() + 0.03 * p.x()};
}

inline SyntheticRetargetCase synthetic_retarget_case(const SyntheticRetargetOptions& o = {}) {
  SyntheticRetargetCase out;
  RetargetCase& c = out.c;
  Mesh neutral = grid_mesh(o.cells, o.cells, 2.0 / o.cells);
  for (int v = 0; v < neutral.num_vertices(); ++v) {
    const double x = neutral.V(v, 0), y = neutral.V(v, 1);
    neutral.V(v, 2) = 0.6 * (1.0 - 0.5 * (x * x + y * y));
  }
  const int V = neutral.num_vertices();
  struct Bump {
    std::string name;
    double cx, cy;
    Eigen::RowVector3d direction;
    double amplitude;
  };
  const std::vector<Bump> bumps = {
      {"browRaise_L", -0.5, 0.5, {0, 0.3, 1}, 0.15},
      {"browRaise_R", 0.5, 0.5, {0, 0.3, 1}, 0.15},
      {"browFurrow", 0.0, 0.65, {0, -1, 0}, 0.12},
      {"jawOpen", 0.0, -0.55, {0, -1, 0.2}, 0.2},
      {"smile_L", -0.5, -0.4, {-1, 0.5, 0}, 0.12},
      {"smile_R", 0.5, -0.4, {1, 0.5, 0}, 0.12},
      // Missing from the target: a forehead push, and the lips pushed up (against jawOpen).
      {"foreheadPush", 0.0, 0.5, {0, 0.2, 1}, 0.25},
      {"lipsPushUp", 0.0, -0.6, {0, 0.8, 0.6}, 0.2},
  };
  const int base_shapes = 6;
  const double sigma2 = 0.3 * 0.3;
  std::vector<Positions> deltas;
  for (const Bump& b : bumps) {
    Positions d(V, 3);
    const Eigen::RowVector3d dir = b.direction.normalized();
    for (int v = 0; v < V; ++v) {
      const double dx = neutral.V(v, 0) - b.cx, dy = neutral.V(v, 1) - b.cy;
      d.row(v) = b.amplitude * std::exp(-(dx * dx + dy * dy) / sigma2) * dir;
    }
    deltas.push_back(d);
  }

  c.target.neutral = neutral;
  for (int k = 0; k < base_shapes; ++k)
    c.target.add_shape_delta(bumps[static_cast<size_t>(k)].name, deltas[static_cast<size_t>(k)],
                             "synthetic");
  c.target.regions.names = {"upper", "lower"};
  for (int v = 0; v < V; ++v) c.target.regions.vertex_region.push_back(neutral.V(v, 1) > 0 ? 0 : 1);

  auto map_all = [](const Positions& P) {
    Positions Q(P.rows(), 3);
    for (Eigen::Index v = 0; v < P.rows(); ++v) Q.row(v) = synthetic_source_map(P.row(v));
    return Q;
  };
  Mesh source_neutral = with_positions(neutral, map_all(neutral.V));
  if (o.triangulated_source) {
    const Triangles T = neutral.triangulate();
    source_neutral.face_sizes.assign(static_cast<size_t>(T.rows()), 3);
    source_neutral.face_vertices.assign(T.data(), T.data() + T.size());
  }
  // The same expressions on the source: moved by the linear part of the map (like a person's
  // deltas on another identity), not by the map itself, whose off-surface behaviour no warp
  // fitted on surface markers could know.
  std::vector<Positions> source_deltas;
  for (const Positions& d : deltas) {
    Positions sd(V, 3);
    sd.col(0) = 1.15 * d.col(0);
    sd.col(1) = 0.95 * d.col(1);
    sd.col(2) = 1.1 * d.col(2) + 0.03 * d.col(0);
    source_deltas.push_back(sd);
  }

  const int n = o.cells + 1;
  for (int j = 0; j <= o.cells; j += o.marker_step)
    for (int i = 0; i <= o.cells; i += o.marker_step) {
      Marker m;
      const int v = j * n + i;
      m.name = "m" + std::to_string(i) + "_" + std::to_string(j);
      m.source_vertex = v;
      m.target_vertex = v;
      m.region = neutral.V(v, 1) > 0 ? "upper" : "lower";
      c.markers.markers.push_back(m);
    }

  out.missing_peak_frames = {o.frames / 4, (7 * o.frames) / 10};
  out.missing_regions = {"upper", "lower"};
  c.source.kind = Animation::Kind::FullMesh;
  c.source.fps = 30;
  Animation truth;
  truth.fps = 30;
  for (int f = 0; f < o.frames; ++f) {
    Eigen::VectorXd w(static_cast<Eigen::Index>(bumps.size()));
    const double t = static_cast<double>(f) / o.frames;
    for (int k = 0; k < base_shapes; ++k)
      w[k] = 0.25 * (1.0 - std::cos(2.0 * M_PI * (t * (1 + k % 3) + 0.13 * k)));  // in [0, 0.5]
    for (int j = 0; j < 2; ++j) {
      const double z = (f - out.missing_peak_frames[static_cast<size_t>(j)]) / 2.0;
      w[base_shapes + j] = std::exp(-z * z);
    }
    Positions src = source_neutral.V, tgt = neutral.V;
    for (Eigen::Index k = 0; k < w.size(); ++k) {
      src += w[k] * source_deltas[static_cast<size_t>(k)];
      tgt += w[k] * deltas[static_cast<size_t>(k)];
    }
    c.source.frame_numbers.push_back(f + 1);
    c.source.frames.push_back(src);
    truth.frame_numbers.push_back(f + 1);
    truth.frames.push_back(tgt);
  }
  c.source_neutral = source_neutral;
  c.truth = truth;
  return out;
}

}  // namespace fg::testing
