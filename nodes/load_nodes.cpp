// Load Mesh, Load Rig, Load Animation, Open Sequence, Load Markers: files of a retargeting case
// onto wires.
#include <cstdint>
#include <filesystem>

#include "core/error.hpp"
#include "core/io/animation.hpp"
#include "core/io/case_json.hpp"
#include "core/io/gltf.hpp"
#include "core/io/mocap.hpp"
#include "core/io/obj.hpp"
#include "core/io/rig.hpp"
#include "core/io/rig_description.hpp"
#include "core/io/text.hpp"
#include "nodes/face_nodes.hpp"
#include "nodes/face_values.hpp"
#include "nodes/port_names.hpp"

namespace fg::nodes {
namespace {

using graph::ComputeContext;
using graph::ParamSpec;

namespace fs = std::filesystem;

// The Path parameter `name`, which must be set.
fs::path required_path(const ComputeContext& ctx, const std::string& name) {
  const std::string& path = ctx.param_as<std::string>(name);
  if (path.empty()) throw InputError("parameter '" + name + "' is empty: give a file");
  return path;
}

// The `optional` parameter's case: set, and the path empty or missing (the node outputs nothing).
bool optional_and_absent(const ComputeContext& ctx) {
  const std::string& path = ctx.param_as<std::string>("path");
  return ctx.param_as<bool>("optional") && (path.empty() || !fs::exists(path));
}

class LoadMesh final : public graph::Node {
 public:
  LoadMesh() {
    add_output<Mesh>(port::mesh, "the mesh, faces as in the file");
    add_param(ParamSpec::path("path", "").describe("OBJ file").hint("file:*.obj").track_file());
  }
  void compute(ComputeContext& ctx) const override {
    ctx.output(port::mesh, read_obj(required_path(ctx, "path")));
  }
};

class LoadRig final : public graph::Node {
 public:
  LoadRig() {
    add_output<Rig>(port::rig, "neutral plus named shapes (deltas)");
    add_param(ParamSpec::path("path", "")
                  .describe("a folder (neutral.obj + shapes/NAME.obj), a .gltf/.glb with morph "
                            "targets, or an .fbx/.dae with blendshapes")
                  .hint("file:*.gltf *.glb *.fbx *.dae|folder")
                  .track_file());
    add_param(ParamSpec::path("description", "")
                  .describe("the rig description: per-shape limits and gains, exclusive and "
                            "symmetry relations (JSON); empty: FOLDER/rig.json or NAME.rig.json "
                            "beside the rig, when present")
                  .hint("file:*.json")
                  .track_file());
  }
  void compute(ComputeContext& ctx) const override {
    const fs::path path = required_path(ctx, "path");
    Rig rig = read_rig_geometry(path);
    // A description given but missing is an error; the one beside the rig is optional.
    const std::string& given = ctx.param_as<std::string>("description");
    const fs::path description = rig_description_file(path, given);
    if (!given.empty() || fs::exists(description))
      rig.description = read_rig_description(description, rig.shape_names);
    ctx.output(port::rig, std::move(rig));
  }
  // The description file, given or beside the rig, is keyed by its content: no parameter names
  // the one beside a glTF, and an editor's save may keep the size within one mtime tick. Saving
  // it (the attribute editor's rig description section) re-runs Load Rig and what follows.
  std::vector<std::string> implied_input_files(
      const std::vector<graph::ParamValue>& params) const override {
    const auto& path = std::get<std::string>(params[static_cast<size_t>(param_index("path"))]);
    const auto& given =
        std::get<std::string>(params[static_cast<size_t>(param_index("description"))]);
    if (path.empty() && given.empty()) return {};
    return {rig_description_file(path, given).string()};
  }
};

// The files of `all` whose frame numbers lie in `range` (`text`, the parameter's value; `what`
// names the input in the message).
ObjSequence select_files(const ObjSequence& all, const FrameRange& range, const std::string& text,
                         const char* what) {
  ObjSequence kept;
  for (int f = 0; f < all.num_frames(); ++f)
    if (range.contains(all.frame_numbers[static_cast<size_t>(f)])) {
      kept.frame_numbers.push_back(all.frame_numbers[static_cast<size_t>(f)]);
      kept.files.push_back(all.files[static_cast<size_t>(f)]);
    }
  if (kept.files.empty())
    throw InputError(std::string("parameter 'frames': no frame of the ") + what + " lies in " +
                     text + " (it has frames " + std::to_string(all.frame_numbers.front()) + "-" +
                     std::to_string(all.frame_numbers.back()) + ")");
  return kept;
}

// The frames of `a` whose numbers lie in `range` (moved, never copied: a long shot is most of
// the process's memory).
Animation select_frames(Animation a, const FrameRange& range, const std::string& text) {
  std::vector<Positions> frames = std::move(a.frames);
  const std::vector<int> numbers = std::move(a.frame_numbers);
  a.frames.clear();
  a.frame_numbers.clear();
  for (size_t i = 0; i < numbers.size(); ++i)
    if (range.contains(numbers[i])) {
      a.frame_numbers.push_back(numbers[i]);
      a.frames.push_back(std::move(frames[i]));
    }
  if (a.frames.empty())
    throw InputError("parameter 'frames': no frame of the animation lies in " + text +
                     " (it has frames " + std::to_string(numbers.front()) + "-" +
                     std::to_string(numbers.back()) + ")");
  return a;
}

class LoadAnimation final : public graph::Node {
 public:
  LoadAnimation() {
    add_output<Animation>(port::animation,
                          "the frames read (an empty animation when optional "
                          "and no file is given)");
    add_param(ParamSpec::path("path", "")
                  .describe("an OBJ sequence (folder of frame_NNNN.obj, or a printf pattern), a "
                            ".gltf/.glb weights animation, or marker mocap (.csv / .trc)")
                  .hint("file:*.gltf *.glb *.csv *.trc|folder")
                  .track_file());
    add_param(ParamSpec::text("frames", "")
                  .describe("frame numbers to keep: A-B, A-, -B, A, or empty for all (the analysis "
                            "sees only these)"));
    add_param(ParamSpec::real("fps", 0.0)
                  .range(0, 1000)
                  .describe("frame rate; 0 takes it from the file (30 for OBJ sequences)"));
    add_param(ParamSpec::boolean("optional", false)
                  .describe("an empty path or a missing file gives an empty animation instead of "
                            "an error (e.g. a ground truth that may be absent)"));
    add_param(ParamSpec::integer("max_gap", kDefaultMaxMarkerGap)
                  .range(0, 1000000)
                  .describe("marker mocap: the longest gap (occluded marker, in frames) that is "
                            "filled, linearly between the recorded frames around it or held at "
                            "the take's ends; over a longer gap the marker drops out of those "
                            "frames' solves"));
  }
  void compute(ComputeContext& ctx) const override {
    if (optional_and_absent(ctx)) {
      ctx.output(port::animation, Animation{});
      return;
    }
    const std::string& frames = ctx.param_as<std::string>("frames");
    ctx.output(port::animation,
               read_kept_frames(required_path(ctx, "path"), ctx.param_as<double>("fps"),
                                static_cast<int>(ctx.param_as<std::int64_t>("max_gap")),
                                parse_frame_range(frames, "frames"), frames));
  }

