#include "core/retarget_case.hpp"

#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/io_animation.hpp"
#include "core/io_case.hpp"
#include "core/io_gltf.hpp"
#include "core/io_mocap.hpp"
#include "core/io_obj.hpp"
#include "core/io_rig.hpp"

namespace fg {
namespace {

namespace fs = std::filesystem;

// case.json (optional, written by write_case): {"fps": 30}. The OBJ sequences carry no rate.
std::optional<double> read_case_fps(const fs::path& dir) {
  const fs::path path = dir / "case.json";
  if (!fs::exists(path)) return std::nullopt;
  nlohmann::json root;
  try {
    root = nlohmann::json::parse(read_file(path));
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path.string() + ": malformed JSON (" + e.what() + ")");
  }
  if (!root.is_object() || !root.contains("fps") || !root["fps"].is_number() ||
      !(root["fps"].get<double>() > 0.0))
    throw InputError(path.string() + ": \"fps\" must be a positive number");
  return root["fps"].get<double>();
}

Animation read_case_source(const fs::path& source, std::optional<double> fps) {
  if (fs::is_directory(source / "frames"))
    return read_obj_sequence(source / "frames", fps.value_or(30.0));
  for (const char* name : {"animation.glb", "animation.gltf"})
    if (fs::exists(source / name)) return read_gltf_animation(source / name, fps);
  if (fs::exists(source / "markers.csv")) return read_marker_csv(source / "markers.csv", fps);
  if (fs::exists(source / "markers.trc")) return read_marker_trc(source / "markers.trc");
  throw InputError(source.string() +
                   ": no source animation (frames/, animation.glb, markers.csv or markers.trc)");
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

}  // namespace

RetargetCase read_case(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir.string() + ": no such case folder");
  const std::optional<double> fps = read_case_fps(dir);
  RetargetCase c;
  const fs::path source_neutral = dir / "source" / "neutral.obj";
  if (fs::exists(source_neutral)) c.source_neutral = read_obj(source_neutral);
  c.source = read_case_source(dir / "source", fps);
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
}

}  // namespace fg
