#include "core/error_stats.hpp"

#include <algorithm>
#include <cmath>

namespace fg {

ErrorStats marker_error_stats(const Eigen::Ref<const Eigen::VectorXd>& error,
                              const std::vector<int>& markers) {
  ErrorStats s;
  const int M = static_cast<int>(error.size() / 3);
  const int n = markers.empty() ? M : static_cast<int>(markers.size());
  if (n == 0) return s;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const int m = markers.empty() ? i : markers[static_cast<size_t>(i)];
    const double e2 = error.segment<3>(3 * m).squaredNorm();
    sum += e2;
    s.max = std::max(s.max, std::sqrt(e2));
  }
  s.rms = std::sqrt(sum / n);
  return s;
}

ErrorStats point_error_stats(const Positions& error, const std::vector<int>& rows) {
  ErrorStats s;
  const int n = rows.empty() ? static_cast<int>(error.rows()) : static_cast<int>(rows.size());
  if (n == 0) return s;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double e2 = error.row(rows.empty() ? i : rows[static_cast<size_t>(i)]).squaredNorm();
    sum += e2;
    s.max = std::max(s.max, std::sqrt(e2));
  }
  s.rms = std::sqrt(sum / n);
  return s;
}

}  // namespace fg
