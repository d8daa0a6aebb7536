#include "core/io/retarget_case.hpp"

#include <nlohmann/json.hpp>
#include <set>

#include "core/error.hpp"
#include "core/io/animation.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/case_json.hpp"
#include "core/io/gltf.hpp"
#include "core/io/mocap.hpp"
#include "core/io/obj.hpp"
#include "core/io/rig.hpp"

namespace fg {
namespace {

namespace fs = std::filesystem;

Animation read_case_source(const fs::path& path, std::optional<double> fps) {
  const std::string name = path.filename().string();
  if (name == "frames") return read_obj_sequence(path, fps.value_or(30.0));
  if (name.starts_with("animation.")) return read_gltf_animation(path, fps);
  if (name == "markers.csv") return read_marker_csv(path, fps);
  return read_marker_trc(path);
}

// The mocap columns named by markers.json must exist in the source animation.
void check_source_markers(const MarkerSet& markers, const Animation& source,
                          const fs::path& markers_path) {
  for (size_t i = 0; i < markers.markers.size(); ++i) {
    const Marker& m = markers.markers[i];
    const std::string where =
        markers_path.string() + ": marker " + std::to_string(i) + " '" + m.name + "'";
    if (source.kind == Animation::Kind::MarkersOnly) {
      if (m.source_marker.empty())
        throw InputError(where + " needs a \"source_marker\" (the source is marker mocap)");
      if (source.find_marker(m.source_marker) < 0)
        throw InputError(where + ": source_marker '" + m.source_marker +
                         "' is not a marker of the source animation");
    } else if (m.source_vertex < 0) {
      throw InputError(where + " needs a \"source_vertex\" (the source is a mesh animation)");
    }
  }
}

// Rewriting a case over an older one must not leave the older one's extra frames, shapes or
// source form behind (read_case would pick them up): *.obj files of `folder` that are not in
// `keep` are removed.
void remove_stale_objs(const fs::path& folder, const std::set<std::string>& keep) {
  if (!fs::is_directory(folder)) return;
  std::vector<fs::path> stale;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder))
    if (entry.is_regular_file() && entry.path().extension() == ".obj" &&
        !keep.contains(entry.path().filename().string()))
      stale.push_back(entry.path());
  for (const fs::path& p : stale) fs::remove(p);
}

std::set<std::string> frame_files(const Animation& animation) {
  std::set<std::string> names;
  for (int frame : animation.frame_numbers) names.insert(sequence_file_name("frame_", frame));
  return names;
}

}  // namespace

// case.json (optional, written by write_case): {"fps": 30}. The OBJ sequences carry no rate.
std::optional<double> read_case_fps(const fs::path& dir) {
  const fs::path path = dir / "case.json";
  if (!fs::exists(path)) return std::nullopt;
  nlohmann::json root;
  try {
    root = nlohmann::json::parse(read_file(path));
  } catch (const nlohmann::json::exception& e) {  // syntax, or a number too large for a double
    throw InputError(path.string() + ": malformed JSON (" + e.what() + ")");
  }
  if (!root.is_object() || !root.contains("fps") || !root["fps"].is_number() ||
      !(root["fps"].get<double>() > 0.0))
    throw InputError(path.string() + ": \"fps\" must be a positive number");
  return root["fps"].get<double>();
}

// Exactly one of the source animation forms must be present: two would leave it to chance
// which one a retarget uses.
fs::path case_source_animation(const fs::path& dir) {
  const fs::path source = dir / "source";
  std::vector<std::string> present;
  for (const char* name :
       {"frames", "animation.glb", "animation.gltf", "markers.csv", "markers.trc"})
    if (fs::exists(source / name)) present.emplace_back(name);
  if (present.empty()) {
    throw InputError(source.string() +
                     ": no source animation (frames/, animation.glb, markers.csv or markers.trc)");
  }
  if (present.size() > 1) {
    throw InputError(source.string() + ": more than one source animation (" + present[0] + " and " +
                     present[1] + "); keep one");
  }
  return source / present[0];
}

