// The bad-input catalogue (docs/bad-inputs.md): what a technical director gets wrong, the exact
// error a user sees, and proof that no earlier output was damaged. Each case makes its input in a
// scratch folder (a mutated copy of the procedural sample, a written file, a command line), runs
// the real `facegraph` program (or, where no command reaches it, the reader API), and checks the
// exit code and the exact stderr text (the scratch path shown as <tmp>). Every failing program run
// writes to --out of a previous good run's folder: afterwards each file there must be
// byte-identical and no temporary file may remain.
//
// FACEGRAPH_WRITE_CATALOGUE=FILE writes the catalogue from this table;
// BadInputs.CatalogueIsCurrent fails when docs/bad-inputs.md differs from it.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>

#include <functional>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/io/gltf.hpp"
#include "core/io/mocap.hpp"
#include "core/io/obj.hpp"
#include "core/io/weights.hpp"
#include "tests/reliability/program.hpp"
#include "tests/support/temp_folder.hpp"

namespace fg {
namespace {

namespace fs = std::filesystem;
using testing::read_text;
using testing::write_text;

// The shared scratch folder: <tmp>/out/sample (a 6-frame sample case), <tmp>/samples/base.json
// (samples/base_retarget.json, whose defaults read ../out/sample) and <tmp>/good (its outputs).
struct Workspace {
  fs::path root;
  fs::path sample() const { return root / "out" / "sample"; }
  fs::path base_graph() const { return root / "samples" / "base.json"; }
  fs::path good() const { return root / "good"; }
};

const Workspace& workspace() {
  static const Workspace w = [] {
    Workspace ws{fs::temp_directory_path() /
                 ("facegraph-bad-inputs-" + std::to_string(::getpid()))};
    fs::remove_all(ws.root);
    fs::create_directories(ws.root / "samples");
    fs::copy_file(fs::path(FACEGRAPH_SOURCE_DIR) / "samples" / "base_retarget.json",
                  ws.base_graph());
    const testing::ProgramResult sample =
        testing::run_program({"sample", "--out", ws.sample().string(), "--frames", "6"}, ws.root);
    if (sample.exit_code != 0) throw std::runtime_error("facegraph sample failed: " + sample.err);
    const testing::ProgramResult good =
        testing::run_program({"run", ws.base_graph().string(), "--out", ws.good().string(),
                              "--quiet", "--allow-path", ws.root.string()},
                             ws.root);
    if (good.exit_code != 0) throw std::runtime_error("the good run failed: " + good.err);
    return ws;
  }();
  return w;
}

class WorkspaceCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(workspace().root, ec);
  }
};

// How a case runs: the `facegraph` arguments (with extra environment, an optional file-size
// limit), or a reader call for what no command reaches.
struct Invocation {
  std::vector<std::string> args;
  std::vector<std::string> env;
  rlim_t file_size_limit = RLIM_INFINITY;
  std::function<void()> api;
  std::string api_text;  // the call as the catalogue shows it
};

struct BadInput {
  std::string id;
  std::string did;  // what the user did
  std::function<Invocation(const fs::path& dir)> make;
  int exit_code;  // of `facegraph`; unused for reader calls (they throw InputError)
  std::string message;
};

// --- making inputs -----------------------------------------------------------------------------

std::vector<std::string> run_base(std::vector<std::string> sets) {
  std::vector<std::string> args = {"run",
                                   workspace().base_graph().string(),
                                   "--out",
                                   workspace().good().string(),
                                   "--quiet",
                                   "--allow-path",
                                   workspace().root.string()};
  for (std::string& s : sets) {
    args.push_back("--set");
    args.push_back(std::move(s));
  }
  return args;
}

std::vector<std::string> run_graph(const fs::path& graph) {
  return {"run",          graph.string(),           "--out", workspace().good().string(), "--quiet",
          "--allow-path", workspace().root.string()};
}

fs::path copy_of(const fs::path& from, const fs::path& to) {
  fs::create_directories(to.parent_path());
  fs::copy(from, to, fs::copy_options::recursive);
  return to;
}

// A copy of the sample's target rig folder.
fs::path rig_copy(const fs::path& dir) {
  return copy_of(workspace().sample() / "target", dir / "target");
}

// A copy of the sample's source frames folder.
fs::path frames_copy(const fs::path& dir) {
  return copy_of(workspace().sample() / "source" / "frames", dir / "frames");
}

std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("'" + from + "' not found");
  return text.replace(at, from.size(), to);
}

// The sample's markers.json with one edit.
fs::path markers_with(const fs::path& dir, const std::string& from, const std::string& to) {
  const fs::path file = dir / "markers.json";
  write_text(file, replace_once(read_text(workspace().sample() / "markers.json"), from, to));
  return file;
}

// A one-node graph file with the given node JSON (or a whole custom text).
fs::path graph_file(const fs::path& dir, const std::string& text) {
  const fs::path file = dir / "graph.json";
  write_text(file, text);
  return file;
}

const std::string kLoadMesh =
    R"({ "name": "Mesh", "type": "Load Mesh", "type_version": 1, "params": { "path": "m.obj" } })";
const std::string kExport =
    R"({ "name": "Out", "type": "Export", "type_version": 1, "params": { "format": "csv", "path": "w.csv" } })";

std::string graph_text(const std::string& nodes, const std::string& wires = "",
                       int format_version = 1) {
  return "{ \"format_version\": " + std::to_string(format_version) + ",\n  \"nodes\": [ " + nodes +
         " ],\n  \"wires\": [ " + wires + " ] }\n";
}

// `facegraph run GRAPH` with no --allow-path: the path policy as a farm applies it.
std::vector<std::string> run_confined(const fs::path& graph) {
  return {"run", graph.string(), "--out", workspace().good().string(), "--quiet"};
}

// A Load Mesh reading `path` and an Export of format csv writing `export_path` (unwired: the
// policy refuses before anything runs).
std::string load_and_export(const std::string& path, const std::string& export_path) {
  return graph_text(
      R"({ "name": "Mesh", "type": "Load Mesh", "type_version": 1, "params": { "path": ")" + path +
      R"(" } }, { "name": "Out", "type": "Export", "type_version": 1, "params": { "format": "csv", "path": ")" +
      export_path + R"(" } })");
}

// A one-shot manifest over the workspace's sample, in folder `dir` (created).
fs::path manifest_in(const fs::path& dir) {
  const fs::path s = workspace().sample();
  std::string row = "sh010";
  for (const fs::path& cell : {dir / "sh010", s / "source" / "neutral.obj", s / "source" / "frames",
                               s / "target", s / "markers.json", s / "regions.json", s / "truth"})
    row += ",\"" + cell.string() + "\"";  // quoted: the folder's name may hold a line break
  write_text(
      dir / "shots.csv",
      "shot,out,source_neutral,source_animation,target_rig,markers,regions,truth\n" + row + "\n");
  return dir / "shots.csv";
}

std::vector<std::string> batch_slurm(const fs::path& manifest, std::vector<std::string> more = {}) {
  std::vector<std::string> args = {"batch",      workspace().base_graph().string(),
                                   "--manifest", manifest.string(),
                                   "--engine",   "slurm"};
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

// A chain of `count` presets, each referencing the next `fanout` times; returns the first.
fs::path reference_tree(const fs::path& dir, int count, int fanout) {
  for (int level = 0; level < count; ++level) {
    std::string nodes;
    for (int k = 0; level + 1 < count && k < fanout; ++k)
      nodes += std::string(k ? ", " : "") + R"({ "name": "R)" + std::to_string(k) +
               R"(", "type": "Reference", "type_version": 1, "reference": "level)" +
               std::to_string(level + 1) + R"(.json", "params": {} })";
    write_text(dir / ("level" + std::to_string(level) + ".json"), graph_text(nodes));
  }
  return dir / "level0.json";
}

void make_fifo(const fs::path& path) {
  fs::create_directories(path.parent_path());
  if (::mkfifo(path.c_str(), 0644) != 0) throw std::runtime_error("mkfifo failed");
}

// A sparse file of `bytes` (no disk used): a giant that must be refused, not read.
void make_sparse(const fs::path& path, std::uintmax_t bytes) {
  write_text(path, "");
  fs::resize_file(path, bytes);
}

