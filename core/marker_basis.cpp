#include "core/marker_basis.hpp"

#include <algorithm>
#include <string>

#include "core/error.hpp"

namespace fg {

Eigen::MatrixXd marker_basis(const Rig& rig, const std::vector<int>& marker_vertices,
                             const MarkerRegions& regions,
                             const std::vector<std::vector<int>>& shape_regions) {
  Eigen::MatrixXd B(3 * static_cast<Eigen::Index>(marker_vertices.size()), rig.num_shapes());
  for (int k = 0; k < rig.num_shapes(); ++k)
    B.col(k) = marker_basis_column(
        rig.deltas[static_cast<size_t>(k)], marker_vertices, regions,
        shape_regions.empty() ? nullptr : &shape_regions[static_cast<size_t>(k)]);
  return B;
}

Eigen::VectorXd marker_basis_column(const Positions& delta, const std::vector<int>& marker_vertices,
                                    const MarkerRegions& regions,
                                    const std::vector<int>* regions_of_shape) {
  const int M = static_cast<int>(marker_vertices.size());
  Eigen::VectorXd column(3 * M);
  for (int m = 0; m < M; ++m) {
    const bool inside =
        !regions_of_shape ||
        std::find(regions_of_shape->begin(), regions_of_shape->end(),
                  regions.marker_region[static_cast<size_t>(m)]) != regions_of_shape->end();
    for (int a = 0; a < 3; ++a)
      column(3 * m + a) = inside ? delta(marker_vertices[static_cast<size_t>(m)], a) : 0.0;
  }
  return column;
}

Eigen::MatrixXd marker_delta_columns(const std::vector<Positions>& frame_markers,
                                     const Positions& neutral_markers) {
  const Eigen::Index M = neutral_markers.rows();
  Eigen::MatrixXd D(3 * M, static_cast<Eigen::Index>(frame_markers.size()));
  for (size_t f = 0; f < frame_markers.size(); ++f) {
    if (frame_markers[f].rows() != M) {
      throw InputError("frame " + std::to_string(f) + " has " +
                       std::to_string(frame_markers[f].rows()) + " markers, the neutral " +
                       std::to_string(M));
    }
    const Positions delta = frame_markers[f] - neutral_markers;
    D.col(static_cast<Eigen::Index>(f)) = Eigen::Map<const Eigen::VectorXd>(delta.data(), 3 * M);
  }
  return D;
}

Positions marker_rows(const Eigen::Ref<const Eigen::VectorXd>& column,
                      const std::vector<int>& markers) {
  Positions out(static_cast<Eigen::Index>(markers.size()), 3);
  for (size_t i = 0; i < markers.size(); ++i)
    out.row(static_cast<Eigen::Index>(i)) = column.segment<3>(3 * markers[i]).transpose();
  return out;
}

}  // namespace fg
