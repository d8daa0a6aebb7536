#include "samples/face_markers.hpp"

#include <limits>
#include <set>

#include "core/error.hpp"

namespace fg::samples {

std::vector<CanonicalMarker> sample_marker_layout(const FaceLayout& L) {
  struct Place {
    const char* name;
    double u, v;
  };
  const double ue = L.eye_u, ve = L.eye_v, rx = L.eye_radius_u, ry = L.eye_radius_v;
  const double mv = L.mouth_v, mu = L.mouth_radius_u, mr = L.mouth_radius_v;
  const double bv = L.brow_v, nv = L.nose_base_v, cv = L.chin_v;
  // Markers off the midline are given for the left side and mirrored.
  const Place upper_sides[] = {
      {"brow_inner", 0.10, bv},
      {"brow_mid", 0.24, bv + 0.02},
      {"brow_outer", 0.40, bv - 0.01},
      {"forehead", 0.22, 0.68},
      {"eyelid_upper", ue, ve + ry + 0.025},
      {"eyelid_lower", ue, ve - ry - 0.025},
      {"eye_corner_inner", ue - rx - 0.025, ve},
      {"eye_corner_outer", ue + rx + 0.025, ve},
      {"cheekbone", 0.46, ve - 0.10},
      {"temple", 0.62, ve + 0.10},
  };
  const Place upper_midline[] = {
      {"forehead_center", 0.0, 0.70},
      {"glabella", 0.0, bv - 0.03},
      {"nose_bridge", 0.0, ve},
      {"nose_dorsum", 0.0, 0.09},
  };
  const Place lower_sides[] = {
      {"lip_corner", mu + 0.02, mv},        {"lip_upper", 0.10, mv + mr + 0.012},
      {"lip_lower", 0.10, mv - mr - 0.012}, {"nostril", 0.08, nv + 0.02},
      {"nasolabial", 0.22, mv + 0.14},      {"cheek", 0.40, nv - 0.02},
      {"cheek_lower", 0.45, mv - 0.05},     {"jaw", 0.50, cv + 0.12},
      {"chin_side", 0.18, cv + 0.13},       {"mouth_side_below", 0.25, mv - 0.10},
      {"cheek_outer", 0.62, mv + 0.05},     {"jaw_angle", 0.78, mv - 0.10},
  };
  const Place lower_midline[] = {
      {"lip_upper_center", 0.0, mv + mr + 0.015},
      {"lip_lower_center", 0.0, mv - mr - 0.015},
      {"philtrum", 0.0, mv + 0.10},
      {"nose_tip", 0.0, nv + 0.05},
      {"chin", 0.0, cv + 0.14},
      {"chin_crease", 0.0, mv - 0.12},
  };
  std::vector<CanonicalMarker> out;
  auto add = [&](const auto& places, const char* region, bool mirrored) {
    for (const Place& p : places) {
      if (!mirrored) {
        out.push_back({p.name, p.u, p.v, region});
        continue;
      }
      out.push_back({std::string(p.name) + "_L", p.u, p.v, region});
      out.push_back({std::string(p.name) + "_R", -p.u, p.v, region});
    }
  };
  add(upper_midline, "upper", false);
  add(upper_sides, "upper", true);
  add(lower_midline, "lower", false);
  add(lower_sides, "lower", true);
  return out;
}

MarkerSet place_sample_markers(const FaceLayout& layout, const FaceGrid& grid) {
  MarkerSet set;
  std::set<int> taken;
  for (const CanonicalMarker& m : sample_marker_layout(layout)) {
    int best = -1;
    double best_distance = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < grid.uv.rows(); ++i) {
      const double du = grid.uv(i, 0) - m.u, dv = grid.uv(i, 1) - m.v;
      const double d = du * du + dv * dv;
      if (d < best_distance) {
        best_distance = d;
        best = static_cast<int>(i);
      }
    }
    if (!taken.insert(best).second)
      throw SolveError("sample markers: '" + m.name + "' lands on a vertex already taken");
    set.markers.push_back({m.name, best, "", best, m.region});
  }
  return set;
}

Regions sample_regions(const FaceLayout& layout, const FaceGrid& grid) {
  Regions regions;
  regions.names = {"upper", "lower"};
  regions.vertex_region.resize(static_cast<size_t>(grid.uv.rows()));
  for (Eigen::Index i = 0; i < grid.uv.rows(); ++i)
    regions.vertex_region[static_cast<size_t>(i)] = grid.uv(i, 1) > layout.region_split_v ? 0 : 1;
  return regions;
}

}  // namespace fg::samples
