// The expression shapes of the sample faces, ARKit/ICT-named. Each is a smooth, compactly
// supported skin motion defined on the canonical face (face_layout.hpp) — a slide over the head,
// a push along the normal, or the jaw's rotation — so every character performs it in its own
// proportions: the target's smile is its own smile, not the source's displacements.
#pragma once

#include <string>
#include <vector>

#include "core/mesh.hpp"
#include "samples/face_character.hpp"
#include "samples/face_grid.hpp"

namespace fg::samples {

struct SampleExpression {
  std::string name;    // e.g. "mouthSmile_L"
  bool in_target_rig;  // false: only the source rig has it (the target lacks it)
};

// The 19 sample expressions: the 14 both rigs have (jaw open, smile, frown, stretch, brows,
// blinks), then the 5 the target lacks (mouthPucker, mouthFunnel, cheekPuff_L/R, noseSneer_L).
const std::vector<SampleExpression>& sample_expressions();

// Motion of the skin point at canonical (u, v) for a full-weight expression.
struct SkinMotion {
  double du = 0.0, dv = 0.0;  // slide over the head, canonical units
  double dh = 0.0;            // push along the normal, cm on the 7 cm reference face
  double jaw = 0.0;           // share of the jaw rotation in [0, 1]
  bool moves() const { return du != 0.0 || dv != 0.0 || dh != 0.0 || jaw != 0.0; }
};

// `expression` indexes sample_expressions(). Zero outside the expression's support.
SkinMotion expression_motion(int expression, const FaceLayout& layout, double u, double v);

// The character's full positions for `expression` at weight 1: #V×3 over the grid's vertices.
// `neutral` (#V×3) is character.neutral(grid); vertices the motion does not reach keep it exactly.
Positions expression_positions(const FaceCharacter& character, const FaceGrid& grid,
                               const Positions& neutral, int expression);

}  // namespace fg::samples
