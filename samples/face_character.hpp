// A sample character: proportions (frontal measures in cm, relief heights) and the map from the
// canonical face domain (face_layout.hpp) to its 3D skin. The skin is a smooth half head — a
// superelliptic sagittal profile swept by superelliptic cross-sections — warped so that the
// canonical landmark rows and the eye columns land on the character's own landmarks, plus relief
// (brow ridge, eye sockets and lids, nose, cheeks, lips, chin) along the surface normal.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/mesh.hpp"
#include "samples/face_grid.hpp"
#include "samples/face_layout.hpp"
#include "samples/monotone_cubic.hpp"

namespace fg::samples {

struct FaceProportions {
  // Frontal measures (cm).
  double face_half_width = 7.0;    // half width of the head at the cheekbones
  double chin_half_width = 3.3;    // half width at the bottom of the chin
  double eye_half_spacing = 3.1;   // midline to each eye centre
  double forehead_height = 6.5;    // eye line to the top of the forehead
  double nose_length = 4.8;        // eye line to the nose base
  double philtrum_length = 1.7;    // nose base to the mouth line
  double jaw_height = 5.6;         // mouth line to the bottom of the chin
  double profile_depth = 4.0;      // how far the forehead top and the chin fall back
  double head_depth_ratio = 0.95;  // depth of the half head at the sides / its half width
  // Relief heights along the normal (cm).
  double brow_ridge = 0.45;
  double eye_socket_depth = 0.6;
  double nose_protrusion = 1.9;
  double cheek_fullness = 0.6;
  double lip_fullness = 0.8;
  double chin_protrusion = 0.6;
  double muzzle = 0.9;  // forward bulge of the whole mouth area

  // Every field multiplied by its own factor uniform in [1 - spread, 1 + spread].
  FaceProportions jittered(std::uint64_t seed, double spread) const;
};

// The source character of the sample (human proportions) and the target (a stylised one: wider
// face, eyes set further apart, a shorter nose, a taller jaw) — deliberately not a uniform scale.
FaceProportions sample_source_proportions();
FaceProportions sample_target_proportions();

// Every field of FaceProportions with its name, in declaration order (for jitter and manifests).
struct ProportionField {
  const char* name;
  double FaceProportions::*member;
};
const std::vector<ProportionField>& proportion_fields();

class FaceCharacter {
 public:
  // Throws InputError if a measure is not positive or the eyes do not fit inside the face.
  FaceCharacter(const FaceLayout& layout, const FaceProportions& proportions);

  const FaceLayout& layout() const { return layout_; }
  const FaceProportions& proportions() const { return proportions_; }
  // face_half_width relative to the reference 7 cm: scales the cm amplitudes of expressions.
  double scale() const { return proportions_.face_half_width / 7.0; }

  // The smooth half-head surface at canonical (u, v), before relief.
  Eigen::RowVector3d base_point(double u, double v) const;
  // Unit outward normal of the base surface.
  Eigen::RowVector3d base_normal(double u, double v) const;
  // Relief height (cm) of the features at canonical (u, v).
  double relief(double u, double v) const;

  // The skin point that sits canonically at (u, v), slid over the head by (du, dv) and pushed out
  // by dh cm: base(u+du, v+dv) + (relief(u, v) + dh)·normal(u+du, v+dv). The relief travels with
  // the skin, so a lip corner pulled sideways stays a lip corner.
  Eigen::RowVector3d skin_point(double u, double v, double du = 0.0, double dv = 0.0,
                                double dh = 0.0) const;

  // The rest pose of every grid vertex: #V×3.
  Positions neutral(const FaceGrid& grid) const;

  // Centre of the jaw rotation (in front of the ears, a little above the nose base).
  Eigen::RowVector3d jaw_pivot() const { return jaw_pivot_; }

 private:
  Eigen::Vector2d profile(double theta) const;       // (Y, Z) of the sagittal superellipse
  Eigen::Vector2d profile_at_arc(double arc) const;  // the same, by arc length from its start
  double half_width(double arc) const;               // of the head, at that profile point

  FaceLayout layout_;
  FaceProportions proportions_;
  double radius_up_ = 0.0, radius_low_ = 0.0;   // vertical semi-axes of the profile above/below
  std::vector<Eigen::Vector2d> profile_table_;  // the profile at arc lengths i·arc_step_
  double arc_step_ = 1.0, arc_chin_ = 0.0;
  MonotoneCubic arc_of_v_{{0.0, 1.0}, {0.0, 1.0}};
  MonotoneCubic sigma_of_u_{{0.0, 1.0}, {0.0, 1.0}};
  Eigen::RowVector3d jaw_pivot_ = Eigen::RowVector3d::Zero();
};

}  // namespace fg::samples
