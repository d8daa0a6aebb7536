// What a rig's author says about its shapes, beyond their geometry: per-shape limits and gains,
// exclusive groups, symmetry pairs and shapes the solve leaves out. Stored in a JSON file beside
// the rig (rig_description_path, core/io/rig_description.hpp) and carried by Rig::description.
//
// The file (every key optional; unknown keys and shape names the rig lacks are errors):
//   {
//     "shapes": {                          per shape; absent shapes: min 0, max 1, gain 1, offset 0
//       "jawOpen":  {"min": 0, "max": 1.4},           range extension: weights may reach 1.4
//       "eyeBlink_L": {"multiplier": 1.2, "offset": 0.05}   the output weight is
//     },                                              multiplier·w + offset, inside [min, max]
//     "exclusive": [["eyeBlink_L", "eyeWide_L"],      at most one shape of a group is above 0
//                   ["mouthSmile_L", "mouthFrown_L", "mouthPucker"]],
//     "symmetry": [{"left": "browDown_L", "right": "browDown_R", "weight": 2}],
//                                                     soft ½·s·weight·(w_left − w_right)²
//     "inactive": ["tongueOut"],                      held at their rest value (weight 0)
//     "default_relations": true                       also the ARKit/ICT defaults below
//   }
// Default relations (default_relations true, for the shapes the rig has, ICT "_L"/"_R" or ARKit
// "Left"/"Right" spellings, first letter in either case): exclusive eyeBlink↔eyeWide and
// mouthSmile↔mouthFrown on each side, jawLeft↔jawRight, mouthLeft↔mouthRight; every left/right
// pair of names as a symmetry pair of weight 1. Explicit entries for the same shapes win.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

namespace fg {

struct ShapeLimit {
  double min = 0.0;  // output weight bounds (the limits the solve keeps, gains included)
  double max = 1.0;
  // The output weight is multiplier·w + offset where w is the fitted one; the solve fits the
  // output directly, so it stays within [min, max] (gains are folded into the objective, not
  // applied after it).
  double multiplier = 1.0;
  double offset = 0.0;

  bool is_default() const { return min == 0.0 && max == 1.0 && multiplier == 1.0 && offset == 0.0; }
  bool operator==(const ShapeLimit&) const = default;
};

struct SymmetryPair {
  std::string left, right;
  double weight = 1.0;  // relative to the solve's symmetry strength
  bool operator==(const SymmetryPair&) const = default;
};

struct RigDescription {
  std::map<std::string, ShapeLimit> shapes;         // per shape name
  std::vector<std::vector<std::string>> exclusive;  // groups of ≥ 2 names
  std::vector<SymmetryPair> symmetry;
  std::vector<std::string> inactive;
  bool default_relations = true;

  // No explicit entry (the defaults, as for a rig without a file).
  bool empty() const {
    return shapes.empty() && exclusive.empty() && symmetry.empty() && inactive.empty() &&
           default_relations;
  }
  bool operator==(const RigDescription&) const = default;
};

// The description in index form for a list of shape names (#K, e.g. a rig's shapes with the
// supplemental ones appended): names the description has but the list lacks are skipped.
struct ShapeRelations {
  Eigen::VectorXd lower, upper;             // #K output weight bounds
  Eigen::VectorXd multiplier, offset;       // #K gains (output = multiplier·w + offset)
  std::vector<char> active;                 // #K 0: held at clamp(offset, lower, upper)
  std::vector<std::vector<int>> exclusive;  // groups of shape indices, each sorted, size ≥ 2
  struct Symmetry {
    int left = -1, right = -1;
    double weight = 1.0;
  };
  std::vector<Symmetry> symmetry;

  int size() const { return static_cast<int>(lower.size()); }
  // Bounds [0, 1], unit gains, every shape active: the plain solve.
  bool default_limits() const;
};

ShapeRelations resolve_shape_relations(const RigDescription& description,
                                       const std::vector<std::string>& shape_names);

// The default relations alone (see the file comment) for `shape_names`.
RigDescription default_rig_description(const std::vector<std::string>& shape_names);

}  // namespace fg
