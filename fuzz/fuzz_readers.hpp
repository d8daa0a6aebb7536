// What each fuzz target does with one input, shared with tests/reliability/fuzz_regressions_test
// (which runs every kept crash input through the same calls in the Release build). A clean
// fg::InputError (graph::PresetError for presets) is a correct answer to bad bytes; any other
// exception, a sanitizer report or a crash is a finding. Inputs go through files (see
// fuzz_input.hpp) because the readers take paths.
#pragma once

#include <cstring>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/graph_runner.hpp"
#include "cli/path_policy.hpp"
#include "core/error.hpp"
#include "core/io/case_json.hpp"
#include "core/io/gltf.hpp"
#include "core/io/mocap.hpp"
#include "core/io/obj.hpp"
#include "core/io/weights.hpp"
#include "fuzz/fuzz_input.hpp"
#include "fuzz/preset_builder.hpp"
#include "graph/error.hpp"
#include "graph/preset.hpp"
#include "nodes/face_nodes.hpp"

namespace fg::fuzz {

// Calls `read`, treating InputError as the expected answer to bad input.
template <class Read>
void expect_input_error_or_success(Read&& read) {
  try {
    read();
  } catch (const InputError&) {
  }
}

// read_marker_csv, with the frame rate from the file and given explicitly.
inline void read_marker_csv_input(const uint8_t* data, size_t size) {
  const std::filesystem::path path = input_file(data, size, "input.csv");
  expect_input_error_or_success([&] { read_marker_csv(path); });
  expect_input_error_or_success([&] { read_marker_csv(path, 24.0); });
}

// The TRC reader, through read_mocap's dispatch by extension.
inline void read_trc_input(const uint8_t* data, size_t size) {
  const std::filesystem::path path = input_file(data, size, "input.trc");
  expect_input_error_or_success([&] { read_mocap(path); });
}

// The weights CSV, the capture CSV (ARKit / Live Link Face) mapped onto a rig's shape names, and
// the name-mapping file in its CSV and JSON forms, all on the same bytes.
inline void read_weights_csv_input(const uint8_t* data, size_t size) {
  static const std::vector<std::string> rig_shapes = {
      "jawOpen", "mouthSmile_L", "mouthSmile_R", "browInnerUp_L", "browInnerUp_R", "eyeBlink_L"};
  const std::filesystem::path csv = input_file(data, size, "input.csv");
  expect_input_error_or_success([&] { read_weights_csv(csv); });
  NameMapping mapping;
  expect_input_error_or_success([&] { mapping = read_name_mapping(csv); });
  const std::filesystem::path json = input_file(data, size, "input.json");
  expect_input_error_or_success([&] { read_name_mapping(json); });
  expect_input_error_or_success(
      [&] { map_weights_to_rig(read_capture_csv(csv).weights, rig_shapes, mapping, "fuzz"); });
}

// markers.json and regions.json on the same bytes, plus the validation a case load runs.
inline void read_case_json_input(const uint8_t* data, size_t size) {
  const std::filesystem::path path = input_file(data, size, "input.json");
  expect_input_error_or_success([&] { read_markers_json(path).validate("fuzz", 100, 100); });
  expect_input_error_or_success([&] { read_regions_json(path); });
}

// read_obj (one pass: exact numbers, faces with their line numbers). A mesh that reads must write
// and read back unchanged.
inline void read_obj_input(const uint8_t* data, size_t size) {
  Mesh mesh;
  try {
    mesh = read_obj(input_file(data, size, "input.obj"));
  } catch (const InputError&) {
    return;
  }
  const std::string text = obj_text(mesh);
  const Mesh again =
      read_obj(input_file(reinterpret_cast<const uint8_t*>(text.data()), text.size(), "again.obj"));
  if (again.V != mesh.V || again.face_vertices != mesh.face_vertices ||
      again.face_sizes != mesh.face_sizes)
    throw std::logic_error("obj_text -> read_obj does not give the mesh back");
}

// Our glTF layer over tinygltf: inputs starting with the binary magic "glTF" go through the
// .glb path, others through .gltf.
inline void read_gltf_input(const uint8_t* data, size_t size) {
  const bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const std::filesystem::path path = input_file(data, size, binary ? "input.glb" : "input.gltf");
  expect_input_error_or_success([&] { read_gltf_rig(path); });
  expect_input_error_or_success([&] { read_gltf_animation(path); });
}

// The graph-preset loader with every face node type registered. A preset that loads must save,
// and what it saves must load again (the round trip docs/graph.md promises).
inline void read_preset_input(const uint8_t* data, size_t size) {
  const graph::Registry& registry = nodes::face_registry();
  const std::string base_dir = scratch_folder().string();
  std::unique_ptr<graph::Graph> graph;
  try {
    graph = graph::load_preset(registry, as_text(data, size), "fuzz.json", base_dir);
  } catch (const graph::PresetError&) {
    return;
  }
  graph::load_preset(registry, graph::save_preset(*graph), "saved.json", base_dir);
}

// The structure-aware preset fuzzer (fuzz/preset_builder.hpp): the bytes choose a main preset
// and its referenced files, written to a fresh folder; loading it as `facegraph run` does (the
// References confined to the folder, the path policy checked against an --out inside it), then
// saving and loading again, may only ever fail with a PresetError or an InputError.
inline void read_structured_preset_input(const uint8_t* data, size_t size) {
  static const std::vector<NodeShape> shapes = [] {
    std::vector<NodeShape> out;
    const graph::Registry& registry = nodes::face_registry();
    for (const graph::NodeTypeEntry* e : registry.node_types()) {
      std::unique_ptr<graph::Node> node;
      try {
        node = registry.create(e->info->name);
      } catch (const std::exception&) {
        continue;  // a Reference needs a file
      }
      NodeShape shape{e->info->name, {}, {}, {}};
      for (const graph::PortSpec& p : node->inputs()) shape.inputs.push_back(p.name);
      for (const graph::PortSpec& p : node->outputs()) shape.outputs.push_back(p.name);
      for (const graph::ParamSpec& p : node->params()) shape.params.push_back(p.name);
      out.push_back(std::move(shape));
    }
    return out;
  }();
  Choices choices(data, size);
  const std::filesystem::path dir = scratch_folder() / "structured";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "sub");
  for (const auto& [name, text] : PresetBuilder(choices, shapes).build())
    std::ofstream(dir / name, std::ios::binary) << text;
  const std::string main = (dir / "main.json").string();
  try {
    const std::unique_ptr<graph::Graph> g = cli::load_preset_confined(main, {});
    cli::PathPolicy policy;
    policy.preset_dir = dir;
    policy.out = dir / "out";
    cli::check_path_policy(*g, policy, main);
    graph::load_preset(nodes::face_registry(), graph::save_preset(*g), "saved.json", dir.string());
  } catch (const InputError&) {
  } catch (const graph::PresetError&) {
  }
}

}  // namespace fg::fuzz
