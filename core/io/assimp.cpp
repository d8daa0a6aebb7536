#include "core/io/assimp.hpp"

#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <cstring>
#include <string_view>
#include <unordered_map>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"

namespace fg {
namespace {

// assimp's FBX and Collada importers give every face corner its own vertex. Corners are welded
// back when their position is the same in the neutral AND in every blendshape (so lips that
// touch at rest but part in jawOpen stay apart); aiProcess_JoinIdenticalVertices does not promise
// that. Returns, per assimp vertex, its welded index; `welded_count` receives the count.
std::vector<int> weld_corners(const aiMesh& mesh, int& welded_count) {
  const unsigned layers = 1 + mesh.mNumAnimMeshes;
  std::unordered_map<std::string, int> index_of;
  std::vector<int> welded(mesh.mNumVertices);
  std::string key(layers * sizeof(aiVector3D), '\0');
  for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
    std::memcpy(key.data(), &mesh.mVertices[v], sizeof(aiVector3D));
    for (unsigned a = 0; a < mesh.mNumAnimMeshes; ++a)
      std::memcpy(key.data() + (a + 1) * sizeof(aiVector3D), &mesh.mAnimMeshes[a]->mVertices[v],
                  sizeof(aiVector3D));
    welded[v] = index_of.try_emplace(key, static_cast<int>(index_of.size())).first->second;
  }
  welded_count = static_cast<int>(index_of.size());
  return welded;
}

Positions welded_positions(const aiVector3D* vertices, unsigned count,
                           const std::vector<int>& welded, int welded_count) {
  Positions P(welded_count, 3);
  for (unsigned v = 0; v < count; ++v)
    P.row(welded[v]) << vertices[v].x, vertices[v].y, vertices[v].z;
  return P;
}

}  // namespace

Rig read_assimp_rig(const std::filesystem::path& path) {
  check_input_file(path);
  Assimp::Importer importer;
  // No post-processing: quads stay quads, nothing is reordered (see weld_corners).
  const aiScene* scene = importer.ReadFile(path.string(), 0);
  if (!scene) throw InputError(path.string() + ": cannot import: " + importer.GetErrorString());
  if (scene->mNumMeshes == 0) throw InputError(path.string() + ": the file has no mesh");

  unsigned best = 0;
  for (unsigned m = 1; m < scene->mNumMeshes; ++m)
    if (scene->mMeshes[m]->mNumAnimMeshes > scene->mMeshes[best]->mNumAnimMeshes) best = m;
  const aiMesh& mesh = *scene->mMeshes[best];
  const std::string where = path.string() + ": mesh " + std::to_string(best) +
                            (mesh.mName.length ? " '" + std::string(mesh.mName.C_Str()) + "'" : "");
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (mesh.mNumAnimMeshes == 0 && ext == ".dae" &&
      read_file(path).find("<morph") != std::string::npos) {
    // assimp 5.2's Collada parser never reads <morph><targets> (its loop inspects the wrong
    // node), so the shapes would vanish without a word.
    throw InputError(path.string() +
                     ": has Collada morph controllers that this assimp cannot import; export "
                     "the rig as glTF 2.0 or FBX instead");
  }
  for (unsigned a = 0; a < mesh.mNumAnimMeshes; ++a) {
    const aiAnimMesh& shape = *mesh.mAnimMeshes[a];
    if (!shape.mVertices || shape.mNumVertices != mesh.mNumVertices) {
      throw InputError(where + ": blendshape '" + std::string(shape.mName.C_Str()) + "' has " +
                       std::to_string(shape.mVertices ? shape.mNumVertices : 0) +
                       " vertices but the mesh has " + std::to_string(mesh.mNumVertices));
    }
  }

  int count = 0;
  const std::vector<int> welded = weld_corners(mesh, count);
  Rig rig;
  rig.neutral.V = welded_positions(mesh.mVertices, mesh.mNumVertices, welded, count);
  for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
    const aiFace& face = mesh.mFaces[f];
    if (face.mNumIndices < 3) continue;  // points and lines carry no surface
    rig.neutral.face_sizes.push_back(static_cast<int>(face.mNumIndices));
    for (unsigned k = 0; k < face.mNumIndices; ++k) {
      if (face.mIndices[k] >= mesh.mNumVertices)
        throw InputError(where + ": face " + std::to_string(f) + " uses vertex " +
                         std::to_string(face.mIndices[k]) + " out of range");
      rig.neutral.face_vertices.push_back(welded[face.mIndices[k]]);
    }
  }
  rig.neutral.validate(where);

  for (unsigned a = 0; a < mesh.mNumAnimMeshes; ++a) {
    const aiAnimMesh& shape = *mesh.mAnimMeshes[a];
    const std::string name =
        shape.mName.length ? std::string(shape.mName.C_Str()) : "shape_" + std::to_string(a);
    // aiAnimMesh holds replacement positions, not offsets.
    rig.add_shape_positions(
        name, welded_positions(shape.mVertices, shape.mNumVertices, welded, count), where);
  }
  return rig;
}

}  // namespace fg
