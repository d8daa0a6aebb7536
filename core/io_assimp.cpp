#include "core/io_assimp.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include "core/error.hpp"

namespace fg {

Rig read_assimp_rig(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw InputError(path.string() + ": no such file");
  Assimp::Importer importer;
  // No triangulation and no vertex welding: quads stay quads and the blendshape vertices keep
  // their one-to-one order with the mesh's.
  const aiScene* scene = importer.ReadFile(path.string(), 0);
  if (!scene) throw InputError(path.string() + ": cannot import: " + importer.GetErrorString());
  if (scene->mNumMeshes == 0) throw InputError(path.string() + ": the file has no mesh");

  unsigned best = 0;
  for (unsigned m = 1; m < scene->mNumMeshes; ++m)
    if (scene->mMeshes[m]->mNumAnimMeshes > scene->mMeshes[best]->mNumAnimMeshes) best = m;
  const aiMesh& mesh = *scene->mMeshes[best];
  const std::string where = path.string() + ": mesh " + std::to_string(best) +
                            (mesh.mName.length ? " '" + std::string(mesh.mName.C_Str()) + "'" : "");

  Rig rig;
  rig.neutral.V.resize(mesh.mNumVertices, 3);
  for (unsigned v = 0; v < mesh.mNumVertices; ++v)
    rig.neutral.V.row(v) << mesh.mVertices[v].x, mesh.mVertices[v].y, mesh.mVertices[v].z;
  for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
    const aiFace& face = mesh.mFaces[f];
    if (face.mNumIndices < 3) continue;  // points and lines carry no surface
    rig.neutral.face_sizes.push_back(static_cast<int>(face.mNumIndices));
    for (unsigned k = 0; k < face.mNumIndices; ++k)
      rig.neutral.face_vertices.push_back(static_cast<int>(face.mIndices[k]));
  }
  rig.neutral.validate(where);

  for (unsigned a = 0; a < mesh.mNumAnimMeshes; ++a) {
    const aiAnimMesh& shape = *mesh.mAnimMeshes[a];
    const std::string name =
        shape.mName.length ? std::string(shape.mName.C_Str()) : "shape_" + std::to_string(a);
    if (!shape.mVertices || shape.mNumVertices != mesh.mNumVertices) {
      throw InputError(where + ": blendshape '" + name + "' has " +
                       std::to_string(shape.mVertices ? shape.mNumVertices : 0) +
                       " vertices but the mesh has " + std::to_string(mesh.mNumVertices));
    }
    // aiAnimMesh holds replacement positions, not offsets.
    Positions P(mesh.mNumVertices, 3);
    for (unsigned v = 0; v < shape.mNumVertices; ++v)
      P.row(v) << shape.mVertices[v].x, shape.mVertices[v].y, shape.mVertices[v].z;
    rig.add_shape_positions(name, P, where);
  }
  return rig;
}

}  // namespace fg
