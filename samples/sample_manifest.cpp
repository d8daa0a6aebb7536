#include "samples/sample_manifest.hpp"

#include <nlohmann/json.hpp>

#include "samples/face_animation.hpp"

namespace fg::samples {

namespace {

nlohmann::json proportions_json(const FaceProportions& p) {
  nlohmann::json out = nlohmann::json::object();
  for (const ProportionField& field : proportion_fields()) out[field.name] = p.*field.member;
  return out;
}

}  // namespace

std::string sample_manifest_json(const SampleCase& s) {
  using nlohmann::json;
  json j;
  j["format_version"] = 1;
  j["generator"] = "facegraph sample";
  j["seed"] = s.options.seed;
  j["frames"] = s.options.frames;
  j["fps"] = s.options.fps;
  j["jitter"] = s.options.jitter;
  j["grid"] = {{"columns", s.layout.columns},
               {"rows", s.layout.rows},
               {"vertices", s.grid.topology.num_vertices()},
               {"faces", s.grid.topology.num_faces()}};
  j["source"] = {{"proportions", proportions_json(s.source_proportions)},
                 {"shapes", s.source_rig.shape_names}};
  j["target"] = {{"proportions", proportions_json(s.target_proportions)},
                 {"shapes", s.target_rig.shape_names}};
  json missing = json::array();
  for (const std::string& name : s.missing_shapes) {
    const int k = s.source_weights.find_shape(name);
    json peaks = json::array(), used = json::array();
    for (const WeightPeak& p : weight_peaks(s.source_weights, k, kMissingPeakWeight))
      peaks.push_back({{"frame", p.frame}, {"weight", p.weight}});
    for (int f = 0; f < s.source_weights.num_frames(); ++f)
      if (s.source_weights.W(f, k) > 0.0) used.push_back(s.source_weights.frame_numbers[size_t(f)]);
    missing.push_back({{"name", name}, {"peaks", peaks}, {"frames_used", used}});
  }
  j["missing_shapes"] = missing;
  json rows = json::array();
  for (int f = 0; f < s.source_weights.num_frames(); ++f) {
    json row = json::array();
    for (int k = 0; k < s.source_weights.num_shapes(); ++k) row.push_back(s.source_weights.W(f, k));
    rows.push_back(row);
  }
  j["source_weights"] = {{"shapes", s.source_weights.shape_names},
                         {"frames", s.source_weights.frame_numbers},
                         {"weights", rows}};
  j["markers"] = {{"upper", static_cast<int>(s.markers.indices_in_region("upper").size())},
                  {"lower", static_cast<int>(s.markers.indices_in_region("lower").size())}};
  return j.dump(2) + "\n";
}

}  // namespace fg::samples