 private:
  // The animation at `path` (fps ≤ 0: the file's), its frames in `range` only (`text`, the
  // parameter's value); of an OBJ sequence, only those frames are read.
  static Animation read_kept_frames(const fs::path& path, double fps, int max_gap,
                                    const FrameRange& range, const std::string& text) {
    const std::optional<double> given = fps > 0 ? std::optional<double>(fps) : std::nullopt;
    const bool selects = range.first || range.last;
    const std::string ext = path.extension().string();
    Animation a;
    if (ext == ".gltf" || ext == ".glb") {
      a = read_gltf_animation(path, given);
    } else if (ext == ".csv" || ext == ".trc") {
      a = ext == ".csv" ? read_marker_csv(path, given, max_gap) : read_marker_trc(path, max_gap);
      if (given) a.fps = *given;
    } else {
      const ObjSequence all = open_obj_sequence(path);
      return read_obj_sequence(selects ? select_files(all, range, text, "animation") : all,
                               given.value_or(30.0), path);
    }
    if (selects) return select_frames(std::move(a), range, text);
    return a;
  }
};

// An OBJ sequence opened, its frames read by the node that needs them, one at a time: a ground
// truth the Error Report compares with once need not be resident (24 bytes per vertex and frame).
class OpenSequence final : public graph::Node {
 public:
  OpenSequence() {
    add_output<ObjSequence>(port::frames,
                            "the sequence's frame numbers and files (none when optional and no "
                            "file is given)");
    add_param(ParamSpec::path("path", "")
                  .describe("an OBJ sequence: a folder of frame_NNNN.obj, or a printf pattern")
                  .hint("folder")
                  .track_file());
    add_param(
        ParamSpec::text("frames", "")
            .describe(
                "frame numbers to keep: A-B, A-, -B, A, or empty for all (as Load Animation's)"));
    add_param(ParamSpec::boolean("optional", false)
                  .describe("an empty path or a missing folder gives no frames instead of an "
                            "error (e.g. a ground truth that may be absent)"));
  }
  void compute(ComputeContext& ctx) const override {
    if (optional_and_absent(ctx)) {
      ctx.output(port::frames, ObjSequence{});
      return;
    }
    const std::string& frames = ctx.param_as<std::string>("frames");
    const FrameRange range = parse_frame_range(frames, "frames");
    ctx.output(port::frames, select_files(open_obj_sequence(required_path(ctx, "path")), range,
                                          frames, "sequence"));
  }
};

class LoadMarkers final : public graph::Node {
 public:
  LoadMarkers() {
    add_output<CaseMarkers>(port::markers, "marker correspondences and target regions");
    add_param(ParamSpec::path("markers", "")
                  .describe("markers.json: source vertex (or mocap marker) ↔ target vertex, region")
                  .hint("file:*.json")
                  .track_file());
    add_param(ParamSpec::path("regions", "")
                  .describe("regions.json: a region per target vertex; empty: each vertex takes "
                            "the region of its nearest marker")
                  .hint("file:*.json")
                  .track_file());
  }
  void compute(ComputeContext& ctx) const override {
    CaseMarkers out;
    out.markers = read_markers_json(required_path(ctx, "markers"));
    const std::string& regions = ctx.param_as<std::string>("regions");
    if (!regions.empty()) out.regions = read_regions_json(regions);
    ctx.output(port::markers, std::move(out));
  }
};

}  // namespace

FrameRange parse_frame_range(const std::string& text, const std::string& parameter) {
  FrameRange range;
  if (text.empty()) return range;
  auto bad = [&] {
    return InputError(parameter + ": '" + text + "' is not a frame range (A-B, A-, -B or A)");
  };
  // A leading '-' opens the range on the left; frame numbers are not negative.
  const size_t dash = text.find('-', 1);
  const std::string a = dash == std::string::npos ? text : text.substr(0, dash);
  const std::string b = dash == std::string::npos ? text : text.substr(dash + 1);
  int value = 0;
  if (text[0] == '-') {
    if (!parse_int(text.substr(1), value)) throw bad();
    range.last = value;
    return range;
  }
  if (!parse_int(a, value)) throw bad();
  range.first = value;
  if (b.empty()) return range;
  if (!parse_int(b, value)) throw bad();
  range.last = value;
  if (*range.last < *range.first) throw bad();
  return range;
}

void register_load_nodes(graph::Registry& registry) {
  registry.register_node<LoadMesh>({kLoadMesh, "Load", 1, "Reads a mesh from an OBJ file."});
  registry.register_node<LoadRig>(
      {kLoadRig, "Load", 1,
       "Reads a blendshape rig: a folder of OBJs, glTF 2.0 morph targets, or FBX/DAE "
       "blendshapes, with its description (rig.json: per-shape limits, relations) when "
       "present."});
  registry.register_node<LoadAnimation>(
      {kLoadAnimation, "Load", 1,
       "Reads a source (or ground-truth) animation: OBJ sequence, glTF weights animation or "
       "marker mocap, optionally limited to a range of frame numbers."});
  registry.register_node<OpenSequence>(
      {kOpenSequence, "Load", 1,
       "Opens an OBJ sequence without reading it: each frame is read when a node asks for it "
       "(Error Report's truth_frames), so a long ground truth is never resident as a whole."});
  registry.register_node<LoadMarkers>(
      {kLoadMarkers, "Load", 1, "Reads markers.json and, optionally, regions.json."});
}

}  // namespace fg::nodes