RetargetCase read_case(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir.string() + ": no such case folder");
  const std::optional<double> fps = read_case_fps(dir);
  RetargetCase c;
  const fs::path source_neutral = dir / "source" / "neutral.obj";
  if (fs::exists(source_neutral)) c.source_neutral = read_obj(source_neutral);
  c.source = read_case_source(case_source_animation(dir), fps);
  if (c.source.kind == Animation::Kind::FullMesh) {
    if (!c.source_neutral)
      throw InputError(source_neutral.string() + ": no such file (needed by a mesh animation)");
    if (c.source.points_per_frame() != c.source_neutral->num_vertices()) {
      throw InputError((dir / "source").string() + ": the animation frames have " +
                       std::to_string(c.source.points_per_frame()) + " vertices but " +
                       source_neutral.string() + " has " +
                       std::to_string(c.source_neutral->num_vertices()));
    }
  }

  c.target = read_rig_obj_folder(dir / "target" / "neutral.obj", dir / "target" / "shapes");
  read_rig_description_beside(dir / "target", c.target);
  const fs::path regions = dir / "regions.json";
  if (fs::exists(regions)) {
    c.target.regions = read_regions_json(regions);
    if (c.target.regions.vertex_region.size() != static_cast<size_t>(c.target.num_vertices())) {
      throw InputError(regions.string() + ": " +
                       std::to_string(c.target.regions.vertex_region.size()) +
                       " region labels but the target has " +
                       std::to_string(c.target.num_vertices()) + " vertices");
    }
  }

  const fs::path markers = dir / "markers.json";
  c.markers = read_markers_json(markers);
  c.markers.validate(markers.string(), c.source_neutral ? c.source_neutral->num_vertices() : -1,
                     c.target.num_vertices());
  check_source_markers(c.markers, c.source, markers);

  const fs::path truth = dir / "truth";
  if (fs::is_directory(truth)) {
    c.truth = read_obj_sequence(truth, fps.value_or(c.source.fps));
    if (c.truth->points_per_frame() != c.target.num_vertices()) {
      throw InputError(truth.string() + ": the frames have " +
                       std::to_string(c.truth->points_per_frame()) +
                       " vertices but the target has " + std::to_string(c.target.num_vertices()));
    }
  }
  return c;
}

void write_case(const fs::path& dir, const RetargetCase& c) {
  c.target.validate((dir / "target").string());
  c.markers.validate((dir / "markers.json").string(),
                     c.source_neutral ? c.source_neutral->num_vertices() : -1,
                     c.target.num_vertices());
  check_source_markers(c.markers, c.source, dir / "markers.json");

  if (c.source_neutral) write_obj(dir / "source" / "neutral.obj", *c.source_neutral);
  if (c.source.kind == Animation::Kind::FullMesh) {
    if (!c.source_neutral) {
      throw InputError((dir / "source").string() +
                       ": a mesh animation needs the source neutral (its faces)");
    }
    write_obj_sequence(dir / "source" / "frames", *c.source_neutral, c.source);
  } else {
    write_marker_csv(dir / "source" / "markers.csv", c.source);
  }
  write_rig_obj_folder(dir / "target", c.target);
  if (!c.target.regions.empty()) write_regions_json(dir / "regions.json", c.target.regions);
  write_markers_json(dir / "markers.json", c.markers);
  if (c.truth) write_obj_sequence(dir / "truth", c.target.neutral, *c.truth);
  nlohmann::json meta;
  meta["fps"] = c.source.fps;
  write_file_atomically(dir / "case.json", meta.dump(2) + "\n");

  const fs::path source = dir / "source";
  if (c.source.kind == Animation::Kind::FullMesh) {
    remove_stale_objs(source / "frames", frame_files(c.source));
    for (const char* other : {"animation.glb", "animation.gltf", "markers.csv", "markers.trc"})
      fs::remove(source / other);
  } else {
    fs::remove_all(source / "frames");
    for (const char* other : {"animation.glb", "animation.gltf", "markers.trc"})
      fs::remove(source / other);
  }
  if (!c.source_neutral) fs::remove(source / "neutral.obj");
  std::set<std::string> shapes;
  for (const std::string& name : c.target.shape_names) shapes.insert(name + ".obj");
  remove_stale_objs(dir / "target" / "shapes", shapes);
  if (c.target.regions.empty()) fs::remove(dir / "regions.json");
  if (c.truth) {
    remove_stale_objs(dir / "truth", frame_files(*c.truth));
  } else if (fs::is_directory(dir / "truth")) {
    remove_stale_objs(dir / "truth", {});
    if (fs::is_empty(dir / "truth")) fs::remove(dir / "truth");
  }
}

}  // namespace fg
