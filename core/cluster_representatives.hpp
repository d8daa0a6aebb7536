// Grouping of residuals for the clustered supplemental strategy: one representative per direction.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace fg {

// Groups the columns of `residuals` (#N×#C, one residual per candidate) into at most `k`
// clusters by direction (spherical k-means: cosine similarity, seeded by farthest point from the
// largest residual, deterministic), and returns per cluster the candidate with the largest norm:
// its residual, taken at weight ≤ 1, spans the others'. Zero columns are never chosen. Sorted by
// decreasing norm.
std::vector<int> cluster_representatives(const Eigen::MatrixXd& residuals, int k,
                                         int iterations = 25);

}  // namespace fg
