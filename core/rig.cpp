#include "core/rig.hpp"

#include <set>

#include "core/error.hpp"
#include "core/fresh_memory.hpp"

namespace fg {

int Regions::find(const std::string& name) const {
  for (size_t r = 0; r < names.size(); ++r)
    if (names[r] == name) return static_cast<int>(r);
  return -1;
}

std::vector<int> Regions::vertices_of(int r) const {
  std::vector<int> out;
  for (size_t v = 0; v < vertex_region.size(); ++v)
    if (vertex_region[v] == r) out.push_back(static_cast<int>(v));
  return out;
}

int Rig::find_shape(const std::string& name) const {
  for (size_t k = 0; k < shape_names.size(); ++k)
    if (shape_names[k] == name) return static_cast<int>(k);
  return -1;
}

void Rig::add_shape_delta(const std::string& name, Positions delta, const std::string& context) {
  if (name.empty()) throw InputError(context + ": a shape has an empty name");
  if (delta.rows() != neutral.V.rows()) {
    throw InputError(context + ": shape '" + name + "' has " + std::to_string(delta.rows()) +
                     " vertices but the neutral has " + std::to_string(neutral.V.rows()));
  }
  if (find_shape(name) >= 0) throw InputError(context + ": shape '" + name + "' appears twice");
  require_finite(delta, context + ": shape '" + name + "'");
  shape_names.push_back(name);
  deltas.push_back(std::move(delta));
}

void Rig::add_shape_positions(const std::string& name, const Positions& positions,
                              const std::string& context) {
  if (positions.rows() != neutral.V.rows()) {
    throw InputError(context + ": shape '" + name + "' has " + std::to_string(positions.rows()) +
                     " vertices but the neutral has " + std::to_string(neutral.V.rows()));
  }
  Positions delta(positions.rows(), 3);
  prepare_fresh_matrix(delta);
  delta = positions - neutral.V;
  add_shape_delta(name, std::move(delta), context);
}

Rig::Rig(const Rig& other)
    : neutral(other.neutral),
      shape_names(other.shape_names),
      regions(other.regions),
      description(other.description) {
  deltas.reserve(other.deltas.size());
  for (const Positions& delta : other.deltas) {
    Positions& copy = deltas.emplace_back(delta.rows(), delta.cols());
    prepare_fresh_matrix(copy);
    copy = delta;
  }
}

Rig& Rig::operator=(const Rig& other) {
  if (this != &other) *this = Rig(other);
  return *this;
}

Positions Rig::evaluate(const Eigen::VectorXd& w) const {
  Positions P = neutral.V;
  for (int k = 0; k < num_shapes(); ++k)
    if (w[k] != 0.0) P += w[k] * deltas[static_cast<size_t>(k)];
  return P;
}

Positions Rig::shape_positions(int k) const {
  return neutral.V + deltas[static_cast<size_t>(k)];
}

void Rig::validate(const std::string& context) const {
  neutral.validate(context + " (neutral)");
  if (shape_names.size() != deltas.size()) {
    throw InputError(context + ": " + std::to_string(shape_names.size()) + " shape names for " +
                     std::to_string(deltas.size()) + " shapes");
  }
  std::set<std::string> seen;
  for (size_t k = 0; k < deltas.size(); ++k) {
    const std::string& name = shape_names[k];
    if (name.empty()) throw InputError(context + ": shape " + std::to_string(k) + " has no name");
    if (!seen.insert(name).second)
      throw InputError(context + ": shape '" + name + "' appears twice");
    if (deltas[k].rows() != neutral.V.rows()) {
      throw InputError(context + ": shape '" + name + "' has " + std::to_string(deltas[k].rows()) +
                       " vertices but the neutral has " + std::to_string(neutral.V.rows()));
    }
    require_finite(deltas[k], context + ": shape '" + name + "'");
  }
  if (!regions.empty()) {
    if (regions.vertex_region.size() != static_cast<size_t>(neutral.V.rows())) {
      throw InputError(context + ": " + std::to_string(regions.vertex_region.size()) +
                       " region labels for " + std::to_string(neutral.V.rows()) + " vertices");
    }
    for (size_t v = 0; v < regions.vertex_region.size(); ++v) {
      const int r = regions.vertex_region[v];
      if (r < 0 || r >= static_cast<int>(regions.names.size())) {
        throw InputError(context + ": vertex " + std::to_string(v) + " has region index " +
                         std::to_string(r) + " out of range (" +
                         std::to_string(regions.names.size()) + " regions)");
      }
    }
  }
}

}  // namespace fg
