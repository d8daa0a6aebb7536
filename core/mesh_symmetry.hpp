// The bilateral symmetry of a face mesh, and mirror images of the fields on it: a rig that has
// mouthSmile_L but lacks mouthSmile_R has, in the mirror image of the one, the best guess of the
// other — a real expression of this face, with the skin between the markers moving as it does.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/mesh.hpp"
#include "core/rig.hpp"
#include "core/surface_correspondence.hpp"

namespace fg {

struct MeshSymmetry {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  // unit normal of the mirror plane
  double offset = 0;                                  // the plane: normal · x = offset
  // Per vertex, the point of the surface its reflection lands on (#V).
  SurfaceCorrespondence mirror;
  // RMS over vertices of the distance from a vertex's reflection to the surface, relative to the
  // diagonal of the mesh's bounding box: 0 for an exactly symmetric mesh.
  double mismatch = 0;

  // The reflection of a vector (not a point) through the plane.
  Eigen::Vector3d reflect_vector(const Eigen::Vector3d& d) const {
    return d - 2.0 * normal.dot(d) * normal;
  }
};

// The mirror plane of `neutral` (≥ 3 vertices, with faces): starting from each principal axis
// through the centroid, the plane is refitted to the vertex pairs its reflection matches
// (iterative closest point on the surface, the farthest pairs trimmed), and the axis that ends
// with the smallest mismatch is kept. Throws InputError when the mesh has no faces.
MeshSymmetry find_mesh_symmetry(const Mesh& neutral, int iterations = 10);

// The mirror image of a per-vertex vector field (#V×3, e.g. a shape's delta): at vertex v, the
// reflected field at v's mirror point, M(v) = reflect(field(mirror(v))).
Positions mirror_field(const MeshSymmetry& symmetry, const Positions& field);

// The name of a shape's mirror image by the usual side conventions, swapping the one side token
// in it: eyeBlink_L ↔ eyeBlink_R, browDownLeft ↔ browDownRight, jawLeft ↔ jawRight,
// L_cheek ↔ R_cheek, left_brow ↔ right_brow (case kept). Empty when the name has none.
std::string mirrored_shape_name(const std::string& name);

// A shape the rig lacks whose mirror image it has.
struct MirrorCandidate {
  int source_shape = -1;  // the rig's shape it mirrors
  std::string name;       // mirrored_shape_name of it, else "<name>_mirror" (unused in the rig)
  Positions delta;        // #V×3 mirror_field of the source shape's delta
};

// Per shape of `rig` (its neutral the mesh of `symmetry`), its mirror image, unless the rig already
// has it: a shape of the mirrored name, or any shape (itself included: jawOpen) within
// `same_fraction` × ‖delta‖ of the image (RMS over vertices). Shapes that do not move are skipped.
std::vector<MirrorCandidate> missing_mirror_shapes(const Rig& rig, const MeshSymmetry& symmetry,
                                                   double same_fraction = 0.5);

}  // namespace fg
