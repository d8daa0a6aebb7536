#include "nodes/face_values.hpp"

#include <filesystem>
#include <vector>

#include "core/io/retarget_report.hpp"
#include "core/retarget_options.hpp"
#include "nodes/option_params.hpp"

namespace fg::graph {
namespace {

template <class Matrix>
void hash_matrix(Hasher& h, const Matrix& M) {
  h.i64(M.rows()).i64(M.cols());
  h.array(M.data(), static_cast<std::size_t>(M.size()));
}

template <class Matrix>
std::size_t matrix_bytes(const Matrix& M) {
  return static_cast<std::size_t>(M.size()) * sizeof(typename Matrix::Scalar);
}

void hash_strings(Hasher& h, const std::vector<std::string>& names) {
  h.u64(names.size());
  for (const std::string& s : names) h.string(s);
}

std::size_t strings_bytes(const std::vector<std::string>& names) {
  std::size_t n = names.capacity() * sizeof(std::string);
  for (const std::string& s : names) n += s.capacity();
  return n;
}

void hash_regions(Hasher& h, const fg::Regions& r) {
  hash_strings(h, r.names);
  h.array(r.vertex_region);
}

void hash_description(Hasher& h, const fg::RigDescription& d) {
  h.boolean(d.default_relations).u64(d.shapes.size());
  for (const auto& [name, l] : d.shapes)
    h.string(name).f64(l.min).f64(l.max).f64(l.multiplier).f64(l.offset);
  h.u64(d.exclusive.size());
  for (const auto& group : d.exclusive) hash_strings(h, group);
  h.u64(d.symmetry.size());
  for (const fg::SymmetryPair& s : d.symmetry) h.string(s.left).string(s.right).f64(s.weight);
  hash_strings(h, d.inactive);
}

void hash_markers(Hasher& h, const fg::MarkerSet& set) {
  h.u64(set.markers.size());
  for (const fg::Marker& m : set.markers)
    h.string(m.name)
        .i64(m.source_vertex)
        .string(m.source_marker)
        .i64(m.target_vertex)
        .string(m.region);
}

void hash_warp(Hasher& h, const fg::TpsWarp& w) {
  hash_matrix(h, w.centers);
  hash_matrix(h, w.kernel_weights);
  hash_matrix(h, w.affine);
  hash_matrix(h, w.centroid);
  h.f64(w.scale).f64(w.regularization);
  hash_matrix(h, w.targets);
}

std::size_t positions_bytes(const std::vector<fg::Positions>& frames) {
  std::size_t n = 0;
  for (const fg::Positions& P : frames) n += matrix_bytes(P);
  return n;
}

}  // namespace

void ValueTraits<fg::Mesh>::hash(Hasher& h, const fg::Mesh& m) {
  hash_matrix(h, m.V);
  h.array(m.face_sizes).array(m.face_vertices);
}
std::size_t ValueTraits<fg::Mesh>::byte_size(const fg::Mesh& m) {
  return matrix_bytes(m.V) + (m.face_sizes.size() + m.face_vertices.size()) * sizeof(int);
}

void ValueTraits<fg::Rig>::hash(Hasher& h, const fg::Rig& r) {
  ValueTraits<fg::Mesh>::hash(h, r.neutral);
  hash_strings(h, r.shape_names);
  for (const fg::Positions& d : r.deltas) hash_matrix(h, d);
  hash_regions(h, r.regions);
  hash_description(h, r.description);
}
std::size_t ValueTraits<fg::Rig>::byte_size(const fg::Rig& r) {
  return ValueTraits<fg::Mesh>::byte_size(r.neutral) + strings_bytes(r.shape_names) +
         positions_bytes(r.deltas) + r.regions.vertex_region.size() * sizeof(int);
}

void ValueTraits<fg::Animation>::hash(Hasher& h, const fg::Animation& a) {
  h.i64(static_cast<int>(a.kind)).f64(a.fps).array(a.frame_numbers);
  h.u64(a.frames.size());
  for (const fg::Positions& P : a.frames) hash_matrix(h, P);
  hash_strings(h, a.marker_names);
}
std::size_t ValueTraits<fg::Animation>::byte_size(const fg::Animation& a) {
  return positions_bytes(a.frames) + a.frame_numbers.size() * sizeof(int) +
         strings_bytes(a.marker_names);
}

// Its frames are not read, so their files stand for them: names, sizes and modification times,
// as the evaluator keys a tracked input file.
void ValueTraits<fg::ObjSequence>::hash(Hasher& h, const fg::ObjSequence& s) {
  h.array(s.frame_numbers).u64(s.files.size());
  for (const std::filesystem::path& file : s.files) {
    h.string(file.string());
    std::error_code size_error, time_error;
    const auto size = std::filesystem::file_size(file, size_error);
    const auto time = std::filesystem::last_write_time(file, time_error);
    h.u64(size_error ? 0 : size)
        .i64(time_error ? 0 : static_cast<std::int64_t>(time.time_since_epoch().count()));
  }
}
std::size_t ValueTraits<fg::ObjSequence>::byte_size(const fg::ObjSequence& s) {
  std::size_t n = s.frame_numbers.size() * sizeof(int);
  for (const std::filesystem::path& file : s.files) n += sizeof(file) + file.native().capacity();
  return n;
}

void ValueTraits<fg::Weights>::hash(Hasher& h, const fg::Weights& w) {
  hash_strings(h, w.shape_names);
  h.array(w.frame_numbers);
  hash_matrix(h, w.W);
  h.f64(w.smoothing_hz);  // Shell Sculpt and the final solve smooth at it
}
std::size_t ValueTraits<fg::Weights>::byte_size(const fg::Weights& w) {
  return strings_bytes(w.shape_names) + w.frame_numbers.size() * sizeof(int) + matrix_bytes(w.W);
}

void ValueTraits<fg::nodes::CaseMarkers>::hash(Hasher& h, const fg::nodes::CaseMarkers& m) {
  hash_markers(h, m.markers);
  hash_regions(h, m.regions);
}
std::size_t ValueTraits<fg::nodes::CaseMarkers>::byte_size(const fg::nodes::CaseMarkers& m) {
  return m.markers.markers.size() * (sizeof(fg::Marker) + 32) +
         m.regions.vertex_region.size() * sizeof(int);
}

// The match is a function of its inputs, but its content is hashed (not its inputs') so that
// downstream keys follow what the stages actually read: the markers, regions, the source and
// the warp.
void ValueTraits<fg::ProportionMatch>::hash(Hasher& h, const fg::ProportionMatch& m) {
  hash_markers(h, m.markers);
  hash_regions(h, m.vertex_regions);
  h.hash(payload_hash(m.source));  // Load Animation's hash, not the frames again
  h.boolean(m.source_neutral.has_value());
  if (m.source_neutral) ValueTraits<fg::Mesh>::hash(h, *m.source_neutral);
  hash_matrix(h, m.source_points.neutral);
  hash_matrix(h, m.D);
  hash_warp(h, m.warp);
}
std::size_t ValueTraits<fg::ProportionMatch>::byte_size(const fg::ProportionMatch& m) {
  // The source animation is shared with its own wire, so it is not counted here.
  return positions_bytes(m.source_points.frames) + matrix_bytes(m.source_points.neutral_mesh) +
         matrix_bytes(m.D) + 2 * matrix_bytes(m.warp.centers) * 3 +
         m.vertex_regions.vertex_region.size() * sizeof(int) +
         (m.source_neutral ? ValueTraits<fg::Mesh>::byte_size(*m.source_neutral) : 0);
}

// What the deltas are made of: the correspondence, the source frames and the rest pose.
void ValueTraits<fg::DenseSource>::hash(Hasher& h, const fg::DenseSource& d) {
  h.boolean(d.empty());
  if (d.empty()) return;
  hash_matrix(h, d.correspondence.corners);
  hash_matrix(h, d.correspondence.barycentric);
  h.hash(payload_hash(d.source));
  hash_matrix(h, d.neutral);
}
std::size_t ValueTraits<fg::DenseSource>::byte_size(const fg::DenseSource& d) {
  // The source animation is shared with its own wire, so it is not counted here.
  return matrix_bytes(d.correspondence.corners) + matrix_bytes(d.correspondence.barycentric) +
         matrix_bytes(d.correspondence.distance) + matrix_bytes(d.neutral);
}

void ValueTraits<fg::nodes::ExpressionSpaces>::hash(Hasher& h,
                                                    const fg::nodes::ExpressionSpaces& s) {
  h.f64(s.variance_kept).u64(s.regions.size());
  for (const fg::RegionExpressionSpace& r : s.regions) {
    h.string(r.region).array(r.markers);
    hash_matrix(h, r.mean);
    hash_matrix(h, r.axes);
    hash_matrix(h, r.target_projections);
    hash_matrix(h, r.source_projections);
    h.u64(r.problematic.size());
    for (const fg::ProblematicFrame& p : r.problematic) {
      h.i64(p.frame).u64(p.reasons.size());
      for (const fg::AxisExcursion& e : p.reasons) h.i64(e.axis).boolean(e.above);
    }
  }
}
std::size_t ValueTraits<fg::nodes::ExpressionSpaces>::byte_size(
    const fg::nodes::ExpressionSpaces& s) {
  std::size_t n = 0;
  for (const fg::RegionExpressionSpace& r : s.regions)
    n += matrix_bytes(r.axes) + matrix_bytes(r.target_projections) +
         matrix_bytes(r.source_projections) + matrix_bytes(r.source_residual) +
         r.problematic.size() * 64;
  return n;
}

void ValueTraits<fg::nodes::SupplementInfo>::hash(Hasher& h, const fg::nodes::SupplementInfo& s) {
  h.u64(s.added.size());
  for (const fg::AddedShape& a : s.added)
    h.string(a.name)
        .string(a.region)
        .i64(a.frame)
        .i64(a.frame_number)
        .f64(a.residual_rms)
        .string(a.mirror_of);
  // The options a downstream solve follows (NNLS Solve fit = auto) and the report prints.
  fg::nodes::hash_options(h, fg::retarget_option_table(), s.options);
}
std::size_t ValueTraits<fg::nodes::SupplementInfo>::byte_size(const fg::nodes::SupplementInfo& s) {
  return s.added.size() * (sizeof(fg::AddedShape) + 32);
}

void ValueTraits<fg::nodes::RetargetReport>::hash(Hasher& h, const fg::nodes::RetargetReport& r) {
  h.string(fg::retarget_report_json(r.result, r.options));
}
std::size_t ValueTraits<fg::nodes::RetargetReport>::byte_size(const fg::nodes::RetargetReport& r) {
  return r.result.frames.size() * sizeof(fg::FrameReport) +
         ValueTraits<fg::nodes::ExpressionSpaces>::byte_size({0, r.result.spaces}) +
         ValueTraits<fg::Weights>::byte_size(r.result.weights) +
         ValueTraits<fg::Weights>::byte_size(r.result.base_weights);
}

}  // namespace fg::graph

