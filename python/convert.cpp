#include "python/convert.hpp"

#include <cstring>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/io/retarget_report.hpp"

namespace fg::python {
namespace {

std::string shape_text(const py::array& a) {
  std::string out = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) out += (d ? ", " : "") + std::to_string(a.shape(d));
  return out + (a.ndim() == 1 ? ",)" : ")");
}

// Checks a float64 array has `ndim` dimensions, the last being 3 (xyz).
void require_xyz(const DoubleArray& a, py::ssize_t ndim, const std::string& what,
                 const char* expected) {
  if (a.ndim() != ndim || a.shape(ndim - 1) != 3)
    throw InputError(what + ": expected an array of shape " + expected + ", got " + shape_text(a));
}

Positions copy_rows(const double* data, py::ssize_t rows) {
  Positions P(rows, 3);
  std::memcpy(P.data(), data, sizeof(double) * static_cast<size_t>(rows) * 3);
  return P;
}

template <class T>
py::array_t<T> vector_to_array(const std::vector<T>& v) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::list names_to_list(const std::vector<std::string>& names) {
  py::list out;
  for (const std::string& n : names) out.append(n);
  return out;
}

py::dict mesh_to_python(const Mesh& m) {
  py::dict d;
  d["vertices"] = positions_to_array(m.V);
  d["face_sizes"] = vector_to_array(m.face_sizes);
  d["face_vertices"] = vector_to_array(m.face_vertices);
  return d;
}

// K×V×3 array of the rig's deltas.
py::array_t<double> deltas_to_array(const Rig& r) {
  const py::ssize_t k = r.num_shapes(), v = r.num_vertices();
  py::array_t<double> a({k, v, py::ssize_t(3)});
  for (py::ssize_t s = 0; s < k; ++s)
    std::memcpy(a.mutable_data(s), r.deltas[s].data(), sizeof(double) * v * 3);
  return a;
}

py::dict rig_to_python(const Rig& r) {
  py::dict d = mesh_to_python(r.neutral);
  d["shape_names"] = names_to_list(r.shape_names);
  d["deltas"] = deltas_to_array(r);
  if (!r.regions.empty()) {
    d["region_names"] = names_to_list(r.regions.names);
    d["vertex_region"] = vector_to_array(r.regions.vertex_region);
  }
  return d;
}

py::dict animation_to_python(const Animation& a) {
  const py::ssize_t f = a.num_frames(), rows = a.points_per_frame();
  py::array_t<double> frames({f, rows, py::ssize_t(3)});
  for (py::ssize_t i = 0; i < f; ++i)
    std::memcpy(frames.mutable_data(i), a.frames[i].data(), sizeof(double) * rows * 3);
  py::dict d;
  d["frames"] = frames;
  d["frame_numbers"] = vector_to_array(a.frame_numbers);
  d["fps"] = a.fps;
  d["marker_names"] = names_to_list(a.marker_names);
  return d;
}

py::dict weights_to_python(const Weights& w) {
  py::array_t<double> values({py::ssize_t(w.num_frames()), py::ssize_t(w.num_shapes())});
  for (int f = 0; f < w.num_frames(); ++f)
    for (int k = 0; k < w.num_shapes(); ++k) values.mutable_at(f, k) = w.W(f, k);
  py::dict d;
  d["shape_names"] = names_to_list(w.shape_names);
  d["frame_numbers"] = vector_to_array(w.frame_numbers);
  d["weights"] = values;
  return d;
}

py::list markers_to_python(const MarkerSet& markers) {
  py::list out;
  for (const Marker& m : markers.markers)
    out.append(py::make_tuple(m.name, m.source_vertex, m.target_vertex, m.region));
  return out;
}

py::object json_to_python(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

}  // namespace

Positions positions_from_array(const DoubleArray& positions, const std::string& what) {
  require_xyz(positions, 2, what, "(V, 3)");
  Positions P = copy_rows(positions.data(), positions.shape(0));
  require_finite(P, what);
  return P;
}

DoubleArray positions_to_array(const Positions& P) {
  DoubleArray a({P.rows(), Eigen::Index(3)});
  std::memcpy(a.mutable_data(), P.data(), sizeof(double) * P.size());
  return a;
}

Mesh mesh_from_arrays(const DoubleArray& vertices, const IntArray& face_sizes,
                      const IntArray& face_vertices, const std::string& what) {
  if (face_sizes.ndim() != 1 || face_vertices.ndim() != 1)
    throw InputError(what + ": face_sizes and face_vertices must be 1-D integer arrays");
  Mesh m;
  m.V = positions_from_array(vertices, what + " vertices");
  m.face_sizes.assign(face_sizes.data(), face_sizes.data() + face_sizes.size());
  m.face_vertices.assign(face_vertices.data(), face_vertices.data() + face_vertices.size());
  m.validate(what);
  return m;
}

Rig rig_from_arrays(const DoubleArray& neutral, const IntArray& face_sizes,
                    const IntArray& face_vertices, const std::vector<std::string>& shape_names,
                    const DoubleArray& shapes, bool absolute, const std::string& what) {
  Rig rig;
  rig.neutral = mesh_from_arrays(neutral, face_sizes, face_vertices, what + " neutral");
  const py::ssize_t v = rig.num_vertices(), k = static_cast<py::ssize_t>(shape_names.size());
  if (k > 0 || shapes.size() > 0) {
    require_xyz(shapes, 3, what + " shapes", "(K, V, 3)");
    if (shapes.shape(0) != k || shapes.shape(1) != v)
      throw InputError(what + ": " + std::to_string(k) + " shape names and " + std::to_string(v) +
                       " vertices need shapes of shape (" + std::to_string(k) + ", " +
                       std::to_string(v) + ", 3), got " + shape_text(shapes));
  }
  for (py::ssize_t s = 0; s < k; ++s) {
    Positions P = copy_rows(shapes.data(s), v);
    const std::string context = what + " shape '" + shape_names[s] + "'";
    require_finite(P, context);
    if (absolute)
      rig.add_shape_positions(shape_names[s], P, context);
    else
      rig.add_shape_delta(shape_names[s], std::move(P), context);
  }
  rig.validate(what);
  return rig;
}

Animation animation_from_arrays(const DoubleArray& frames, const std::vector<int>& frame_numbers,
                                double fps, const std::vector<std::string>& marker_names,
                                const std::string& what) {
  require_xyz(frames, 3, what, "(F, V, 3)");
  Animation a;
  a.fps = fps;
  const py::ssize_t f = frames.shape(0), rows = frames.shape(1);
  if (!frame_numbers.empty() && static_cast<py::ssize_t>(frame_numbers.size()) != f)
    throw InputError(what + ": " + std::to_string(frame_numbers.size()) + " frame numbers for " +
                     std::to_string(f) + " frames");
  for (py::ssize_t i = 0; i < f; ++i) {
    a.frames.push_back(copy_rows(frames.data(i), rows));
    a.frame_numbers.push_back(frame_numbers.empty() ? static_cast<int>(i) + 1 : frame_numbers[i]);
  }
  if (!marker_names.empty()) {
    if (static_cast<py::ssize_t>(marker_names.size()) != rows)
      throw InputError(what + ": " + std::to_string(marker_names.size()) + " marker names for " +
                       std::to_string(rows) + " markers per frame");
    a.kind = Animation::Kind::MarkersOnly;
    a.marker_names = marker_names;
  }
  a.validate(what);
  return a;
}

nodes::CaseMarkers markers_from_python(const py::sequence& markers,
                                       const std::vector<std::string>& region_names,
                                       const std::vector<int>& vertex_region,
                                       const std::string& what) {
  nodes::CaseMarkers out;
  for (const py::handle item : markers) {
    const auto t = item.cast<py::tuple>();
    if (t.size() != 4)
      throw InputError(what + ": each marker is (name, source_vertex, target_vertex, region)");
    Marker m;
    m.name = t[0].cast<std::string>();
    if (py::isinstance<py::str>(t[1]))
      m.source_marker = t[1].cast<std::string>();  // a mocap column instead of a vertex
    else
      m.source_vertex = t[1].cast<int>();
    m.target_vertex = t[2].cast<int>();
    m.region = t[3].cast<std::string>();
    out.markers.markers.push_back(std::move(m));
  }
  out.markers.validate(what, -1, -1);
  out.regions.names = region_names;
  out.regions.vertex_region = vertex_region;
  for (int r : vertex_region)
    if (r < 0 || r >= static_cast<int>(region_names.size()))
      throw InputError(what + ": vertex region " + std::to_string(r) + " is not an index into " +
                       std::to_string(region_names.size()) + " region names");
  return out;
}

py::object value_to_python(const graph::Value& value) {
  if (const auto* s = graph::value_if<std::string>(value)) return py::str(*s);
  if (const auto* m = graph::value_if<Mesh>(value)) return mesh_to_python(*m);
  if (const auto* r = graph::value_if<Rig>(value)) return rig_to_python(*r);
  if (const auto* a = graph::value_if<Animation>(value)) return animation_to_python(*a);
  if (const auto* w = graph::value_if<Weights>(value)) return weights_to_python(*w);
  if (const auto* m = graph::value_if<nodes::CaseMarkers>(value)) {
    py::dict d;
    d["markers"] = markers_to_python(m->markers);
    d["region_names"] = names_to_list(m->regions.names);
    d["vertex_region"] = vector_to_array(m->regions.vertex_region);
    return d;
  }
  if (const auto* s = graph::value_if<nodes::SupplementInfo>(value)) {
    py::list added;
    for (const AddedShape& a : s->added) {
      py::dict d;
      d["name"] = a.name;
      d["region"] = a.region;
      d["frame_number"] = a.frame_number;
      d["residual_rms"] = a.residual_rms;
      d["mirror_of"] = a.mirror_of;
      added.append(d);
    }
    return added;
  }
  if (const auto* r = graph::value_if<nodes::RetargetReport>(value))
    return json_to_python(retarget_report_json(r->result, r->options));
  throw py::type_error("a " + std::string(value.type()) + " value has no Python form");
}

}  // namespace fg::python
