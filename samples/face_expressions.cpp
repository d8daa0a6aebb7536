#include "samples/face_expressions.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/error.hpp"

namespace fg::samples {

namespace {

enum class Kind {
  JawOpen,
  MouthSmile,
  MouthFrown,
  MouthStretch,
  BrowInnerUp,
  BrowOuterUp,
  BrowDown,
  EyeBlink,
  MouthPucker,
  MouthFunnel,
  CheekPuff,
  NoseSneer
};

struct ExpressionDefinition {
  SampleExpression expression;
  Kind kind;
  int side;  // +1 left (+u), -1 right (mirrored), 0 symmetric
};

const std::vector<ExpressionDefinition>& definitions() {
  static const std::vector<ExpressionDefinition> table = {
      {{"jawOpen", true}, Kind::JawOpen, 0},
      {{"mouthSmile_L", true}, Kind::MouthSmile, +1},
      {{"mouthSmile_R", true}, Kind::MouthSmile, -1},
      {{"mouthFrown_L", true}, Kind::MouthFrown, +1},
      {{"mouthFrown_R", true}, Kind::MouthFrown, -1},
      {{"mouthStretch_L", true}, Kind::MouthStretch, +1},
      {{"mouthStretch_R", true}, Kind::MouthStretch, -1},
      {{"browInnerUp", true}, Kind::BrowInnerUp, 0},
      {{"browOuterUp_L", true}, Kind::BrowOuterUp, +1},
      {{"browOuterUp_R", true}, Kind::BrowOuterUp, -1},
      {{"browDown_L", true}, Kind::BrowDown, +1},
      {{"browDown_R", true}, Kind::BrowDown, -1},
      {{"eyeBlink_L", true}, Kind::EyeBlink, +1},
      {{"eyeBlink_R", true}, Kind::EyeBlink, -1},
      {{"mouthPucker", false}, Kind::MouthPucker, 0},
      {{"mouthFunnel", false}, Kind::MouthFunnel, 0},
      {{"cheekPuff_L", false}, Kind::CheekPuff, +1},
      {{"cheekPuff_R", false}, Kind::CheekPuff, -1},
      {{"noseSneer_L", false}, Kind::NoseSneer, +1},
  };
  return table;
}

double smoothstep(double edge0, double edge1, double x) {
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// Smooth compact falloff: (1 - ρ²)³ inside the ellipse (C2 at its rim), 0 outside.
double falloff(double u, double v, double cu, double cv, double ru, double rv) {
  const double a = (u - cu) / ru, b = (v - cv) / rv;
  const double r2 = a * a + b * b;
  return r2 < 1.0 ? std::pow(1.0 - r2, 3) : 0.0;
}

// Adds a blob of motion (du, dv, dh) with falloff around (cu, cv).
void add_blob(SkinMotion& m, double u, double v, double cu, double cv, double ru, double rv,
              double du, double dv, double dh) {
  const double g = falloff(u, v, cu, cv, ru, rv);
  if (g == 0.0) return;
  m.du += g * du;
  m.dv += g * dv;
  m.dh += g * dh;
}

// The upper lid slides down over the opening to meet the lower lid, which rises a little; both
// fade with the elliptic distance from the rim slowly enough that the lid never folds.
SkinMotion blink(const FaceLayout& L, double u, double v) {
  SkinMotion m;
  const CanonicalEllipse eye = L.eye_hole(+1);
  const double a = (u - eye.center_u) / eye.radius_u, b = (v - eye.center_v) / eye.radius_v;
  const double rho = std::max(1.0, std::sqrt(a * a + b * b));
  const double sin_beta = b / std::sqrt(a * a + b * b + 1e-300);
  const bool upper = b > 0.0;
  const double reach = upper ? 2.4 : 1.2;  // in rim radii beyond the rim
  const double weight = 1.0 - smoothstep(0.0, 1.0, (rho - 1.0) / reach);
  if (weight == 0.0) return m;
  // Rim points meet at v = eye_v - 0.5·radius_v·|sin β|.
  const double travel = (upper ? 1.5 : 0.5) * eye.radius_v * std::abs(sin_beta);
  m.dv = (upper ? -travel : travel) * weight;
  m.dh = upper ? 0.15 * weight * std::abs(sin_beta) : 0.0;
  return m;
}

SkinMotion jaw_open(const FaceLayout& L, double u, double v) {
  SkinMotion m;
  const double au = std::abs(u);
  // Beside the mouth the cheeks stretch with the jaw over a taller band than at the lips, whose
  // upper rim must stay put while the lower one goes fully with the jaw.
  const double beside = smoothstep(L.mouth_radius_u, L.mouth_radius_u + 0.3, au);
  const double top = L.mouth_v + 0.9 * L.mouth_radius_v + 0.2 * beside;
  const double bottom = top - 1.8 * L.mouth_radius_v - 0.12 * beside;
  m.jaw = smoothstep(top, bottom, v) * (1.0 - 0.6 * smoothstep(0.75, 1.0, au));
  return m;
}

// Motion of the left-hand (or symmetric) version at (u, v).
SkinMotion left_motion(Kind kind, const FaceLayout& L, double u, double v) {
  SkinMotion m;
  const double corner_u = L.mouth_radius_u, mv = L.mouth_v;
  switch (kind) {
    case Kind::JawOpen:
      return jaw_open(L, u, v);
    case Kind::MouthSmile:
      add_blob(m, u, v, corner_u, mv, 0.22, 0.20, 0.045, 0.05, -0.25);
      add_blob(m, u, v, 0.36, mv + 0.22, 0.20, 0.16, 0.0, 0.03, 0.35);  // the cheek rises
      break;
    case Kind::MouthFrown:
      add_blob(m, u, v, corner_u, mv, 0.20, 0.20, 0.005, -0.045, -0.05);
      break;
    case Kind::MouthStretch:
      add_blob(m, u, v, corner_u, mv, 0.25, 0.20, 0.06, -0.012, -0.2);
      break;
    case Kind::BrowInnerUp:
      add_blob(m, std::abs(u), v, 0.10, L.brow_v, 0.15, 0.16, 0.0, 0.045, 0.0);
      break;
    case Kind::BrowOuterUp:
      add_blob(m, u, v, L.eye_u + 0.08, L.brow_v + 0.01, 0.20, 0.18, 0.0, 0.05, 0.0);
      break;
    case Kind::BrowDown:
      add_blob(m, u, v, L.eye_u - 0.03, L.brow_v - 0.02, 0.20, 0.15, -0.02, -0.035, 0.1);
      break;
    case Kind::EyeBlink:
      return blink(L, u, v);
    case Kind::MouthPucker: {
      // Lips gather towards the centre, close a little and push forward.
      const double g = falloff(u, v, 0.0, mv, 0.36, 0.22);
      m.du = -0.35 * u * g;
      m.dv = -0.3 * (v - mv) * g;
      m.dh = 1.0 * g;
      break;
    }
    case Kind::MouthFunnel: {
      // Lips flare open into an O and push forward, the corners come in.
      const double g = falloff(u, v, 0.0, mv, 0.34, 0.24);
      const double lips = falloff(u, v, 0.0, mv, 0.24, 0.09);
      m.du = -0.25 * u * g;
      m.dv = (v >= mv ? 0.02 : -0.03) * lips;
      m.dh = 0.7 * g;
      break;
    }
    case Kind::CheekPuff:
      add_blob(m, u, v, 0.40, mv + 0.08, 0.26, 0.26, 0.0, 0.0, 1.1);
      break;
    case Kind::NoseSneer:
      add_blob(m, u, v, 0.09, L.nose_base_v + 0.05, 0.12, 0.14, -0.005, 0.045, 0.15);
      add_blob(m, u, v, 0.12, mv + 0.08, 0.12, 0.10, 0.0, 0.02, 0.0);  // the lip lifts with it
      break;
  }
  return m;
}

}  // namespace

const std::vector<SampleExpression>& sample_expressions() {
  static const std::vector<SampleExpression> list = [] {
    std::vector<SampleExpression> out;
    for (const ExpressionDefinition& d : definitions()) out.push_back(d.expression);
    return out;
  }();
  return list;
}

SkinMotion expression_motion(int expression, const FaceLayout& layout, double u, double v) {
  const auto& table = definitions();
  if (expression < 0 || expression >= static_cast<int>(table.size())) {
    throw InputError("expression_motion: expression " + std::to_string(expression) +
                     " out of range (there are " + std::to_string(table.size()) + ")");
  }
  const ExpressionDefinition& d = table[static_cast<size_t>(expression)];
  if (d.side >= 0) return left_motion(d.kind, layout, u, v);
  SkinMotion m = left_motion(d.kind, layout, -u, v);  // mirror image of the left version
  m.du = -m.du;
  return m;
}

Positions expression_positions(const FaceCharacter& character, const FaceGrid& grid,
                               const Positions& neutral, int expression) {
  constexpr double kJawAngle = 14.0 * std::numbers::pi / 180.0;
  Positions P = neutral;
  const Eigen::RowVector3d pivot = character.jaw_pivot();
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const double u = grid.uv(i, 0), v = grid.uv(i, 1);
    const SkinMotion m = expression_motion(expression, character.layout(), u, v);
    if (!m.moves()) continue;
    Eigen::RowVector3d p = neutral.row(i);
    if (m.du != 0.0 || m.dv != 0.0 || m.dh != 0.0)
      p = character.skin_point(u, v, m.du, m.dv, m.dh * character.scale());
    if (m.jaw != 0.0) {
      // Rotation about the x axis through the pivot: the chin swings down and back.
      const double a = m.jaw * kJawAngle, c = std::cos(a), s = std::sin(a);
      const Eigen::RowVector3d q = p - pivot;
      p = pivot + Eigen::RowVector3d(q.x(), c * q.y() - s * q.z(), s * q.y() + c * q.z());
    }
    P.row(i) = p;
  }
  return P;
}

}  // namespace fg::samples