namespace fg::nodes {

void register_face_types(graph::Registry& registry) {
  registry.register_type<Mesh>("polygon mesh: positions #V×3 and faces (quads kept)");
  registry.register_type<Rig>(
      "blendshape rig: neutral mesh, named shapes as deltas, per-vertex regions");
  registry.register_type<Animation>(
      "frames of full mesh positions or of marker positions (mocap), frame numbers, fps");
  registry.register_type<ObjSequence>(
      "an OBJ sequence opened, not read: frame numbers and files, each frame read when a node "
      "asks for it");
  registry.register_type<Weights>("blendshape weights #F×#K with shape names and frame numbers");
  registry.register_type<CaseMarkers>(
      "source ↔ target marker correspondences with regions, and per-vertex target regions");
  registry.register_type<ProportionMatch>(
      "TPS match of the target neutral onto the source, with the source at the markers");
  registry.register_type<DenseSource>(
      "per target vertex a point on the source surface, and the source frames its deltas are "
      "read from (dense fits; empty without dense residuals)");
  registry.register_type<ExpressionSpaces>(
      "per region: PCA axes kept, target range, source projections, problematic frames");
  registry.register_type<SupplementInfo>("the supplemental shapes added, with their options");
  registry.register_type<RetargetReport>(
      "per-frame marker (and surface) errors before and after, JSON-serialisable");
}

}  // namespace fg::nodes
