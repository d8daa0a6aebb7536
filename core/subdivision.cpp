#include "core/subdivision.hpp"

#include <opensubdiv/far/stencilTable.h>
#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#include <memory>

#include "core/error.hpp"

namespace fg {
namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

bool all_triangles(const Mesh& mesh) {
  for (int size : mesh.face_sizes)
    if (size != 3) return false;
  return true;
}

SubdivisionScheme resolve_scheme(const Mesh& mesh, SubdivisionScheme requested) {
  const bool triangles = all_triangles(mesh);
  if (requested == SubdivisionScheme::Automatic)
    return triangles ? SubdivisionScheme::Loop : SubdivisionScheme::CatmullClark;
  if (requested == SubdivisionScheme::Loop && !triangles) {
    throw InputError(
        "subdivision: the Loop scheme needs a triangle mesh; this mesh has other faces (use "
        "Catmull-Clark)");
  }
  return requested;
}

}  // namespace

Mesh SubdivisionOperator::refine(const Positions& V) const {
  Mesh mesh;
  mesh.V = S * V;
  mesh.face_sizes = face_sizes;
  mesh.face_vertices = face_vertices;
  return mesh;
}

SubdivisionOperator make_subdivision_operator(const Mesh& mesh, const SubdivisionOptions& options) {
  if (options.levels < 0 || options.levels > 3) {
    throw InputError("subdivision: levels must be between 0 and 3, got " +
                     std::to_string(options.levels));
  }
  mesh.validate("subdivision input");
  SubdivisionOperator op;
  op.scheme = resolve_scheme(mesh, options.scheme);
  const int n = mesh.num_vertices();
  if (options.levels == 0) {
    op.S.resize(n, n);
    op.S.setIdentity();
    op.face_sizes = mesh.face_sizes;
    op.face_vertices = mesh.face_vertices;
    return op;
  }

  Far::TopologyDescriptor desc;
  desc.numVertices = n;
  desc.numFaces = mesh.num_faces();
  desc.numVertsPerFace = mesh.face_sizes.data();
  desc.vertIndicesPerFace = mesh.face_vertices.data();

  Sdc::Options sdc;
  sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
  const Sdc::SchemeType type =
      op.scheme == SubdivisionScheme::Loop ? Sdc::SCHEME_LOOP : Sdc::SCHEME_CATMARK;
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> refiner(Factory::Create(desc, Factory::Options(type, sdc)));
  if (!refiner) throw InputError("subdivision: OpenSubdiv rejected the mesh topology");
  refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(options.levels));

  Far::StencilTableFactoryReal<double>::Options stencil_options;
  stencil_options.generateIntermediateLevels = false;
  stencil_options.generateOffsets = true;
  std::unique_ptr<const Far::StencilTableReal<double>> stencils(
      Far::StencilTableFactoryReal<double>::Create(*refiner, stencil_options));

  const int fine = stencils->GetNumStencils();
  const auto& sizes = stencils->GetSizes();
  const auto& offsets = stencils->GetOffsets();
  const auto& indices = stencils->GetControlIndices();
  const auto& weights = stencils->GetWeights();
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(indices.size());
  for (int i = 0; i < fine; ++i) {
    for (int k = 0; k < sizes[static_cast<size_t>(i)]; ++k) {
      const size_t at = static_cast<size_t>(offsets[static_cast<size_t>(i)] + k);
      triplets.emplace_back(i, indices[at], weights[at]);
    }
  }
  op.S.resize(fine, n);
  op.S.setFromTriplets(triplets.begin(), triplets.end());

  const Far::TopologyLevel& last = refiner->GetLevel(options.levels);
  op.face_sizes.resize(static_cast<size_t>(last.GetNumFaces()));
  for (int f = 0; f < last.GetNumFaces(); ++f) {
    const Far::ConstIndexArray corners = last.GetFaceVertices(f);
    op.face_sizes[static_cast<size_t>(f)] = corners.size();
    for (int c = 0; c < corners.size(); ++c) op.face_vertices.push_back(corners[c]);
  }
  return op;
}

Rig subdivide_rig(const Rig& rig, const SubdivisionOptions& options) {
  const SubdivisionOperator op = make_subdivision_operator(rig.neutral, options);
  Rig out;
  out.neutral = op.refine(rig.neutral.V);
  out.shape_names = rig.shape_names;
  out.description = rig.description;
  out.deltas.reserve(rig.deltas.size());
  for (const Positions& delta : rig.deltas) out.deltas.push_back(op.S * delta);
  if (!rig.regions.empty()) {
    out.regions.names = rig.regions.names;
    out.regions.vertex_region.resize(static_cast<size_t>(op.S.rows()));
    for (Eigen::Index i = 0; i < op.S.outerSize(); ++i) {
      double best = -1.0;
      int label = 0;
      for (decltype(op.S)::InnerIterator it(op.S, i); it; ++it) {
        if (it.value() > best) {
          best = it.value();
          label = rig.regions.vertex_region[static_cast<size_t>(it.col())];
        }
      }
      out.regions.vertex_region[static_cast<size_t>(i)] = label;
    }
  }
  return out;
}

}  // namespace fg
