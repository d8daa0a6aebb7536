#include "core/mesh_symmetry.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>
#include <vector>

#include "core/error.hpp"

namespace fg {
namespace {

struct Plane {
  Eigen::Vector3d normal;
  double offset = 0;
};

Positions reflect_points(const Positions& P, const Plane& plane) {
  Positions Q = P;
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const Eigen::Vector3d p = P.row(i).transpose();
    Q.row(i) = (p - 2.0 * (plane.normal.dot(p) - plane.offset) * plane.normal).transpose();
  }
  return Q;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

// The plane of the pairs (vertex, surface point its reflection landed on): the pairs' difference
// vectors are along the normal and their midpoints on the plane. Pairs farther apart than 3× the
// median landing distance are left out: where the mesh's outline is not symmetric (a cut neck, one
// ear), a reflection lands on the border and says nothing of the plane.
// P: the points whose reflections were matched (#P×3); V: the surface's vertices.
Plane refit(const Positions& P, const Positions& V, const SurfaceCorrespondence& c,
            const Plane& previous) {
  const Positions S = c.interpolate(V);
  const double trim =
      3.0 * median(std::vector<double>(c.distance.data(), c.distance.data() + c.distance.size()));
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  std::vector<Eigen::Index> kept;
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    if (c.distance(i) > trim) continue;
    const Eigen::Vector3d u = (P.row(i) - S.row(i)).transpose();
    scatter += u * u.transpose();
    kept.push_back(i);
  }
  if (kept.empty()) return previous;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
  Eigen::Vector3d n = eigen.eigenvectors().col(2);
  if (!(eigen.eigenvalues()(2) > 0)) return previous;  // every pair already coincides
  if (n.dot(previous.normal) < 0) n = -n;
  double offset = 0;
  for (Eigen::Index i : kept) offset += n.dot(0.5 * (P.row(i) + S.row(i)).transpose());
  return {n, offset / static_cast<double>(kept.size())};
}

double rms(const Eigen::VectorXd& x) {
  return x.size() ? std::sqrt(x.squaredNorm() / static_cast<double>(x.size())) : 0.0;
}

}  // namespace

MeshSymmetry find_mesh_symmetry(const Mesh& neutral, int iterations) {
  const Positions& V = neutral.V;
  if (V.rows() < 3 || neutral.face_sizes.empty())
    throw InputError("mesh symmetry: the mesh needs at least 3 vertices and a face");
  const Eigen::RowVector3d centroid = V.colwise().mean();
  const Positions centred = V.rowwise() - centroid;
  const Eigen::Matrix3d covariance = centred.transpose() * centred;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> axes(covariance);
  const double diagonal = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
  const double scale = diagonal > 0 ? diagonal : 1.0;

  // The plane is found on an even sample of about kSample vertices (a plane has 3 degrees of
  // freedom; the closest-point queries are the cost, and a reflection across a wrong axis lands
  // far from the surface, where each query searches long), and only the final correspondence
  // takes every vertex.
  auto even_sample = [&](Eigen::Index count) {
    const Eigen::Index stride = std::max<Eigen::Index>(1, V.rows() / count);
    Positions sample((V.rows() + stride - 1) / stride, 3);
    for (Eigen::Index i = 0; i < sample.rows(); ++i) sample.row(i) = V.row(i * stride);
    return sample;
  };
  // Telling the axes apart needs few points.
  const Positions coarse = even_sample(128);
  const Positions sample = even_sample(1500);

  const ClosestPointLocator surface(neutral);
  // Each principal axis is tried once at the centroid; the best one is refined.
  Plane best;
  double best_coarse = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const Plane plane{axes.eigenvectors().col(a),
                      axes.eigenvectors().col(a).dot(centroid.transpose())};
    // Nearest vertex, by brute force: a wrong axis reflects points far off the surface, where
    // the closest-point grid searches long (0.6 ms a point on the ICT face).
    const Positions reflected = reflect_points(coarse, plane);
    Eigen::VectorXd nearest(reflected.rows());
    for (Eigen::Index i = 0; i < reflected.rows(); ++i)
      nearest(i) = std::sqrt((V.rowwise() - reflected.row(i)).rowwise().squaredNorm().minCoeff());
    const double e = rms(nearest);
    if (e < best_coarse) {
      best_coarse = e;
      best = plane;
    }
  }
  SurfaceCorrespondence best_match = surface.find(reflect_points(sample, best));
  double best_rms = rms(best_match.distance);
  for (int it = 0; it < iterations; ++it) {
    const Plane next = refit(sample, V, best_match, best);
    SurfaceCorrespondence c = surface.find(reflect_points(sample, next));
    const double e = rms(c.distance);
    const bool moved = (next.normal - best.normal).norm() > 1e-9 ||
                       std::abs(next.offset - best.offset) > 1e-9 * scale;
    if (!(e <= best_rms)) break;  // the refit no longer improves the match
    best_rms = e;
    best = next;
    best_match = std::move(c);
    if (!moved) break;
  }
  MeshSymmetry s;
  s.normal = best.normal;
  s.offset = best.offset;
  s.mirror = surface.find(reflect_points(V, best));
  s.mismatch = rms(s.mirror.distance) / scale;
  return s;
}

