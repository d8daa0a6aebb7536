// Writes the glTF seed inputs of fuzz/corpus/gltf/: a two-triangle rig with two shapes and a
// weights animation, as .glb and .gltf, with dense and sparse morph targets.
// Usage: fuzz_make_gltf_seeds FOLDER
#include <iostream>

#include "core/io/gltf.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_make_gltf_seeds FOLDER\n";
    return 2;
  }
  const std::filesystem::path folder = argv[1];
  fg::Rig rig;
  rig.neutral.V.resize(4, 3);
  rig.neutral.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  rig.neutral.face_sizes = {4};
  rig.neutral.face_vertices = {0, 1, 2, 3};
  fg::Positions up = rig.neutral.V;
  up(2, 2) = 0.5;
  rig.add_shape_positions("jawOpen", up, "seed");
  fg::Positions left = rig.neutral.V;
  left(0, 0) = -0.25;
  rig.add_shape_positions("mouthSmile_L", left, "seed");
  fg::Weights weights;
  weights.shape_names = rig.shape_names;
  weights.frame_numbers = {0, 1, 2};
  weights.W.resize(3, 2);
  weights.W << 0, 0, 0.5, 0.25, 1, 1;
  fg::GltfWriteOptions dense;
  dense.sparse_targets = false;
  fg::GltfWriteOptions step;
  step.interpolation = fg::GltfWriteOptions::Interpolation::Step;
  fg::write_gltf(folder / "rig_animated.glb", rig, &weights);
  fg::write_gltf(folder / "rig_animated.gltf", rig, &weights, dense);
  fg::write_gltf(folder / "rig_step_sparse.gltf", rig, &weights, step);
  fg::write_gltf(folder / "rig_only.glb", rig);
  return 0;
}