fs::path plugin_folder(const fs::path& dir, const std::string& plugin) {
  const fs::path folder = dir / "plugins";
  fs::create_directories(folder);
  fs::copy_file(fs::path(FACEGRAPH_TEST_PLUGIN_DIR) / (plugin + ".so"), folder / (plugin + ".so"));
  return folder;
}

Invocation program(std::vector<std::string> args) {
  Invocation i;
  i.args = std::move(args);
  return i;
}

Invocation reader(std::string text, std::function<void()> call) {
  Invocation i;
  i.api = std::move(call);
  i.api_text = std::move(text);
  return i;
}

// --- the catalogue -------------------------------------------------------------------------------

const std::vector<BadInput>& catalogue() {
  static const std::vector<BadInput> cases = {
      // Meshes (OBJ)
      {"missing-file", "`--set` an input path to a file that does not exist",
       [](const fs::path& dir) {
         return program(run_base({"source_neutral=" + (dir / "nope.obj").string()}));
       },
       2,
       "facegraph run: error: parameter 'source_neutral' (SourceNeutral.path): "
       "'<tmp>/missing-file/nope.obj' does not exist"},
      {"empty-obj", "gave an empty OBJ file as the source neutral",
       [](const fs::path& dir) {
         write_text(dir / "empty.obj", "");
         return program(run_base({"source_neutral=" + (dir / "empty.obj").string()}));
       },
       1,
       "facegraph run: error: SourceNeutral.mesh: <tmp>/empty-obj/empty.obj: empty mesh (no "
       "vertices)"},
      {"binary-garbage-obj", "gave a binary file (a .glb renamed to .obj) as an OBJ",
       [](const fs::path& dir) {
         copy_of(workspace().good() / "rig.glb", dir / "rig.obj");
         return program(run_base({"source_neutral=" + (dir / "rig.obj").string()}));
       },
       1,
       "facegraph run: error: SourceNeutral.mesh: <tmp>/binary-garbage-obj/rig.obj: not an OBJ "
       "file (binary data, no 'v' lines)"},
      {"obj-face-index-out-of-range", "an OBJ face refers to a vertex the file does not have",
       [](const fs::path& dir) {
         write_text(dir / "face.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
         return program(run_base({"source_neutral=" + (dir / "face.obj").string()}));
       },
       1,
       "facegraph run: error: SourceNeutral.mesh: <tmp>/obj-face-index-out-of-range/face.obj:4: "
       "face index 9 out of range (the mesh has 3 vertices)"},
      {"obj-nan", "an OBJ with a NaN coordinate",
       [](const fs::path& dir) {
         write_text(dir / "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
         return program(run_base({"source_neutral=" + (dir / "nan.obj").string()}));
       },
       1,
       "facegraph run: error: SourceNeutral.mesh: <tmp>/obj-nan/nan.obj:2: vertex 1 has a NaN or "
       "infinite coordinate"},
      {"obj-truncated", "the source neutral OBJ was cut off mid-file (an interrupted copy)",
       [](const fs::path& dir) {
         const std::string text = read_text(workspace().sample() / "source" / "neutral.obj");
         write_text(dir / "neutral.obj", text.substr(0, text.find("\nf ") + 6));
         return program(run_base({"source_neutral=" + (dir / "neutral.obj").string()}));
       },
       1,
       "facegraph run: error: SourceNeutral.mesh: <tmp>/obj-truncated/neutral.obj:9134: a face "
       "needs at least 3 corners, found 2"},
      {"rig-shape-vertex-count", "one blendshape OBJ of the target rig has another topology",
       [](const fs::path& dir) {
         const fs::path rig = rig_copy(dir);
         fs::copy_file(testing::fixture("quad_cube.obj"), rig / "shapes" / "jawOpen.obj",
                       fs::copy_options::overwrite_existing);
         return program(run_base({"target_rig=" + rig.string()}));
       },
       1,
       "facegraph run: error: TargetRig.rig: "
       "<tmp>/rig-shape-vertex-count/target/shapes/jawOpen.obj: 8 vertices but the neutral "
       "neutral.obj has 9132"},
      {"source-frame-vertex-count", "one frame of the source OBJ sequence has another vertex count",
       [](const fs::path& dir) {
         const fs::path frames = frames_copy(dir);
         fs::copy_file(testing::fixture("quad_cube.obj"), frames / "frame_0003.obj",
                       fs::copy_options::overwrite_existing);
         return program(run_base({"source_animation=" + frames.string()}));
       },
       1,
       "facegraph run: error: SourceAnimation.animation: "
       "<tmp>/source-frame-vertex-count/frames/frame_0003.obj: 8 vertices but frame_0001.obj has "
       "9132"},
      {"rig-folder-without-neutral", "pointed the target rig at a folder without neutral.obj",
       [](const fs::path& dir) {
         const fs::path rig = rig_copy(dir);
         fs::remove(rig / "neutral.obj");
         return program(run_base({"target_rig=" + rig.string()}));
       },
       1,
       "facegraph run: error: TargetRig.rig: <tmp>/rig-folder-without-neutral/target: a rig folder "
       "needs neutral.obj"},
      // Markers and regions
      {"markers-malformed-json", "markers.json with a missing comma",
       [](const fs::path& dir) {
         return program(run_base(
             {"markers=" +
              markers_with(dir, "\"region\": \"upper\",", "\"region\": \"upper\"").string()}));
       },
       1,
       "facegraph run: error: Markers.markers: <tmp>/markers-malformed-json/markers.json:6: "
       "malformed JSON ([json.exception.parse_error.101] parse error at line 6, column 21: syntax "
       "error while parsing object - unexpected string literal; expected '}')"},
      {"markers-duplicate-name", "two markers with the same name",
       [](const fs::path& dir) {
         return program(run_base(
             {"markers=" + markers_with(dir, "\"glabella\"", "\"forehead_center\"").string()}));
       },
       1,
       "facegraph run: error: Markers.markers: <tmp>/markers-duplicate-name/markers.json: marker 1 "
       "'forehead_center' appears twice"},
      {"markers-duplicate-vertex",
       "two markers on the same target vertex (a duplicated marker index)",
       [](const fs::path& dir) {
         return program(run_base(
             {"markers=" +
              markers_with(dir, "\"target_vertex\": 6253", "\"target_vertex\": 7667").string()}));
       },
       1,
       "facegraph run: error: Markers.markers: <tmp>/markers-duplicate-vertex/markers.json: marker "
       "1 'glabella': target_vertex 7667 is already used by another marker"},
      {"marker-target-vertex-out-of-range", "a marker index beyond the target mesh's vertex count",
       [](const fs::path& dir) {
         return program(run_base(
             {"markers=" +
              markers_with(dir, "\"target_vertex\": 6253", "\"target_vertex\": 9132").string()}));
       },
       1,
       "facegraph run: error: Match: markers.json: marker 1 'glabella': target_vertex 9132 out of "
       "range (the target has 9132 vertices)"},
      {"marker-source-vertex-out-of-range",
       "a marker outside the source mesh (index past its last vertex)",
       [](const fs::path& dir) {
         return program(run_base(
             {"markers=" +
              markers_with(dir, "\"source_vertex\": 6253", "\"source_vertex\": 100000").string()}));
       },
       1,
       "facegraph run: error: Match: markers.json: marker 'glabella' source_vertex 100000 is out "
       "of range (the source has 9132 vertices)"},
      {"marker-negative-vertex", "a marker with a negative vertex index",
       [](const fs::path& dir) {
         return program(run_base(
             {"markers=" +
              markers_with(dir, "\"source_vertex\": 6253", "\"source_vertex\": -1").string()}));
       },
       1,
       "facegraph run: error: Markers.markers: <tmp>/marker-negative-vertex/markers.json: marker 1 "
       "'glabella': \"source_vertex\" must be a non-negative integer, not -1"},
      {"marker-unknown-region", "a marker in a region regions.json does not name",
       [](const fs::path& dir) {
         return program(run_base(
             {"markers=" +
              markers_with(dir, "\"region\": \"upper\"", "\"region\": \"middle\"").string()}));
       },
       1,
       "facegraph run: error: Match: regions: the markers use region 'middle' but the target's "
       "regions do not name it"},
      {"regions-label-out-of-range",
       "regions.json labels a vertex with a region number it does not list",
       [](const fs::path& dir) {
         const fs::path file = dir / "regions.json";
         write_text(file,
                    replace_once(read_text(workspace().sample() / "regions.json"), "[1,", "[7,"));
         return program(run_base({"regions=" + file.string()}));
       },
       1,
       "facegraph run: error: Markers.markers: <tmp>/regions-label-out-of-range/regions.json: "
       "target_vertex_region[0] = 7 is not a region index (there are 2 regions)"},
      // Mocap, weights, captures
      {"trc-truncated", "a TRC marker capture cut off inside a data row",
       [](const fs::path& dir) {
         const std::string text = read_text(testing::fixture("markers.trc"));
         write_text(dir / "markers.trc", text.substr(0, text.size() - 20));
         return program(run_base({"source_animation=" + (dir / "markers.trc").string()}));
       },
       1,
       "facegraph run: error: SourceAnimation.animation: <tmp>/trc-truncated/markers.trc:10: 7 "
       "fields where 11 are expected (marker 'RMouth' is missing)"},
      {"marker-csv-gap",
       "a marker CSV with an empty field (a dropped marker): no error since issue 15, the gap is "
       "filled and listed in report.json's marker_gap_fills",
       [](const fs::path& dir) {
         write_text(dir / "markers.csv",
                    replace_once(read_text(testing::fixture("markers.csv")), "-4.02,", ","));
         const fs::path file = dir / "markers.csv";
         return reader("read_marker_csv(<tmp>/marker-csv-gap/markers.csv)",
                       [file] { read_mocap(file); });
       },
       0, "(no error)"},
      {"marker-csv-long-gap",
       "a marker occluded for 12 frames, longer than max_gap (10): no error, the marker drops out "
       "of those frames' solves (listed as dropped in report.json's marker_gap_fills)",
       [](const fs::path& dir) {
         std::string text = "frame,time,A_x,A_y,A_z\n";
         for (int f = 1; f <= 20; ++f) {
           const bool gap = f >= 4 && f <= 15;
           text +=
               std::to_string(f) + "," + std::to_string(f / 30.0) + (gap ? ",,," : ",1,2,3") + "\n";
         }
         write_text(dir / "markers.csv", text);
         const fs::path file = dir / "markers.csv";
         return reader("read_marker_csv(<tmp>/marker-csv-long-gap/markers.csv)",
                       [file] { read_mocap(file); });
       },
       0, "(no error)"},
      {"marker-never-recorded", "a marker CSV column that is empty in every frame",
       [](const fs::path& dir) {
         write_text(dir / "markers.csv",
                    "time,A_x,A_y,A_z,B_x,B_y,B_z\n0,1,2,3,,,\n0.1,1,2,3,,,\n");
         const fs::path file = dir / "markers.csv";
         return reader("read_marker_csv(<tmp>/marker-never-recorded/markers.csv)",
                       [file] { read_mocap(file); });
       },
       0, "<tmp>/marker-never-recorded/markers.csv: marker 'B' has no recorded frame"},
      {"trc-duplicate-marker", "a TRC capture naming one marker twice",
       [](const fs::path& dir) {
         write_text(dir / "markers.trc",
                    replace_once(read_text(testing::fixture("markers.trc")), "RMouth", "LMouth"));
         return program(run_base({"source_animation=" + (dir / "markers.trc").string()}));
       },
       1,
       "facegraph run: error: SourceAnimation.animation: <tmp>/trc-duplicate-marker/markers.trc:4: "
       "marker 'LMouth' appears twice"},
      {"trc-case-duplicate-marker",
       "a TRC capture with two markers whose names differ only in case",
       [](const fs::path& dir) {
         write_text(dir / "markers.trc",
                    replace_once(read_text(testing::fixture("markers.trc")), "RMouth", "lmouth"));
         return program(run_base({"source_animation=" + (dir / "markers.trc").string()}));
       },
       1,
       "facegraph run: error: SourceAnimation.animation: "
       "<tmp>/trc-case-duplicate-marker/markers.trc:4: markers 'LMouth' and 'lmouth' differ only "
       "in case; rename one"},
      {"marker-csv-case-duplicate", "a marker CSV with columns A_x.. and a_x.. (one marker twice)",
       [](const fs::path& dir) {
         write_text(dir / "markers.csv", "time,A_x,A_y,A_z,a_x,a_y,a_z\n0,0,0,0,1,1,1\n");
         const fs::path file = dir / "markers.csv";
         return reader("read_marker_csv(<tmp>/marker-csv-case-duplicate/markers.csv)",
                       [file] { read_mocap(file); });
       },
       0,
       "<tmp>/marker-csv-case-duplicate/markers.csv:1: markers 'A' and 'a' differ only in case; "
       "rename one"},
      {"trc-frames-not-increasing", "a TRC capture whose frame numbers go back",
       [](const fs::path& dir) {
         write_text(dir / "markers.trc", replace_once(read_text(testing::fixture("markers.trc")),
                                                      "4\t0.025000", "2\t0.025000"));
         const fs::path file = dir / "markers.trc";
         return reader("read_marker_trc(<tmp>/trc-frames-not-increasing/markers.trc)",
                       [file] { read_mocap(file); });
       },
       0, "<tmp>/trc-frames-not-increasing/markers.trc: frame 2 does not follow frame 3"},
      {"weights-csv-column-count", "a weights CSV row with one value too many",
       [](const fs::path& dir) {
         const fs::path file = dir / "weights.csv";
         write_text(file, "frame,jawOpen,mouthSmile_L\n1,0.5,0.25\n2,0.5,0.25,0.125\n");
         return reader("read_weights_csv(<tmp>/weights-csv-column-count/weights.csv)",
                       [file] { read_weights_csv(file); });
       },
       0, "<tmp>/weights-csv-column-count/weights.csv:3: 4 fields where the header has 3"},
      {"weights-csv-nan", "a weights CSV with a NaN weight",
       [](const fs::path& dir) {
         const fs::path file = dir / "weights.csv";
         write_text(file, "frame,jawOpen\n1,0.5\n2,nan\n");
         return reader("read_weights_csv(<tmp>/weights-csv-nan/weights.csv)",
                       [file] { read_weights_csv(file); });
       },
       0, "<tmp>/weights-csv-nan/weights.csv:3: column 'jawOpen' is NaN or infinite"},
      {"weights-csv-no-frame-column", "a weights CSV without its frame column",
       [](const fs::path& dir) {
         const fs::path file = dir / "weights.csv";
         write_text(file, "jawOpen,mouthSmile_L\n0.5,0.25\n");
         return reader("read_weights_csv(<tmp>/weights-csv-no-frame-column/weights.csv)",
                       [file] { read_weights_csv(file); });
       },
       0,
       "<tmp>/weights-csv-no-frame-column/weights.csv:1: the first column must be 'frame' (found "
       "'jawOpen')"},
      {"arkit-two-columns-one-shape", "an ARKit mapping sends two capture columns to one rig shape",
       [](const fs::path& dir) {
         const fs::path capture = dir / "capture.csv";
         write_text(capture, "frame_number,JawOpen,MouthClose\n1,0.5,0.1\n");
         const fs::path mapping = dir / "mapping.csv";
         write_text(mapping, "from,to\nMouthClose,jawOpen\n");
         return reader(
             "map_weights_to_rig(read_capture_csv(capture.csv), {jawOpen}, "
             "read_name_mapping(mapping.csv))",
             [capture, mapping] {
               map_weights_to_rig(read_capture_csv(capture).weights, {"jawOpen"},
                                  read_name_mapping(mapping), capture.string());
             });
       },
       0,
       "<tmp>/arkit-two-columns-one-shape/capture.csv: columns 'JawOpen' and 'MouthClose' both "
       "drive shape 'jawOpen'"},
      {"arkit-mapping-malformed-json", "a JSON name mapping that is not JSON",
       [](const fs::path& dir) {
         const fs::path mapping = dir / "mapping.json";
         write_text(mapping, "{\"JawOpen\": \"jawOpen\",\n \"MouthClose\" }\n");
         return reader("read_name_mapping(<tmp>/arkit-mapping-malformed-json/mapping.json)",
                       [mapping] { read_name_mapping(mapping); });
       },
       0,
       "<tmp>/arkit-mapping-malformed-json/mapping.json:2: malformed JSON "
       "([json.exception.parse_error.101] parse error at line 2, column 15: syntax error while "
       "parsing object separator - unexpected '}'; expected ':')"},
      // glTF
      {"gltf-truncated", "a .glb rig cut off half way (an interrupted download)",
       [](const fs::path& dir) {
         const std::string bytes = read_text(workspace().good() / "rig.glb");
         write_text(dir / "rig.glb", bytes.substr(0, bytes.size() / 2));
         return program(run_base({"target_rig=" + (dir / "rig.glb").string()}));
       },
       1,
       "facegraph run: error: TargetRig.rig: <tmp>/gltf-truncated/rig.glb: cannot read glTF: "
       "Invalid glTF binary."},
      {"gltf-without-morph-targets", "a .glb target rig without morph targets (the neutral only)",
       [](const fs::path& dir) {
         Rig rig;
         rig.neutral = read_obj(workspace().sample() / "target" / "neutral.obj");
         write_gltf(dir / "neutral.glb", rig);
         return program(run_base({"target_rig=" + (dir / "neutral.glb").string()}));
       },
       1, "facegraph run: error: Match: target: the rig has no shapes"},
      // Graph files
      {"graph-missing", "ran a graph file that does not exist",
       [](const fs::path& dir) { return program(run_graph(dir / "nope.json")); }, 2,
       "graph: File does not exist: <tmp>/graph-missing/nope.json\nRun with --help for more "
       "information."},
      {"graph-malformed-json", "a graph file with a syntax error",
       [](const fs::path& dir) {
         return program(run_graph(
             graph_file(dir, "{ \"format_version\": 1,\n  \"nodes\": [ { \"name\": \"M\" ]\n}\n")));
       },
       2,
       "facegraph run: error: <tmp>/graph-malformed-json/graph.json:2:28: malformed JSON: syntax "
       "error while parsing object - unexpected ']'; expected '}'"},
      {"graph-cycle", "wired two nodes into a cycle",
       [](const fs::path& dir) {
         return program(
             {"validate",
              graph_file(
                  dir,
                  graph_text(
                      R"({ "name": "A", "type": "Subdivide", "type_version": 1, "params": {} },
    { "name": "B", "type": "Subdivide", "type_version": 1, "params": {} })",
                      R"({ "from": "A.rig", "to": "B.rig" }, { "from": "B.rig", "to": "A.rig" })"))
                  .string()});
       },
       2,
       "facegraph validate: error: <tmp>/graph-cycle/graph.json: wire B.rig -> A.rig: connecting "
       "'B.rig' to 'A.rig' would make a cycle: B -> A -> B"},
      {"graph-wire-wrong-types", "wired a Mesh output into a Rig input",
       [](const fs::path& dir) {
         return program(
             {"validate",
              graph_file(
                  dir,
                  graph_text(
                      kLoadMesh + ",\n    " +
                          R"({ "name": "Pose", "type": "Apply Weights", "type_version": 1, "params": {} })",
                      R"({ "from": "Mesh.mesh", "to": "Pose.rig" })"))
                  .string()});
       },
       2,
       "facegraph validate: error: <tmp>/graph-wire-wrong-types/graph.json: wire Mesh.mesh -> "
       "Pose.rig: cannot connect 'Mesh.mesh' (Mesh) to 'Pose.rig' (Rig)"},
      {"graph-unknown-node-type", "a graph using a node type no plugin provides",
       [](const fs::path& dir) {
         return program(
             {"validate",
              graph_file(
                  dir,
                  graph_text(
                      R"({ "name": "X", "type": "Magic Fix", "type_version": 1, "params": {} })"))
                  .string()});
       },
       2,
       "facegraph validate: error: <tmp>/graph-unknown-node-type/graph.json: node 'X': unknown "
       "node type 'Magic Fix' (is a plugin missing from FACEGRAPH_PLUGIN_PATH?)"},
      {"graph-unknown-parameter", "a graph setting a parameter the node does not have",
       [](const fs::path& dir) {
         return program(
             {"validate",
              graph_file(
                  dir,
                  graph_text(
                      R"({ "name": "Mesh", "type": "Load Mesh", "type_version": 1, "params": { "pth": "m.obj" } })"))
                  .string()});
       },
       2,
       "facegraph validate: error: <tmp>/graph-unknown-parameter/graph.json: node 'Mesh': type "
       "'Load Mesh' version 1 has no parameter 'pth'"},
      {"graph-parameter-out-of-range", "a graph with a parameter outside its range",
       [](const fs::path& dir) {
         return program(
             {"validate",
              graph_file(
                  dir,
                  graph_text(
                      R"({ "name": "Out", "type": "Export", "type_version": 1, "params": { "fps": -5.0 } })"))
                  .string()});
       },
       2,
       "facegraph validate: error: <tmp>/graph-parameter-out-of-range/graph.json: node 'Out' "
       "parameter 'fps': -5 is outside [0.001, 1000]"},
      {"graph-enum-not-in-choices", "a graph with an enum value that is not one of the choices",
       [](const fs::path& dir) {
         return program(
             {"validate",
              graph_file(
                  dir,
                  graph_text(
                      R"({ "name": "Out", "type": "Export", "type_version": 1, "params": { "format": "usd" } })"))
                  .string()});
       },
       2,
       "facegraph validate: error: <tmp>/graph-enum-not-in-choices/graph.json: node 'Out' "
       "parameter 'format': \"usd\" is not one of: gltf, fbx, obj_shapes, obj_frames, csv, "
       "arkit_csv, maya_anim, json"},
      {"graph-newer-format-version", "opened a graph saved by a newer facegraph",
       [](const fs::path& dir) {
         return program({"validate", graph_file(dir, graph_text(kExport, "", 2)).string()});
       },
       2,
       "facegraph validate: error: <tmp>/graph-newer-format-version/graph.json: format_version 2 "
       "is newer than this build reads (1)"},
      {"graph-newer-node-version", "a node saved with a newer type version than this build has",
       [](const fs::path& dir) {
         return program(
             {"validate",
              graph_file(
                  dir,
                  graph_text(
                      R"({ "name": "Out", "type": "Export", "type_version": 9, "params": {} })"))
                  .string()});
       },
       2,
       "facegraph validate: error: <tmp>/graph-newer-node-version/graph.json: node 'Out': type "
       "'Export' version 9 is newer than this build's version 1"},
      {"graph-reference-missing", "a Reference node to a preset file that is not there",
       [](const fs::path& dir) {
         return program(
             {"validate",
              graph_file(
                  dir,
                  graph_text(
                      R"({ "name": "R", "type": "Reference", "type_version": 1, "reference": "shared/face_setup.json", "params": {} })"))
                  .string()});
       },
       2,
       "facegraph validate: error: <tmp>/graph-reference-missing/graph.json: cannot open "
       "referenced preset '<tmp>/graph-reference-missing/shared/face_setup.json'"},
      {"graph-nothing-to-run", "ran a graph without any Export or Error Report node",
       [](const fs::path& dir) {
         return program(run_graph(graph_file(dir, graph_text(kLoadMesh))));
       },
       2,
       "facegraph run: error: <tmp>/graph-nothing-to-run/graph.json: the graph has no Export or "
       "Error Report node, nothing to run"},
      // Command line
      {"set-unknown-name", "`--set` a name the graph does not expose",
       [](const fs::path&) { return program(run_base({"lambda=0.1"})); }, 2,
       "facegraph run: error: --set lambda: the graph exposes no parameter 'lambda' (it exposes: "
       "source_neutral, source_animation, target_rig, markers, regions, truth, tps_lambda, l2, "
       "temporal)"},
      {"set-bad-value", "`--set` a number parameter to text",
       [](const fs::path&) { return program(run_base({"l2=small"})); }, 2,
       "facegraph run: error: --set l2: 'small' is not a number"},
      {"set-out-of-range", "`--set` a parameter outside its range",
       [](const fs::path&) { return program(run_base({"l2=-1"})); }, 2,
       "facegraph run: error: --set l2: -1 is outside [0, 1000000]"},
      {"frames-reversed", "`--frames` with the end before the start",
       [](const fs::path&) {
         std::vector<std::string> args = run_base({});
         args.insert(args.end(), {"--frames", "5-2"});
         return program(args);
       },
       2, "facegraph run: error: --frames: '5-2' is not a frame range (A-B, A-, -B or A)"},
      {"frames-outside-animation", "`--frames` outside the frames the animation has",
       [](const fs::path&) {
         std::vector<std::string> args = run_base({});
         args.insert(args.end(), {"--frames", "500-600"});
         return program(args);
       },
       1,
       "facegraph run: error: SourceAnimation.animation: parameter 'frames': no frame of the "
       "animation lies in 500-600 (it has frames 1-6)"},
      {"retarget-missing-markers", "`facegraph retarget` on a case folder without markers.json",
       [](const fs::path& dir) {
         const fs::path folder = copy_of(workspace().sample(), dir / "case");
         fs::remove(folder / "markers.json");
         return program(
             {"retarget", folder.string(), "--out", workspace().good().string(), "--quiet"});
       },
       2,
       "facegraph retarget: error: parameter 'markers' (Markers.markers): "
       "'<tmp>/retarget-missing-markers/case/markers.json' does not exist"},
      {"retarget-unknown-strategy", "`facegraph retarget --strategy` with a misspelt value",
       [](const fs::path&) {
         return program({"retarget", workspace().sample().string(), "--out",
                         workspace().good().string(), "--strategy", "greddy"});
       },
       2,
       "facegraph retarget: error: --strategy: \"greddy\" is not one of: none, per_frame, greedy, "
       "clustered, auto"},
      // Outputs
      {"out-under-a-file",
       "`--out` below a path that is a file, not a folder (ENOTDIR; tests run as root, where a "
       "chmod 555 folder would still be writable)",
       [](const fs::path& dir) {
         write_text(dir / "notes.txt", "not a folder\n");
         std::vector<std::string> args = run_base({});
         args[3] = (dir / "notes.txt" / "out").string();
         return program(args);
       },
       1,
       "facegraph run: error: <tmp>/out-under-a-file/notes.txt/out: cannot create the output "
       "folder: Not a directory"},
      {"disk-full",
       "the disk fills up during export (simulated: a 64 KiB file-size limit, RLIMIT_FSIZE, with "
       "SIGXFSZ ignored, so writes fail with EFBIG as on a full disk)",
       [](const fs::path&) {
         Invocation i = program(run_base({}));
         i.file_size_limit = 64 * 1024;
         return i;
       },
       1,
       "facegraph run: error: ExportRig.path: <ws>/good/rig.glb: writing failed: File too large"},
      {"out-is-a-file", "`--out` names an existing file",
       [](const fs::path& dir) {
         write_text(dir / "out", "a file\n");
         std::vector<std::string> args = run_base({});
         args[3] = (dir / "out").string();
         return program(args);
       },
       1,
       "facegraph run: error: <tmp>/out-is-a-file/out: cannot create the output folder: Not a "
       "directory"},
      {"export-replaces-user-folder",
       "an OBJ-shapes Export onto a folder holding the user's own files (no earlier run wrote it)",
       [](const fs::path& dir) {
         write_text(dir / "out" / "shapes" / "notes.txt", "mine\n");
         const fs::path rig = workspace().sample() / "target";
         return program(
             {"run",
              graph_file(
                  dir,
                  graph_text(
                      R"({ "name": "Rig", "type": "Load Rig", "type_version": 1, "params": { "path": ")" +
                          rig.string() +
                          R"(" } }, { "name": "Out", "type": "Export", "type_version": 1, "params": { "format": "obj_shapes", "path": "shapes" } })",
                      R"({ "from": "Rig.rig", "to": "Out.rig" })"))
                  .string(),
              "--out", (dir / "out").string(), "--quiet", "--allow-path",
              workspace().root.string()});
       },
       1,
       "facegraph run: error: <tmp>/export-replaces-user-folder/out/shapes: this run would replace "
       "the folder, but no earlier facegraph run wrote it (no facegraph-run.json names it); move "
       "it away or choose another output path"},
      {"export-overwrites-input", "`--out` the case folder, so weights.csv would overwrite truth's",
       [](const fs::path& dir) {
         const fs::path truth = copy_of(workspace().sample() / "truth", dir / "truth");
         std::vector<std::string> args = run_base({"truth=" + truth.string()});
         args[3] = truth.string();
         return program(args);
       },
       2,
       "facegraph run: error: <ws>/samples/base.json: node 'ExportRig' parameter 'path': "
       "'<tmp>/export-overwrites-input/truth/rig.glb' would overwrite what node 'Truth' parameter "
       "'path' reads ('<tmp>/export-overwrites-input/truth'); choose another --out or path"},
      {"export-weights-shape-named-frame",
       "a rig shape named 'frame', the weights CSV's own first column",
       [](const fs::path& dir) {
         const fs::path rig = rig_copy(dir);
         fs::rename(rig / "shapes" / "jawOpen.obj", rig / "shapes" / "frame.obj");
         return program(run_base({"target_rig=" + rig.string()}));
       },
       1,
       "facegraph run: error: ExportWeights.path: <ws>/good/weights.csv: shape name 'frame' "
       "collides with the frame column"},
      {"gltf-coordinate-beyond-float", "a target shape OBJ with a coordinate of 1e300",
       [](const fs::path& dir) {
         const fs::path rig = rig_copy(dir);
         std::string text = read_text(rig / "shapes" / "jawOpen.obj");
         const size_t v = text.find("\nv ") + 3;
         text.replace(v, text.find(' ', v) - v, "1e300");
         write_text(rig / "shapes" / "jawOpen.obj", text);
         return program(run_graph(graph_file(
             dir,
             graph_text(
                 R"({ "name": "Rig", "type": "Load Rig", "type_version": 1, "params": { "path": ")" +
                     rig.string() +
                     R"(" } }, { "name": "Out", "type": "Export", "type_version": 1, "params": { "format": "gltf", "path": "huge.glb" } })",
                 R"({ "from": "Rig.rig", "to": "Out.rig" })"))));
       },
       1,
       "facegraph run: error: Out.path: <ws>/good/huge.glb: shape 'jawOpen' vertex 0 coordinate x "
       "= 1.0000000000000001e+300 does not fit glTF's 32-bit float (or is not finite)"},
      {"fbx-export-into-a-file", "an FBX Export whose folder is a regular file",
       [](const fs::path& dir) {
         write_text(dir / "blocker", "a file where the folder should be");
         return program(run_graph(graph_file(
             dir,
             graph_text(
                 R"({ "name": "Rig", "type": "Load Rig", "type_version": 1, "params": { "path": ")" +
                     rig_copy(dir).string() +
                     R"(" } }, { "name": "Out", "type": "Export", "type_version": 1, "params": { "format": "fbx", "path": ")" +
                     (dir / "blocker" / "rig.fbx").string() + R"(" } })",
                 R"({ "from": "Rig.rig", "to": "Out.rig" })"))));
       },
       1,
       "facegraph run: error: Out.path: <tmp>/fbx-export-into-a-file/blocker/rig.fbx: cannot "
       "create the folder <tmp>/fbx-export-into-a-file/blocker: Not a directory"},
      {"threads-huge", "`--threads 100000` (more threads than the machine has cores)",
       [](const fs::path& dir) {
         std::vector<std::string> args = run_base({});
         args[3] = (dir / "out").string();  // it succeeds: not over the good run's folder
         args.insert(args.end(), {"--threads", "100000"});
         return program(args);
       },
       0,
       "facegraph run: warning: --threads 100000 is more than this machine's cores; using one "
       "thread per core"},
      {"json-log-invalid-utf8", "a path that is not UTF-8 in a run logged as JSON lines",
       [](const fs::path& dir) {
         write_text(dir / "bad-\xff.obj", "");
         std::vector<std::string> args =
             run_base({"source_neutral=" + (dir / "bad-\xff.obj").string()});
         args.insert(args.end(), {"--log", "json"});
         return program(args);
       },
       1,
       "{\"event\":\"error\",\"message\":\"SourceNeutral.mesh: "
       "<tmp>/json-log-invalid-utf8/bad-\xEF\xBF\xBD.obj: empty mesh (no vertices)\"}"},
      // Special files and sizes
      {"input-fifo", "pointed the source neutral at a FIFO (named pipe)",
       [](const fs::path& dir) {
         make_fifo(dir / "pipe.obj");
         return program(run_base({"source_neutral=" + (dir / "pipe.obj").string()}));
       },
       1,
       "facegraph run: error: SourceNeutral.mesh: <tmp>/input-fifo/pipe.obj: is a FIFO (named "
       "pipe), not a regular file; facegraph reads only regular files"},
      {"input-dev-zero", "pointed the source neutral at /dev/zero",
       [](const fs::path&) { return program(run_base({"source_neutral=/dev/zero"})); }, 1,
       "facegraph run: error: SourceNeutral.mesh: /dev/zero: is a character device, not a regular "
       "file; facegraph reads only regular files"},
      {"input-sparse-giant", "a 2 GB sparse file as the source neutral",
       [](const fs::path& dir) {
         make_sparse(dir / "giant.obj", std::uintmax_t{2} << 30);
         return program(run_base({"source_neutral=" + (dir / "giant.obj").string()}));
       },
       1,
       "facegraph run: error: SourceNeutral.mesh: <tmp>/input-sparse-giant/giant.obj: 2147483648 "
       "bytes, more than the 1073741824-byte limit for an input file (FACEGRAPH_MAX_INPUT_BYTES "
       "raises it)"},
      {"input-dangling-symlink", "the source neutral is a symbolic link to a deleted file",
       [](const fs::path& dir) {
         fs::create_symlink(dir / "gone.obj", dir / "neutral.obj");
         return program(run_base({"source_neutral=" + (dir / "neutral.obj").string()}));
       },
       2,
       "facegraph run: error: parameter 'source_neutral' (SourceNeutral.path): "
       "'<tmp>/input-dangling-symlink/neutral.obj' is a symbolic link to "
       "'<tmp>/input-dangling-symlink/gone.obj', which does not exist"},
      {"input-folder-as-file", "gave a folder where an OBJ file goes",
       [](const fs::path& dir) {
         fs::create_directories(dir / "neutral.obj");
         return program(run_base({"source_neutral=" + (dir / "neutral.obj").string()}));
       },
       1,
       "facegraph run: error: SourceNeutral.mesh: <tmp>/input-folder-as-file/neutral.obj: is a "
       "folder, not a file"},
      {"markers-fifo", "markers.json is a FIFO",
       [](const fs::path& dir) {
         make_fifo(dir / "markers.json");
         return program(run_base({"markers=" + (dir / "markers.json").string()}));
       },
       1,
       "facegraph run: error: Markers.markers: <tmp>/markers-fifo/markers.json: is a FIFO (named "
       "pipe), not a regular file; facegraph reads only regular files"},
      {"gltf-rig-dev-zero", "a glTF rig path that is a character device (a link to /dev/zero)",
       [](const fs::path& dir) {
         fs::create_symlink("/dev/zero", dir / "rig.glb");
         return program(run_base({"target_rig=" + (dir / "rig.glb").string()}));
       },
       1,
       "facegraph run: error: TargetRig.rig: <tmp>/gltf-rig-dev-zero/rig.glb: is a character "
       "device, not a regular file; facegraph reads only regular files"},
      {"gltf-buffer-outside", "a .gltf rig whose buffer URI climbs out of its folder",
       [](const fs::path& dir) {
         write_text(
             dir / "rig.gltf",
             R"({ "asset": { "version": "2.0" }, "buffers": [ { "uri": "../../../../etc/hostname", "byteLength": 4 } ] })");
         return program(run_base({"target_rig=" + (dir / "rig.gltf").string()}));
       },
       1,
       "facegraph run: error: TargetRig.rig: <tmp>/gltf-buffer-outside/rig.gltf: cannot read glTF: "
       "File read error : <tmp>/gltf-buffer-outside/../../../../etc/hostname : "
       "'<tmp>/gltf-buffer-outside/../../../../etc/hostname' lies outside the glTF file's folder; "
       "refused"},
      {"preset-fifo", "validated a preset that is a FIFO",
       [](const fs::path& dir) {
         make_fifo(dir / "graph.json");
         return program({"validate", (dir / "graph.json").string()});
       },
       2,
       "facegraph validate: error: <tmp>/preset-fifo/graph.json: is not a regular file (a FIFO, "
       "device or socket); a preset must be one"},
      {"preset-dev-zero", "validated /dev/zero as a preset",
       [](const fs::path&) {
         return program({"validate", "/dev/zero"});
       },
       2,
       "facegraph validate: error: /dev/zero: is not a regular file (a FIFO, device or socket); a "
       "preset must be one"},
      {"preset-sparse-giant", "a 2 GB sparse preset file",
       [](const fs::path& dir) {
         make_sparse(dir / "graph.json", std::uintmax_t{2} << 30);
         return program({"validate", (dir / "graph.json").string()});
       },
       2,
       "facegraph validate: error: <tmp>/preset-sparse-giant/graph.json: 2147483648 bytes, more "
       "than the 16777216-byte limit for a preset"},
      {"markers-deep-json", "markers.json nested 100000 levels deep",
       [](const fs::path& dir) {
         write_text(dir / "markers.json", std::string(100000, '[') + std::string(100000, ']'));
         return program(run_base({"markers=" + (dir / "markers.json").string()}));
       },
       1,
       "facegraph run: error: Markers.markers: <tmp>/markers-deep-json/markers.json: malformed "
       "JSON (nested deeper than 256 levels)"},
      // Hostile presets
      {"preset-deep-value", "a preset parameter value nested 100000 levels deep (200 KB)",
       [](const fs::path& dir) {
         return program(
             {"validate",
              graph_file(
                  dir,
                  graph_text(
                      R"({ "name": "Mesh", "type": "Load Mesh", "type_version": 1, "params": { "path": )" +
                      std::string(100000, '[') + std::string(100000, ']') + " } }"))
                  .string()});
       },
       2,
       "facegraph validate: error: <tmp>/preset-deep-value/graph.json: malformed JSON: nested "
       "deeper than 256 levels"},
      {"preset-deep-groups", "Groups nested 100000 levels deep",
       [](const fs::path& dir) {
         std::string text;
         for (int i = 0; i < 100000; ++i)
           text +=
               R"({"format_version":1,"nodes":[{"name":"G","type":"Group","type_version":1,"graph":)";
         text += R"({"format_version":1,"nodes":[]})";
         for (int i = 0; i < 100000; ++i) text += "}]}";
         write_text(dir / "graph.json", text);
         return program({"validate", (dir / "graph.json").string()});
       },
       2,
       "facegraph validate: error: <tmp>/preset-deep-groups/graph.json: malformed JSON: nested "
       "deeper than 256 levels"},
      {"preset-reference-fanout", "References fanning out 4 per level for 30 levels (4^30 loads)",
       [](const fs::path& dir) {
         return program({"validate", reference_tree(dir, 30, 4).string()});
       },
       2,
       "facegraph validate: error: <tmp>/preset-reference-fanout/level27.json: the preset expands "
       "to more than 1000 references (at '<tmp>/preset-reference-fanout/level28.json')"},
      {"preset-reference-chain", "a chain of 40 presets, each referencing the next",
       [](const fs::path& dir) {
         return program({"validate", reference_tree(dir, 40, 1).string()});
       },
       2,
       "facegraph validate: error: <tmp>/preset-reference-chain/level32.json: references nest "
       "deeper than 32 levels at '<tmp>/preset-reference-chain/level33.json'"},
      {"preset-reference-cycle", "two presets that reference each other",
       [](const fs::path& dir) {
         write_text(
             dir / "a.json",
             graph_text(
                 R"({ "name": "B", "type": "Reference", "type_version": 1, "reference": "b.json", "params": {} })"));
         write_text(
             dir / "b.json",
             graph_text(
                 R"({ "name": "A", "type": "Reference", "type_version": 1, "reference": "a.json", "params": {} })"));
         return program({"validate", (dir / "a.json").string()});
       },
       2,
       "facegraph validate: error: <tmp>/preset-reference-cycle/b.json: reference cycle: "
       "<tmp>/preset-reference-cycle/a.json -> <tmp>/preset-reference-cycle/b.json -> "
       "<tmp>/preset-reference-cycle/a.json"},
      {"preset-reference-fifo", "a Reference to a FIFO beside the preset",
       [](const fs::path& dir) {
         make_fifo(dir / "shared.json");
         return program(
             {"validate",
              graph_file(
                  dir,
                  graph_text(
                      R"({ "name": "R", "type": "Reference", "type_version": 1, "reference": "shared.json", "params": {} })"))
                  .string()});
       },
       2,
       "facegraph validate: error: <tmp>/preset-reference-fifo/graph.json: "
       "<tmp>/preset-reference-fifo/shared.json: is not a regular file (a FIFO, device or socket); "
       "a preset must be one"},
      {"preset-reference-folder", "a Reference to a folder",
       [](const fs::path& dir) {
         fs::create_directories(dir / "shared");
         return program(
             {"validate",
              graph_file(
                  dir,
                  graph_text(
                      R"({ "name": "R", "type": "Reference", "type_version": 1, "reference": "shared", "params": {} })"))
                  .string()});
       },
       2,
       "facegraph validate: error: <tmp>/preset-reference-folder/graph.json: "
       "<tmp>/preset-reference-folder/shared: is a folder, not a preset file"},
      {"preset-reference-outside", "a Reference that climbs out of the preset's folder",
       [](const fs::path& dir) {
         return program(
             {"validate",
              graph_file(
                  dir,
                  graph_text(
                      R"({ "name": "R", "type": "Reference", "type_version": 1, "reference": "../../../../etc/passwd", "params": {} })"))
                  .string()});
       },
       2,
       "facegraph validate: error: <tmp>/preset-reference-outside/graph.json: reference "
       "'/etc/passwd' lies outside the preset's folder <tmp>/preset-reference-outside; a preset "
       "may read only inside its folder unless --allow-path names a folder holding the path"},
      {"preset-export-absolute", "a preset whose Export writes to an absolute path",
       [](const fs::path& dir) {
         write_text(dir / "m.obj", "v 0 0 0\n");
         return program(
             run_confined(graph_file(dir, load_and_export("m.obj", "/etc/facegraph.csv"))));
       },
       2,
       "facegraph run: error: <tmp>/preset-export-absolute/graph.json: node 'Out' parameter "
       "'path': '/etc/facegraph.csv' writes outside --out <ws>/good; a preset may write only "
       "inside --out unless --allow-path names a folder holding the path"},
      {"preset-export-escapes",
       "a preset whose Export climbs out of --out onto the case's markers.json",
       [](const fs::path& dir) {
         write_text(dir / "m.obj", "v 0 0 0\n");
         return program(
             run_confined(graph_file(dir, load_and_export("m.obj", "../out/sample/markers.json"))));
       },
       2,
       "facegraph run: error: <tmp>/preset-export-escapes/graph.json: node 'Out' parameter 'path': "
       "'<ws>/out/sample/markers.json' writes outside --out <ws>/good; a preset may write only "
       "inside --out unless --allow-path names a folder holding the path"},
      {"preset-load-absolute", "a preset whose loader reads an absolute path (/etc/passwd)",
       [](const fs::path& dir) {
         return program(run_confined(graph_file(dir, load_and_export("/etc/passwd", "w.csv"))));
       },
       2,
       "facegraph run: error: <tmp>/preset-load-absolute/graph.json: node 'Mesh' parameter 'path': "
       "'/etc/passwd' reads outside the preset's folder <tmp>/preset-load-absolute; a preset may "
       "read only inside its folder unless --allow-path names a folder holding the path"},
      {"preset-load-escapes", "a preset whose loader climbs out of its folder with ../",
       [](const fs::path& dir) {
         return program(
             run_confined(graph_file(dir, load_and_export("../../../../etc/passwd", "w.csv"))));
       },
       2,
       "facegraph run: error: <tmp>/preset-load-escapes/graph.json: node 'Mesh' parameter 'path': "
       "'/etc/passwd' reads outside the preset's folder <tmp>/preset-load-escapes; a preset may "
       "read only inside its folder unless --allow-path names a folder holding the path"},
      {"preset-load-symlink-out",
       "a preset reading through a symbolic link in its folder that leads out",
       [](const fs::path& dir) {
         fs::create_directory_symlink("/etc", dir / "data");
         return program(run_confined(graph_file(dir, load_and_export("data/passwd", "w.csv"))));
       },
       2,
       "facegraph run: error: <tmp>/preset-load-symlink-out/graph.json: node 'Mesh' parameter "
       "'path': '<tmp>/preset-load-symlink-out/data/passwd' reads outside the preset's folder "
       "<tmp>/preset-load-symlink-out; a preset may read only inside its folder unless "
       "--allow-path names a folder holding the path"},
      {"validate-export-outside", "`facegraph validate` of a preset writing outside --out",
       [](const fs::path& dir) {
         write_text(dir / "m.obj", "v 0 0 0\n");
         return program({"validate",
                         graph_file(dir, load_and_export("m.obj", "../../x.csv")).string(), "--out",
                         workspace().good().string()});
       },
       2,
       "facegraph validate: error: <tmp>/validate-export-outside/graph.json: node 'Out' parameter "
       "'path': '/tmp/x.csv' writes outside --out <ws>/good; a preset may write only inside --out "
       "unless --allow-path names a folder holding the path"},
      {"allow-path-empty", "`--allow-path` given an empty folder name",
       [](const fs::path&) {
         std::vector<std::string> args = run_base({});
         args.insert(args.end(), {"--allow-path", ""});
         return program(args);
       },
       2, "facegraph run: error: --allow-path: give a folder"},
      // Generated farm scripts
      {"sbatch-newline-in-folder",
       "a shot manifest in a folder whose name holds a line break and a command",
       [](const fs::path& dir) {
         return program(batch_slurm(manifest_in(dir / "seq\n#SBATCH --wrap=x\nrm -rf ~")));
       },
       2,
       "facegraph: error: the manifest path '<tmp>/sbatch-newline-in-folder/seq\\n#SBATCH "
       "--wrap=x\\nrm -rf ~/shots.csv' holds a control character, which cannot be written into the "
       "#SBATCH and comment lines of batch.sbatch (a line break would end the #SBATCH block and "
       "run the rest as a command); rename it"},
      {"sbatch-control-in-partition", "`--partition` with a carriage return",
       [](const fs::path& dir) {
         return program(batch_slurm(manifest_in(dir), {"--partition", "anim\rfx"}));
       },
       2,
       "facegraph: error: --partition 'anim\\rfx' holds a control character, which cannot be "
       "written into the #SBATCH and comment lines of batch.sbatch (a line break would end the "
       "#SBATCH block and run the rest as a command); rename it"},
      {"sbatch-arg-newline", "`--sbatch-arg` with a line break and a command",
       [](const fs::path& dir) {
         return program(batch_slurm(manifest_in(dir), {"--sbatch-arg=--qos=low\ntouch /tmp/x"}));
       },
       2,
       "facegraph: error: --sbatch-arg '--qos=low\\ntouch /tmp/x' holds a control character, which "
       "cannot be written into the #SBATCH and comment lines of batch.sbatch (a line break would "
       "end the #SBATCH block and run the rest as a command); rename it"},
      // The sample command
      {"sample-into-user-folder", "`facegraph sample --out` a folder holding the user's files",
       [](const fs::path& dir) {
         write_text(dir / "case" / "notes.txt", "mine\n");
         return program({"sample", "--out", (dir / "case").string(), "--frames", "2"});
       },
       2,
       "facegraph: error: <tmp>/sample-into-user-folder/case: the folder holds "
       "<tmp>/sample-into-user-folder/case/notes.txt, which an earlier run did not write; choose a "
       "new or empty folder, or remove it"},
      {"sample-over-edited-case", "`facegraph sample --out` over a sample case the user has edited",
       [](const fs::path& dir) {
         const fs::path c = dir / "case";
         if (testing::run_program({"sample", "--out", c.string(), "--frames", "2"}, dir).exit_code)
           throw std::runtime_error("facegraph sample failed");
         write_text(c / "markers.json", read_text(c / "markers.json") + "\n");
         return program({"sample", "--out", c.string(), "--frames", "2"});
       },
       2,
       "facegraph: error: <tmp>/sample-over-edited-case/case: the folder holds "
       "<tmp>/sample-over-edited-case/case/markers.json, which was changed since; choose a new or "
       "empty folder, or remove it"},
      // Plugins
      {"plugin-throws", "a plugin on FACEGRAPH_PLUGIN_PATH throws while registering its nodes",
       [](const fs::path& dir) {
         Invocation i = program({"nodes"});
         i.env = {"FACEGRAPH_PLUGIN_PATH=" + plugin_folder(dir, "throwing_plugin").string()};
         return i;
       },
       0,
       "facegraph: warning: plugin '<tmp>/plugin-throws/plugins/throwing_plugin.so': registration "
       "failed: license server unreachable; nothing from it was registered"},
      {"plugin-wrong-abi", "a plugin built against an older facegraph (another plugin ABI)",
       [](const fs::path& dir) {
         Invocation i = program({"nodes"});
         i.env = {"FACEGRAPH_PLUGIN_PATH=" + plugin_folder(dir, "old_abi_plugin").string()};
         return i;
       },
       0,
       "facegraph: warning: plugin '<tmp>/plugin-wrong-abi/plugins/old_abi_plugin.so': built for "
       "plugin ABI 42, this host has ABI 1; rebuild it"},
  };
  return cases;
}

