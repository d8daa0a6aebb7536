#include "ui/views/render_geometry.hpp"

#include <Eigen/Geometry>
#include <algorithm>

namespace fg::ui {

Positions vertex_normals(const Mesh& topology, const Positions& V) {
  Positions N = Positions::Zero(V.rows(), 3);
  const std::vector<int> offsets = topology.face_offsets();
  for (int f = 0; f < topology.num_faces(); ++f) {
    // Newell's normal: twice the polygon's vector area, so larger faces weigh more.
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    const int begin = offsets[f], size = topology.face_sizes[f];
    for (int c = 0; c < size; ++c) {
      const Eigen::Vector3d a = V.row(topology.face_vertices[begin + c]).transpose();
      const Eigen::Vector3d b = V.row(topology.face_vertices[begin + (c + 1) % size]).transpose();
      n += a.cross(b);
    }
    for (int c = 0; c < size; ++c) N.row(topology.face_vertices[begin + c]) += n.transpose();
  }
  for (Eigen::Index v = 0; v < N.rows(); ++v) {
    const double length = N.row(v).norm();
    if (length > 0) N.row(v) /= length;
  }
  return N;
}

std::array<Eigen::Vector3d, 2> bounds_of(const Positions& P) {
  if (P.rows() == 0) return {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  return {P.colwise().minCoeff().transpose(), P.colwise().maxCoeff().transpose()};
}

RenderGeometry build_render_geometry(const Mesh& topology, const Positions& V,
                                     const std::vector<int>& vertex_region,
                                     const Eigen::VectorXf& vertex_heat) {
  const bool heat = vertex_heat.size() == V.rows();
  RenderGeometry geometry;
  const Positions N = vertex_normals(topology, V);
  const std::vector<int> offsets = topology.face_offsets();
  geometry.corners.reserve(3 * topology.face_vertices.size());
  auto corner = [&](int v, std::array<float, 3> edge) {
    RenderVertex out;
    for (int a = 0; a < 3; ++a) {
      out.position[a] = static_cast<float>(V(v, a));
      out.normal[a] = static_cast<float>(N(v, a));
    }
    out.edge = edge;
    out.region = vertex_region.empty() ? -1.0f : static_cast<float>(vertex_region[v]);
    out.heat = heat ? std::clamp(vertex_heat(v), 0.0f, 1.0f) : -1.0f;
    geometry.corners.push_back(out);
  };
  for (int f = 0; f < topology.num_faces(); ++f) {
    const int begin = offsets[f], size = topology.face_sizes[f];
    const int* corners = &topology.face_vertices[begin];
    // Fan triangle (0, t, t+1): its edge (0, t) is a diagonal unless t == 1, and its edge
    // (t+1, 0) one unless it closes the polygon. The edge opposite corner i is where edge_i = 0.
    for (int t = 1; t + 1 < size; ++t) {
      const float hide_01 = t == 1 ? 0.0f : 1.0f;         // opposite corner 2
      const float hide_20 = t + 2 == size ? 0.0f : 1.0f;  // opposite corner 1
      corner(corners[0], {1, hide_20, hide_01});
      corner(corners[t], {0, 1 + hide_20, hide_01});
      corner(corners[t + 1], {0, hide_20, 1 + hide_01});
    }
  }
  const auto [lo, hi] = bounds_of(V);
  geometry.lo = lo;
  geometry.hi = hi;
  return geometry;
}

}  // namespace fg::ui
