// Subdivide and Export: refine a rig for rendering; write rigs, weights, frames and reports.
#include <cstdint>
#include <filesystem>
#include <iostream>

#include "core/error.hpp"
#include "core/io/animation.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/fbx_write.hpp"
#include "core/io/gltf.hpp"
#include "core/io/maya_anim.hpp"
#include "core/io/obj.hpp"
#include "core/io/retarget_report.hpp"
#include "core/io/rig.hpp"
#include "core/io/weights.hpp"
#include "core/subdivision.hpp"
#include "nodes/face_nodes.hpp"
#include "nodes/face_values.hpp"
#include "nodes/port_names.hpp"

namespace fg::nodes {
namespace {

using graph::ComputeContext;
using graph::ParamSpec;

class Subdivide final : public graph::Node {
 public:
  Subdivide() {
    add_input<Rig>(port::rig, "the rig to refine");
    add_output<Rig>(port::rig, "the refined neutral with every shape's delta carried exactly");
    add_param(ParamSpec::integer("levels", 1).range(0, 3).describe("uniform refinement levels"));
    add_param(ParamSpec::choice("scheme", {"automatic", "catmull_clark", "loop"}, "automatic")
                  .describe("automatic: Loop for all-triangle meshes, Catmull-Clark otherwise"));
    set_pass_through(port::rig, port::rig);
  }
  void compute(ComputeContext& ctx) const override {
    SubdivisionOptions o;
    o.levels = static_cast<int>(ctx.param_as<std::int64_t>("levels"));
    const std::string& scheme = ctx.param_as<std::string>("scheme");
    o.scheme = scheme == "loop"            ? SubdivisionScheme::Loop
               : scheme == "catmull_clark" ? SubdivisionScheme::CatmullClark
                                           : SubdivisionScheme::Automatic;
    ctx.output(port::rig, subdivide_rig(ctx.input_as<Rig>(port::rig), o));
  }
};

// What an Export writes, by `format`.
class Export final : public graph::Node {
 public:
  Export() {
    add_input<Rig>(port::rig, "gltf, fbx, obj_shapes, obj_frames (topology)").optional = true;
    add_input<Weights>(port::weights,
                       "gltf, fbx (the weights animation), csv, arkit_csv, maya_anim")
        .optional = true;
    add_input<Animation>(port::animation, "obj_frames: the frames to write").optional = true;
    add_input<RetargetReport>(port::report, "json").optional = true;
    add_output<std::string>(port::path, "the file or folder written");
    add_param(ParamSpec::choice("format",
                                {"gltf", "fbx", "obj_shapes", "obj_frames", "csv", "arkit_csv",
                                 "maya_anim", "json"},
                                "gltf")
                  .describe("gltf: rig with morph targets, targetNames and the weights animation "
                            "(.glb or .gltf); fbx: binary FBX 7.4 rig with blendshape channels "
                            "keyed per frame; obj_shapes: neutral.obj + shapes/NAME.obj; "
                            "obj_frames: frame_NNNN.obj per frame; csv: weights; arkit_csv: "
                            "weights as the 52 ARKit channels (Live Link Face layout); "
                            "maya_anim: .anim curves of a blendShape node's weights; json: "
                            "report"));
    add_param(ParamSpec::text("path", "out.glb")
                  .describe("file (gltf, fbx, csv, arkit_csv, maya_anim, json) or folder "
                            "(obj_*); a relative path lies under the output folder: `facegraph "
                            "run`'s --out, the editor document's output folder")
                  .hint("file:save")
                  .writes_file());
    add_param(ParamSpec::real("fps", 30.0)
                  .range(1e-3, 1000)
                  .describe("gltf, fbx, arkit_csv, maya_anim: the frame rate (key times are "
                            "frame / fps)"));
    add_param(ParamSpec::text("blend_shape_node", "blendShape1")
                  .describe("maya_anim: the blendShape node whose weights the curves key"));
  }
  void compute(ComputeContext& ctx) const override {
    const std::string& format = ctx.param_as<std::string>("format");
    const std::filesystem::path path = ctx.param_as<std::string>("path");
    if (path.empty()) throw InputError("parameter 'path' is empty");
    if (format == "gltf") {
      GltfWriteOptions o;
      o.fps = ctx.param_as<double>("fps");
      const Weights* w =
          ctx.has_input(port::weights) ? &ctx.input_as<Weights>(port::weights) : nullptr;
      write_gltf(path, ctx.input_as<Rig>(port::rig), w, o);
    } else if (format == "fbx") {
      FbxWriteOptions o;
      o.fps = ctx.param_as<double>("fps");
      const Weights* w =
          ctx.has_input(port::weights) ? &ctx.input_as<Weights>(port::weights) : nullptr;
      write_fbx(path, ctx.input_as<Rig>(port::rig), w, o);
    } else if (format == "obj_shapes") {
      write_rig_obj_folder(path, ctx.input_as<Rig>(port::rig));
    } else if (format == "obj_frames") {
      write_obj_sequence(path, ctx.input_as<Rig>(port::rig).neutral,
                         ctx.input_as<Animation>(port::animation));
    } else if (format == "csv") {
      write_weights_csv(path, ctx.input_as<Weights>(port::weights));
    } else if (format == "arkit_csv") {
      const ArkitWeights arkit =
          write_arkit_csv(path, ctx.input_as<Weights>(port::weights), ctx.param_as<double>("fps"));
      if (!arkit.uncarried_shapes.empty()) {
        std::string names;
        for (const std::string& name : arkit.uncarried_shapes)
          names += (names.empty() ? "" : ", ") + name;
        std::cerr << "facegraph: warning: " << path.string() << ": ARKit has no channel for "
                  << arkit.uncarried_shapes.size() << " shape(s), left out: " << names << "\n";
      }
    } else if (format == "maya_anim") {
      MayaAnimOptions o;
      o.fps = ctx.param_as<double>("fps");
      o.node = ctx.param_as<std::string>("blend_shape_node");
      write_maya_anim(path, ctx.input_as<Weights>(port::weights), o);
    } else {
      const RetargetReport& r = ctx.input_as<RetargetReport>(port::report);
      // The cook of every node that fed the report, as the framework recorded it.
      RetargetCosts costs;
      for (const graph::NodeCook& cook : ctx.upstream_cooks()) {
        costs.timings_ms.emplace_back(cook.name, cook.stats.cook_ms);
        costs.output_bytes.emplace_back(cook.name, cook.stats.output_bytes);
      }
      write_file_atomically(path, retarget_report_json(r.result, r.options, &costs));
    }
    ctx.output(port::path, path.string());
  }
};

}  // namespace

void register_output_nodes(graph::Registry& registry) {
  registry.register_node<Subdivide>(
      {kSubdivide, "Geometry", 1,
       "Uniform subdivision (OpenSubdiv Far) of the neutral, carrying every shape's delta with "
       "the same refinement operator."});
  registry.register_node<Export>(
      {kExport, "Output", 1,
       "Writes a glTF 2.0 or FBX rig (blendshapes, names, weights animation), OBJs per shape or "
       "per frame, weights as CSV, ARKit CSV or Maya .anim, or the JSON report; every file "
       "atomically."});
}

}  // namespace fg::nodes
