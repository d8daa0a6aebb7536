// Blendshape rig: a neutral mesh plus named shapes stored as deltas, and per-vertex regions.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/mesh.hpp"
#include "core/rig_description.hpp"

namespace fg {

// Per-vertex region labels (the paper's upper / lower face split, or any named set).
struct Regions {
  std::vector<std::string> names;  // #R region names, e.g. {"upper", "lower"}
  std::vector<int> vertex_region;  // #V: index into `names` for each vertex

  bool empty() const { return names.empty(); }
  // Index of region `name`, or -1.
  int find(const std::string& name) const;
  // Vertex indices labelled with region `r`.
  std::vector<int> vertices_of(int r) const;
};

struct Rig {
  Mesh neutral;                          // rest pose
  std::vector<std::string> shape_names;  // #K unique names
  std::vector<Positions> deltas;         // #K, each #V×3: shape − neutral
  Regions regions;                       // optional (names empty when absent)
  // Limits, gains and relations of the shapes, by name (core/rig_description.hpp; read from
  // the rig.json beside the rig). Shapes it does not name (e.g. supplemental ones) take the
  // defaults: weights in [0, 1].
  RigDescription description;

  Rig() = default;
  // A copy's deltas (tens of MB) are made resident at once (prepare_fresh_memory) before they are
  // written, rather than faulted in 4 KB at a time: a copy is written in full. It copies every
  // member by name (rig.cpp): a new member is added there too.
  Rig(const Rig& other);
  Rig& operator=(const Rig& other);
  Rig(Rig&&) noexcept = default;
  Rig& operator=(Rig&&) noexcept = default;
  ~Rig() = default;

  int num_shapes() const { return static_cast<int>(deltas.size()); }
  int num_vertices() const { return neutral.num_vertices(); }

  // Index of shape `name`, or -1.
  int find_shape(const std::string& name) const;

  // Adds a shape from full positions (#V×3); throws InputError naming `context` if the vertex
  // count differs from the neutral's or the name is already used.
  void add_shape_positions(const std::string& name, const Positions& positions,
                           const std::string& context);
  // Adds a shape from a delta (#V×3), with the same checks.
  void add_shape_delta(const std::string& name, Positions delta, const std::string& context);

  // neutral + Σ_k w_k · delta_k. `w` has #K entries.
  Positions evaluate(const Eigen::VectorXd& w) const;

  // Full positions of shape k (neutral + delta_k).
  Positions shape_positions(int k) const;

  // Throws InputError naming `context` on: invalid neutral, delta size mismatch, non-finite
  // deltas, duplicate or empty shape names, region labels whose count differs from #V or whose
  // index is out of range.
  void validate(const std::string& context) const;
};

}  // namespace fg
