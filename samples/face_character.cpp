#include "samples/face_character.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "samples/sample_random.hpp"

namespace fg::samples {

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr double kProfileExponent = 4.0;  // sagittal superellipse: flat front, rounded top/chin
constexpr double kCrossExponent = 2.0;    // circular cross-sections (no singular midline)
constexpr double kMaxAzimuth = 85.0 * kDegree;        // the mask reaches to just before the ears
constexpr double kThetaUnderChin = -105.0 * kDegree;  // v = -1: under the chin, towards the neck
constexpr double kThetaChin = -90.0 * kDegree;        // lowest point of the chin
constexpr double kThetaTop = 75.0 * kDegree;          // v = +1: top of the forehead

// sign(x)·|x|^p
double signed_power(double x, double p) {
  return std::copysign(std::pow(std::abs(x), p), x);
}

double smoothstep(double edge0, double edge1, double x) {
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// A smooth compact dome: (1 - ρ²)^power inside the ellipse, 0 outside (C2 at the rim for
// power 3, so no shading crease shows where a feature ends).
double dome(double u, double v, double cu, double cv, double ru, double rv, double power = 3.0) {
  const double a = (u - cu) / ru, b = (v - cv) / rv;
  const double r2 = a * a + b * b;
  return r2 < 1.0 ? std::pow(1.0 - r2, power) : 0.0;
}

}  // namespace

const std::vector<ProportionField>& proportion_fields() {
  static const std::vector<ProportionField> fields = {
      {"face_half_width", &FaceProportions::face_half_width},
      {"chin_half_width", &FaceProportions::chin_half_width},
      {"eye_half_spacing", &FaceProportions::eye_half_spacing},
      {"forehead_height", &FaceProportions::forehead_height},
      {"nose_length", &FaceProportions::nose_length},
      {"philtrum_length", &FaceProportions::philtrum_length},
      {"jaw_height", &FaceProportions::jaw_height},
      {"profile_depth", &FaceProportions::profile_depth},
      {"head_depth_ratio", &FaceProportions::head_depth_ratio},
      {"brow_ridge", &FaceProportions::brow_ridge},
      {"eye_socket_depth", &FaceProportions::eye_socket_depth},
      {"nose_protrusion", &FaceProportions::nose_protrusion},
      {"cheek_fullness", &FaceProportions::cheek_fullness},
      {"lip_fullness", &FaceProportions::lip_fullness},
      {"chin_protrusion", &FaceProportions::chin_protrusion},
      {"muzzle", &FaceProportions::muzzle},
  };
  return fields;
}

FaceProportions FaceProportions::jittered(std::uint64_t seed, double spread) const {
  SampleRandom random(seed);
  FaceProportions out = *this;
  for (const ProportionField& field : proportion_fields())
    out.*field.member *= random.uniform(1.0 - spread, 1.0 + spread);
  return out;
}

FaceProportions sample_source_proportions() {
  return FaceProportions{};
}

FaceProportions sample_target_proportions() {
  FaceProportions p;
  p.face_half_width = 8.2;  // ×1.17
  p.chin_half_width = 4.3;
  p.eye_half_spacing = 4.1;  // ×1.32
  p.forehead_height = 7.0;
  p.nose_length = 3.5;  // ×0.73
  p.philtrum_length = 1.5;
  p.jaw_height = 7.2;  // ×1.29
  p.profile_depth = 4.4;
  p.brow_ridge = 0.35;
  p.eye_socket_depth = 0.5;
  p.nose_protrusion = 1.6;
  p.cheek_fullness = 0.9;
  p.lip_fullness = 0.85;
  p.chin_protrusion = 0.5;
  p.muzzle = 0.8;
  return p;
}

FaceCharacter::FaceCharacter(const FaceLayout& layout, const FaceProportions& proportions)
    : layout_(layout), proportions_(proportions) {
  for (const ProportionField& field : proportion_fields()) {
    const double value = proportions.*field.member;
    if (!(value > 0.0) || !std::isfinite(value)) {
      throw InputError(std::string("face proportions: ") + field.name + " must be positive (got " +
                       std::to_string(value) + ")");
    }
  }
  const FaceProportions& p = proportions_;
  radius_low_ = p.philtrum_length + p.jaw_height;
  radius_up_ = (p.nose_length + p.forehead_height) /
               signed_power(std::sin(kThetaTop), 2.0 / kProfileExponent);

  // The profile resampled uniformly in arc length, so canonical rows spread evenly over the skin.
  // (A superellipse's angle parameter is singular where the curve is vertical or horizontal, so it
  // is sampled finely first and interpolated in arc length, never in angle.)
  const int dense = 20001;
  const double theta0 = -120.0 * kDegree, theta1 = 89.0 * kDegree;
  std::vector<double> dense_theta(dense), dense_arc(dense);
  std::vector<Eigen::Vector2d> dense_point(dense);
  for (int i = 0; i < dense; ++i) {
    dense_theta[size_t(i)] = theta0 + (theta1 - theta0) * i / (dense - 1);
    dense_point[size_t(i)] = profile(dense_theta[size_t(i)]);
    dense_arc[size_t(i)] = i == 0
                               ? 0.0
                               : dense_arc[size_t(i - 1)] +
                                     (dense_point[size_t(i)] - dense_point[size_t(i - 1)]).norm();
  }
  const int resampled = 8193;
  arc_step_ = dense_arc.back() / (resampled - 1);
  profile_table_.resize(resampled);
  for (int i = 0, j = 1; i < resampled; ++i) {
    const double arc = std::min(i * arc_step_, dense_arc.back());
    while (j + 1 < dense && dense_arc[size_t(j)] < arc) ++j;
    const double t = (arc - dense_arc[size_t(j - 1)]) /
                     std::max(dense_arc[size_t(j)] - dense_arc[size_t(j - 1)], 1e-300);
    profile_table_[size_t(i)] =
        dense_point[size_t(j - 1)] + t * (dense_point[size_t(j)] - dense_point[size_t(j - 1)]);
  }
  auto arc_of_theta = [&](double theta) {
    const size_t i =
        std::clamp<size_t>(size_t(std::lower_bound(dense_theta.begin(), dense_theta.end(), theta) -
                                  dense_theta.begin()),
                           1, dense_theta.size() - 1);
    const double t = (theta - dense_theta[i - 1]) / (dense_theta[i] - dense_theta[i - 1]);
    return dense_arc[i - 1] + t * (dense_arc[i] - dense_arc[i - 1]);
  };
  arc_chin_ = arc_of_theta(kThetaChin);
  // Inverse of the profile height: the θ at which the profile is at height y.
  auto theta_of_height = [&](double y) {
    return y >= 0.0 ? std::asin(std::pow(y / radius_up_, kProfileExponent / 2.0))
                    : -std::asin(std::pow(-y / radius_low_, kProfileExponent / 2.0));
  };
  const double theta_eye = theta_of_height(p.nose_length);
  const double theta_brow = theta_of_height(p.nose_length + 0.33 * p.forehead_height);
  const double theta_mouth = theta_of_height(-p.philtrum_length);
  arc_of_v_ = MonotoneCubic(
      {-1.0, layout.chin_v, layout.mouth_v, layout.nose_base_v, layout.eye_v, layout.brow_v, 1.0},
      {arc_of_theta(kThetaUnderChin), arc_of_theta(kThetaChin), arc_of_theta(theta_mouth),
       arc_of_theta(0.0), arc_of_theta(theta_eye), arc_of_theta(theta_brow),
       arc_of_theta(kThetaTop)});

  // Columns: the canonical eye column lands on the character's eye spacing.
  const double eye_width = half_width(arc_of_theta(theta_eye));
  const double eye_fraction = p.eye_half_spacing / eye_width;
  if (eye_fraction >= 0.8) {
    throw InputError("face proportions: eye_half_spacing " + std::to_string(p.eye_half_spacing) +
                     " does not fit in a face of half width " + std::to_string(eye_width));
  }
  const double eye_sigma = std::asin(std::pow(eye_fraction, kCrossExponent / 2.0)) / kMaxAzimuth;
  sigma_of_u_ = MonotoneCubic({-1.0, -layout.eye_u, 0.0, layout.eye_u, 1.0},
                              {-1.0, -eye_sigma, 0.0, eye_sigma, 1.0});

  const Eigen::Vector2d hinge = profile(theta_of_height(1.0));
  jaw_pivot_ << 0.0, hinge.x(), hinge.y() - 0.85 * p.head_depth_ratio * p.face_half_width;
}

Eigen::Vector2d FaceCharacter::profile(double theta) const {
  const double radius = theta >= 0.0 ? radius_up_ : radius_low_;
  return {radius * signed_power(std::sin(theta), 2.0 / kProfileExponent),
          proportions_.profile_depth * signed_power(std::cos(theta), 2.0 / kProfileExponent)};
}

Eigen::Vector2d FaceCharacter::profile_at_arc(double arc) const {
  const double position = arc / arc_step_;
  const Eigen::Index last = Eigen::Index(profile_table_.size()) - 1;
  const Eigen::Index i = std::clamp<Eigen::Index>(Eigen::Index(std::floor(position)), 0, last - 1);
  const double t = position - double(i);  // beyond the table: continues along the end segments
  return profile_table_[size_t(i)] +
         t * (profile_table_[size_t(i + 1)] - profile_table_[size_t(i)]);
}

double FaceCharacter::half_width(double arc) const {
  const FaceProportions& p = proportions_;
  const double height = arc < arc_chin_ ? -radius_low_ : profile_at_arc(arc).x();
  if (height >= 0.0) {  // the forehead narrows a little towards the top
    const double t = height / (p.nose_length + p.forehead_height);
    return p.face_half_width * (1.0 - 0.12 * t * t);
  }
  const double down = -height / radius_low_;  // 0 at the nose base, 1 at the chin
  return p.face_half_width + (p.chin_half_width - p.face_half_width) * smoothstep(0.2, 1.0, down);
}

Eigen::RowVector3d FaceCharacter::base_point(double u, double v) const {
  const double arc = arc_of_v_(v);
  const double phi = sigma_of_u_(u) * kMaxAzimuth;
  const Eigen::Vector2d sagittal = profile_at_arc(arc);
  const double width = half_width(arc);
  const double depth = proportions_.head_depth_ratio * width;
  return {width * signed_power(std::sin(phi), 2.0 / kCrossExponent), sagittal.x(),
          sagittal.y() - depth * (1.0 - signed_power(std::cos(phi), 2.0 / kCrossExponent))};
}

Eigen::RowVector3d FaceCharacter::base_normal(double u, double v) const {
  const double h = 1e-5;
  const Eigen::RowVector3d along_u = base_point(u + h, v) - base_point(u - h, v);
  const Eigen::RowVector3d along_v = base_point(u, v + h) - base_point(u, v - h);
  return along_u.cross(along_v).normalized();
}

double FaceCharacter::relief(double u, double v) const {
  const FaceProportions& p = proportions_;
  const FaceLayout& L = layout_;
  const double side_u = std::abs(u);  // features are symmetric
  double height = 0.0;

  // Brow ridge and glabella.
  height += p.brow_ridge * dome(side_u, v, 0.27, L.brow_v - 0.01, 0.24, 0.075);
  height += 0.6 * p.brow_ridge * dome(side_u, v, 0.0, L.brow_v - 0.03, 0.13, 0.08);
  // Eye sockets, with a rim of lid around each opening.
  height -= p.eye_socket_depth * dome(side_u, v, L.eye_u, L.eye_v + 0.005, 0.22, 0.13);
  height += 0.25 * dome(side_u, v, L.eye_u, L.eye_v + L.eye_radius_v, 1.1 * L.eye_radius_u, 0.035);
  height += 0.15 * dome(side_u, v, L.eye_u, L.eye_v - L.eye_radius_v, L.eye_radius_u, 0.03);
  // Cheekbones and cheeks.
  height += 0.5 * p.cheek_fullness * dome(side_u, v, 0.44, L.eye_v - 0.14, 0.34, 0.16);
  height += p.cheek_fullness * dome(side_u, v, 0.38, L.nose_base_v + 0.02, 0.38, 0.34);

  // Nose: a dorsum widening and rising from between the eyes to the tip, a round tip, two alae;
  // combined with a soft maximum so they blend without a crease.
  const double nose_top = L.eye_v + 0.04, nose_tip = L.nose_base_v + 0.05;
  const double t = std::clamp((nose_top - v) / (nose_top - nose_tip), 0.0, 1.0);
  const double dorsum_half_width = 0.07 + 0.06 * t;
  double dorsum = 0.0;
  if (side_u < dorsum_half_width) {
    const double across = side_u / dorsum_half_width;
    dorsum = p.nose_protrusion * (0.2 + 0.55 * t * t) * std::pow(1 - across * across, 1.5);
    if (v > nose_top) dorsum *= dome(0.0, v, 0.0, nose_top, 1.0, 0.07);
    if (v < nose_tip) dorsum *= dome(0.0, v, 0.0, nose_tip, 1.0, 0.05);
  }
  const double tip = p.nose_protrusion * dome(side_u, v, 0.0, nose_tip, 0.11, 0.085);
  const double ala =
      0.5 * p.nose_protrusion * dome(side_u, v, 0.095, L.nose_base_v + 0.035, 0.075, 0.065);
  height += std::pow(std::pow(dorsum, 4) + std::pow(tip, 4) + std::pow(ala, 4), 0.25);

  // Mouth: the muzzle, both lips, the fold under the lower lip, the chin.
  height += p.muzzle * dome(side_u, v, 0.0, L.mouth_v + 0.03, 0.45, 0.36);
  height += p.lip_fullness * dome(side_u, v, 0.0, L.mouth_v + 0.03, L.mouth_radius_u + 0.04, 0.055);
  height += 1.15 * p.lip_fullness *
            dome(side_u, v, 0.0, L.mouth_v - 0.035, L.mouth_radius_u + 0.02, 0.06);
  height -= 0.25 * p.lip_fullness * dome(side_u, v, 0.0, L.mouth_v - 0.11, 0.18, 0.05);
  height += p.chin_protrusion * dome(side_u, v, 0.0, L.chin_v + 0.15, 0.26, 0.16);
  return height;
}

Eigen::RowVector3d FaceCharacter::skin_point(double u, double v, double du, double dv,
                                             double dh) const {
  return base_point(u + du, v + dv) + (relief(u, v) + dh) * base_normal(u + du, v + dv);
}

Positions FaceCharacter::neutral(const FaceGrid& grid) const {
  Positions V(grid.uv.rows(), 3);
  for (Eigen::Index i = 0; i < grid.uv.rows(); ++i)
    V.row(i) = skin_point(grid.uv(i, 0), grid.uv(i, 1));
  return V;
}

}  // namespace fg::samples
