// The face data that flows on wires (docs/design.md, "Data that flows on wires"): core types
// made wire types for the graph engine, with content hashes and byte sizes.
// clang-format off
//   wire type        C++ type            content
//   Mesh Rig         core types as they are
//   Animation Weights
//   Frames           ObjSequence         an OBJ sequence opened, its frames read when asked for
//   Markers          CaseMarkers         markers.json + regions.json
//   Warp             ProportionMatch     the TPS match and the source at the markers
//   Dense            DenseSource         target vertices' points on the source (dense fits)
//   ExpressionSpace  ExpressionSpaces    per-region PCA comparison
//   Supplement       SupplementInfo      the shapes Shell Sculpt added and its options
//   Report           RetargetReport      per-frame errors before / after
// clang-format on
#pragma once

#include <vector>

#include "core/io/animation.hpp"
#include "core/mesh.hpp"
#include "core/retarget.hpp"
#include "core/retarget_stages.hpp"
#include "core/rig.hpp"
#include "core/weights.hpp"
#include "graph/registry.hpp"
#include "graph/value.hpp"

namespace fg::nodes {

struct CaseMarkers {
  MarkerSet markers;
  Regions regions;  // per target vertex; empty when no regions.json was given
};

struct ExpressionSpaces {
  double variance_kept = 0.95;
  std::vector<RegionExpressionSpace> regions;  // in the markers' region order
};

struct SupplementInfo {
  std::vector<AddedShape> added;
  RetargetOptions options;  // what Shell Sculpt ran with (for the report)
};

// A RetargetResult without the rigs and warp (they travel on their own wires), and the options.
struct RetargetReport {
  RetargetResult result;
  RetargetOptions options;
};

// Registers every type above with `registry` (port type docs appear in `facegraph nodes`).
void register_face_types(graph::Registry& registry);

}  // namespace fg::nodes

namespace fg::graph {

template <>
struct ValueTraits<fg::Mesh> {
  static constexpr std::string_view name = "Mesh";
  static void hash(Hasher& h, const fg::Mesh& m);
  static std::size_t byte_size(const fg::Mesh& m);
};
template <>
struct ValueTraits<fg::Rig> {
  static constexpr std::string_view name = "Rig";
  static void hash(Hasher& h, const fg::Rig& r);
  static std::size_t byte_size(const fg::Rig& r);
};
template <>
struct ValueTraits<fg::Animation> {
  static constexpr std::string_view name = "Animation";
  static void hash(Hasher& h, const fg::Animation& a);
  static std::size_t byte_size(const fg::Animation& a);
};
template <>
struct ValueTraits<fg::ObjSequence> {
  static constexpr std::string_view name = "Frames";
  static void hash(Hasher& h, const fg::ObjSequence& s);
  static std::size_t byte_size(const fg::ObjSequence& s);
};
template <>
struct ValueTraits<fg::Weights> {
  static constexpr std::string_view name = "Weights";
  static void hash(Hasher& h, const fg::Weights& w);
  static std::size_t byte_size(const fg::Weights& w);
};
template <>
struct ValueTraits<fg::nodes::CaseMarkers> {
  static constexpr std::string_view name = "Markers";
  static void hash(Hasher& h, const fg::nodes::CaseMarkers& m);
  static std::size_t byte_size(const fg::nodes::CaseMarkers& m);
};
template <>
struct ValueTraits<fg::ProportionMatch> {
  static constexpr std::string_view name = "Warp";
  static void hash(Hasher& h, const fg::ProportionMatch& m);
  static std::size_t byte_size(const fg::ProportionMatch& m);
};
template <>
struct ValueTraits<fg::DenseSource> {
  static constexpr std::string_view name = "Dense";
  static void hash(Hasher& h, const fg::DenseSource& d);
  static std::size_t byte_size(const fg::DenseSource& d);
};
template <>
struct ValueTraits<fg::nodes::ExpressionSpaces> {
  static constexpr std::string_view name = "ExpressionSpace";
  static void hash(Hasher& h, const fg::nodes::ExpressionSpaces& s);
  static std::size_t byte_size(const fg::nodes::ExpressionSpaces& s);
};
template <>
struct ValueTraits<fg::nodes::SupplementInfo> {
  static constexpr std::string_view name = "Supplement";
  static void hash(Hasher& h, const fg::nodes::SupplementInfo& s);
  static std::size_t byte_size(const fg::nodes::SupplementInfo& s);
};
template <>
struct ValueTraits<fg::nodes::RetargetReport> {
  static constexpr std::string_view name = "Report";
  static void hash(Hasher& h, const fg::nodes::RetargetReport& r);
  static std::size_t byte_size(const fg::nodes::RetargetReport& r);
};

}  // namespace fg::graph