Positions mirror_field(const MeshSymmetry& symmetry, const Positions& field) {
  if (field.rows() != symmetry.mirror.size())
    throw InputError("mirror field: " + std::to_string(field.rows()) + " rows, the mesh has " +
                     std::to_string(symmetry.mirror.size()) + " vertices");
  Positions M = symmetry.mirror.interpolate(field);
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    M.row(i) = symmetry.reflect_vector(M.row(i).transpose()).transpose();
  return M;
}

namespace {

bool is_separator(char c) {
  return c == '_' || c == '.' || c == '-' || c == ' ' || c == ':';
}
bool is_upper(char c) {
  return std::isupper(static_cast<unsigned char>(c)) != 0;
}
bool is_lower(char c) {
  return std::islower(static_cast<unsigned char>(c)) != 0;
}
bool is_digit(char c) {
  return std::isdigit(static_cast<unsigned char>(c)) != 0;
}

std::string lowered(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// `word` spelled with the case pattern of `like` (ALL CAPS, Capitalised or lower).
std::string with_case_of(const std::string& like, std::string word) {
  const bool all_upper = std::all_of(like.begin(), like.end(), is_upper);
  for (size_t i = 0; i < word.size(); ++i)
    if (all_upper || (i == 0 && is_upper(like[0])))
      word[i] = static_cast<char>(std::toupper(static_cast<unsigned char>(word[i])));
  return word;
}

}  // namespace

std::string mirrored_shape_name(const std::string& name) {
  const std::string lower = lowered(name);
  size_t best_pos = std::string::npos, best_len = 0;
  std::string best_replacement;
  auto consider = [&](size_t pos, size_t len, std::string replacement) {
    if (best_pos == std::string::npos || pos > best_pos) {
      best_pos = pos;
      best_len = len;
      best_replacement = std::move(replacement);
    }
  };
  // Whole words: Left / Right at a separator, a camel-case hump or an end.
  for (const auto& [word, other] :
       std::array<std::pair<const char*, const char*>, 2>{{{"left", "right"}, {"right", "left"}}}) {
    const size_t len = std::char_traits<char>::length(word);
    for (size_t pos = lower.find(word); pos != std::string::npos; pos = lower.find(word, pos + 1)) {
      const size_t end = pos + len;
      const bool starts = pos == 0 || is_separator(name[pos - 1]) || is_digit(name[pos - 1]) ||
                          (is_upper(name[pos]) && is_lower(name[pos - 1]));
      const bool ends = end == name.size() || is_separator(name[end]) || is_digit(name[end]) ||
                        (is_upper(name[end]) && !is_upper(name[pos + 1]));
      if (starts && ends) consider(pos, len, with_case_of(name.substr(pos, len), other));
    }
  }
  // Single letters: L / R between separators or ends (eyeBlink_L, L_cheek, brow.L), or a capital
  // at the very end after a lower-case letter (eyeBlinkL).
  for (size_t pos = 0; pos < name.size(); ++pos) {
    const char c = name[pos];
    const char flat = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (flat != 'l' && flat != 'r') continue;
    const bool before = pos == 0 || is_separator(name[pos - 1]);
    const bool after = pos + 1 == name.size() || is_separator(name[pos + 1]);
    const bool camel_end =
        pos + 1 == name.size() && pos > 0 && is_upper(c) && is_lower(name[pos - 1]);
    if ((before && after && name.size() > 1) || camel_end) {
      const char swapped = flat == 'l' ? 'r' : 'l';
      consider(pos, 1,
               std::string(1, is_upper(c) ? static_cast<char>(std::toupper(swapped)) : swapped));
    }
  }
  if (best_pos == std::string::npos) return {};
  return name.substr(0, best_pos) + best_replacement + name.substr(best_pos + best_len);
}

std::vector<MirrorCandidate> missing_mirror_shapes(const Rig& rig, const MeshSymmetry& symmetry,
                                                   double same_fraction) {
  std::vector<MirrorCandidate> out;
  for (int k = 0; k < rig.num_shapes(); ++k) {
    const Positions& delta = rig.deltas[static_cast<size_t>(k)];
    const double size = delta.norm();
    if (!(size > 0)) continue;
    const std::string named = mirrored_shape_name(rig.shape_names[static_cast<size_t>(k)]);
    if (!named.empty() && rig.find_shape(named) >= 0) continue;
    Positions image = mirror_field(symmetry, delta);
    bool present = false;
    for (int j = 0; j < rig.num_shapes() && !present; ++j)
      present = (image - rig.deltas[static_cast<size_t>(j)]).norm() <= same_fraction * size;
    if (present) continue;
    // A side-named image's name is free (checked above); "<name>_mirror" may not be.
    const std::string base =
        named.empty() ? rig.shape_names[static_cast<size_t>(k)] + "_mirror" : named;
    std::string name = base;
    for (int n = 2; rig.find_shape(name) >= 0; ++n) name = base + "_" + std::to_string(n);
    out.push_back({k, std::move(name), std::move(image)});
  }
  return out;
}

}  // namespace fg
