// RMS and maximum of a residual at markers (a marker-matrix column, core/marker_basis.hpp) or
// over the rows of an error field.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/mesh.hpp"

namespace fg {

// RMS and maximum over markers of the per-marker error norm, for marker-matrix column `error`
// (#3M) restricted to `markers` (indices; all markers when empty).
struct ErrorStats {
  double rms = 0;
  double max = 0;
};
ErrorStats marker_error_stats(const Eigen::Ref<const Eigen::VectorXd>& error,
                              const std::vector<int>& markers = {});
// The same over rows of a #N×3 error field (all rows when empty).
ErrorStats point_error_stats(const Positions& error, const std::vector<int>& rows = {});

}  // namespace fg
