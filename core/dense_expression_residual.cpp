#include "core/dense_expression_residual.hpp"

namespace fg {

Positions dense_expression_residual(const SurfaceCorrespondence& correspondence,
                                    const Positions& source_delta, const Positions& predicted_delta,
                                    const std::vector<int>& vertices) {
  Positions out(static_cast<Eigen::Index>(vertices.size()), 3);
  for (size_t i = 0; i < vertices.size(); ++i) {
    const int v = vertices[i];
    Eigen::RowVector3d s = Eigen::RowVector3d::Zero();
    for (int c = 0; c < 3; ++c)
      s += correspondence.barycentric(v, c) * source_delta.row(correspondence.corners(v, c));
    out.row(static_cast<Eigen::Index>(i)) = s - predicted_delta.row(v);
  }
  return out;
}

}  // namespace fg
