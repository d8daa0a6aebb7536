// Test helper: a full-mesh case's performance as a mocap system sees it — the source at the
// markers' source vertices only, each marker named as its correspondence, under a rigid head
// motion (a turn of up to 0.2 rad and a drift of a few units) — for marker-only retargets.
#pragma once

#include <Eigen/Geometry>
#include <cmath>

#include "core/retarget_case.hpp"
#include "core/rigid_fit.hpp"

namespace fg::testing {

// The capture of `c` (a FullMesh source with a source neutral). `neutral`, if given, receives the
// source neutral at the markers (#M×3, a separate neutral capture).
inline RetargetCase marker_capture(const RetargetCase& c, Positions* neutral = nullptr) {
  RetargetCase mocap = c;
  mocap.source_neutral.reset();
  mocap.source.kind = Animation::Kind::MarkersOnly;
  const std::vector<int> rows = c.markers.source_vertices();
  for (const Marker& m : mocap.markers.markers) mocap.source.marker_names.push_back(m.name);
  for (Marker& m : mocap.markers.markers) {
    m.source_marker = m.name;
    m.source_vertex = -1;
  }
  auto at_markers = [&](const Positions& frame) {
    Positions P(static_cast<Eigen::Index>(rows.size()), 3);
    for (size_t i = 0; i < rows.size(); ++i)
      P.row(static_cast<Eigen::Index>(i)) = frame.row(rows[i]);
    return P;
  };
  for (size_t f = 0; f < mocap.source.frames.size(); ++f) {
    RigidTransform head;
    head.rotation = Eigen::AngleAxisd(0.2 * std::sin(0.3 * static_cast<double>(f)),
                                      Eigen::Vector3d(0.3, 1, 0.1).normalized())
                        .toRotationMatrix();
    head.translation << 0.1 * static_cast<double>(f) / 40, -0.05,
        0.02 * std::cos(static_cast<double>(f));
    mocap.source.frames[f] = head.apply(at_markers(c.source.frames[f]));
  }
  if (neutral) *neutral = at_markers(c.source_neutral->V);
  return mocap;
}

}  // namespace fg::testing
