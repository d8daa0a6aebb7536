// Small rigs made in code for the I/O tests.
#pragma once

#include "core/rig.hpp"

namespace fg::testing {

// An n×n grid of quads ((n+1)² vertices) in the z = 0 plane, bumped so no coordinate is simple,
// with three shapes of distinct, non-dyadic deltas ("jawOpen", "mouthSmile_L", "browInnerUp").
inline Rig grid_rig(int n = 3) {
  Rig rig;
  const int side = n + 1;
  rig.neutral.V.resize(side * side, 3);
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x)
      rig.neutral.V.row(y * side + x) << x / 3.0, y * 0.7 - 1.1, 0.01 * x * y + 1e-7;
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      rig.neutral.face_sizes.push_back(4);
      rig.neutral.face_vertices.insert(
          rig.neutral.face_vertices.end(),
          {y * side + x, y * side + x + 1, (y + 1) * side + x + 1, (y + 1) * side + x});
    }
  }
  const char* names[] = {"jawOpen", "mouthSmile_L", "browInnerUp"};
  for (int k = 0; k < 3; ++k) {
    Positions delta = Positions::Zero(rig.neutral.V.rows(), 3);
    for (Eigen::Index v = k; v < delta.rows(); v += 2)
      delta.row(v) << 0.1 / (k + 3), -v / 7.0, 1e-3 * k;
    rig.add_shape_delta(names[k], delta, "grid_rig");
  }
  return rig;
}

}  // namespace fg::testing
