// The canonical face: a square parameter domain (u, v) ∈ [-1,1]² shared by every sample
// character. u runs across the face (+u is the character's left, like ARKit's _L), v from under
// the chin (-1) to the top of the forehead (+1). Features, holes, expressions and markers are
// placed here once; each character's proportions then warp this domain onto its own landmarks,
// so all characters share one topology and vertex i is the same anatomical point on each.
#pragma once

#include <array>

namespace fg::samples {

// An axis-aligned ellipse in (u, v).
struct CanonicalEllipse {
  double center_u = 0.0, center_v = 0.0, radius_u = 1.0, radius_v = 1.0;

  // Normalised elliptic radius: < 1 inside, 1 on the rim.
  double rho(double u, double v) const;
};

struct FaceLayout {
  int columns = 101;  // grid vertices along u
  int rows = 91;      // grid vertices along v

  // Landmark rows (v) and columns (u) of the canonical face.
  double chin_v = -0.82;       // lowest point of the chin (the profile turns under it below)
  double mouth_v = -0.45;      // the line between the lips
  double nose_base_v = -0.17;  // where the nose meets the upper lip
  double eye_v = 0.22;         // eye centres
  double brow_v = 0.40;        // eyebrows
  double eye_u = 0.30;         // eye centres at ±eye_u

  double eye_radius_u = 0.13, eye_radius_v = 0.042;      // eye openings
  double mouth_radius_u = 0.20, mouth_radius_v = 0.022;  // mouth opening (lip corners at ±u)

  // Vertices with v above this are in region "upper" (eyes, brows, forehead, nose bridge), the
  // others in "lower" (nose tip, mouth, cheeks, jaw).
  double region_split_v = 0.03;

  CanonicalEllipse eye_hole(int side) const {  // side +1: left eye, -1: right eye
    return {side * eye_u, eye_v, eye_radius_u, eye_radius_v};
  }
  CanonicalEllipse mouth_hole() const { return {0.0, mouth_v, mouth_radius_u, mouth_radius_v}; }
  // The holes in a fixed order: left eye, right eye, mouth.
  std::array<CanonicalEllipse, 3> holes() const {
    return {eye_hole(+1), eye_hole(-1), mouth_hole()};
  }
};

}  // namespace fg::samples