// --- running a case ------------------------------------------------------------------------------

// Scratch paths as the catalogue shows them: <tmp> for the case's folder, <ws> for the workspace.
std::string normalised(std::string text) {
  const std::string cases = (workspace().root / "cases").string();
  for (size_t at; (at = text.find(cases)) != std::string::npos;)
    text.replace(at, cases.size(), "<tmp>");
  const std::string base = workspace().root.string();
  for (size_t at; (at = text.find(base)) != std::string::npos;)
    text.replace(at, base.size(), "<ws>");
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

struct Outcome {
  int exit_code = 0;
  std::string message;
};

Outcome run(const Invocation& how, const fs::path& dir) {
  if (how.api) {
    try {
      how.api();
    } catch (const InputError& e) {
      return {0, normalised(e.what())};
    }
    return {0, "(no error)"};
  }
  struct rlimit old {};
  ::getrlimit(RLIMIT_FSIZE, &old);
  void (*old_handler)(int) = SIG_DFL;
  if (how.file_size_limit != RLIM_INFINITY) {
    // Inherited by the child: its writes past the limit fail with EFBIG instead of a signal.
    old_handler = ::signal(SIGXFSZ, SIG_IGN);
    const struct rlimit limited = {how.file_size_limit, old.rlim_max};
    ::setrlimit(RLIMIT_FSIZE, &limited);
  }
  const pid_t pid = testing::start_program(how.args, (dir / "stdout").string(),
                                           (dir / "stderr").string(), how.env);
  if (how.file_size_limit != RLIM_INFINITY) {
    ::setrlimit(RLIMIT_FSIZE, &old);
    ::signal(SIGXFSZ, old_handler);
  }
  Outcome o;
  o.exit_code = testing::wait_program(pid);
  o.message = normalised(read_text(dir / "stderr"));
  return o;
}

// The command as the catalogue shows it.
std::string shown(const Invocation& how) {
  if (how.api) return how.api_text;
  std::string text;
  if (how.file_size_limit != RLIM_INFINITY)
    text = "ulimit -f " + std::to_string(how.file_size_limit / 1024) + "; ";
  for (const std::string& e : how.env) text += e + " ";
  text += "facegraph";
  for (const std::string& a : how.args) text += " " + a;
  return normalised(text);
}

std::string markdown_cell(std::string text) {
  for (size_t at = 0; (at = text.find('|', at)) != std::string::npos; at += 2)
    text.replace(at, 1, "\\|");
  for (size_t at = 0; (at = text.find('\n', at)) != std::string::npos;) text.replace(at, 1, "<br>");
  return text;
}

std::string catalogue_markdown(const std::vector<std::string>& commands) {
  std::ostringstream md;
  md << "# Bad inputs: what the user did, what facegraph says\n\n"
     << "Generated from the table in `tests/reliability/bad_inputs_test.cpp`, which runs every "
        "case "
        "and checks the exact message and exit code shown here; "
        "`FACEGRAPH_WRITE_CATALOGUE=$PWD/docs/bad-inputs.md ctest -R BadInputs` rewrites this file "
        "and the test fails when it is stale.\n\n"
        "Every failing run writes into the `--out` folder of an earlier good run: afterwards every "
        "file there is byte-identical and no temporary file is left. `<ws>` is the test's "
        "workspace (a 6-frame `facegraph sample` case in `<ws>/out/sample`, "
        "`samples/base_retarget.json` copied to `<ws>/samples/base.json`, its outputs in "
        "`<ws>/good`; its runs pass `--allow-path <ws>`, as the preset reads `../out/sample`, "
        "while the hostile-preset cases run without it), `<tmp>` the folder of the cases' own "
        "files. Exit codes: 0 done, 1 "
        "evaluation failed, 2 bad command line, graph file or input. Rows with exit \"reader\" "
        "call the reader directly (it throws `fg::InputError` with this text): no command reads "
        "those files yet.\n\n"
        "| case | what the user did | command | exit | message |\n|---|---|---|---|---|\n";
  for (size_t i = 0; i < catalogue().size(); ++i) {
    const BadInput& c = catalogue()[i];
    const bool api = commands[i].find("facegraph") == std::string::npos;
    md << "| " << c.id << " | " << markdown_cell(c.did) << " | `" << markdown_cell(commands[i])
       << "` | " << (api ? "reader" : std::to_string(c.exit_code)) << " | `"
       << markdown_cell(c.message) << "` |\n";
  }
  return md.str();
}

// One program for the whole catalogue: the workspace (a sample and a good run) is made once.
TEST(BadInputs, EveryCaseGivesItsMessageAndDamagesNoEarlierOutput) {
  std::vector<std::string> commands;
  std::set<std::string> ids;
  for (const BadInput& c : catalogue()) {
    SCOPED_TRACE(c.id);
    EXPECT_TRUE(ids.insert(c.id).second) << "duplicate case name";
    const std::map<std::string, std::string> before = testing::snapshot(workspace().good());
    ASSERT_FALSE(before.empty());
    const fs::path dir = workspace().root / "cases" / c.id;
    fs::create_directories(dir);
    const Invocation how = c.make(dir);
    commands.push_back(shown(how));
    const Outcome o = run(how, dir);
    if (!how.api) {
      EXPECT_EQ(o.exit_code, c.exit_code) << o.message;
    }
    EXPECT_EQ(o.message, c.message);
    const std::map<std::string, std::string> after = testing::snapshot(workspace().good());
    for (const auto& [name, bytes] : after) {
      EXPECT_FALSE(testing::is_temporary_name(name)) << name << " was left behind";
      EXPECT_TRUE(before.count(name) && before.at(name) == bytes) << name << " was damaged";
    }
    EXPECT_EQ(after.size(), before.size());
  }
  EXPECT_GE(catalogue().size(), 90u);

  const std::string text = catalogue_markdown(commands);
  if (const char* out = std::getenv("FACEGRAPH_WRITE_CATALOGUE"); out && *out)
    write_file_atomically(out, text);
  EXPECT_TRUE(read_text(fs::path(FACEGRAPH_SOURCE_DIR) / "docs" / "bad-inputs.md") == text)
      << "docs/bad-inputs.md is stale: FACEGRAPH_WRITE_CATALOGUE=" << FACEGRAPH_SOURCE_DIR
      << "/docs/bad-inputs.md ctest -R BadInputs";
}

const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new WorkspaceCleanup);

}  // namespace
}  // namespace fg
