#include "core/io/retarget_report.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "core/io/atomic_file.hpp"
#include "core/io/gltf.hpp"
#include "core/io/rig.hpp"
#include "core/io/weights.hpp"
#include "core/retarget_options.hpp"

namespace fg {
namespace {

using nlohmann::json;

json stats_json(const ErrorStats& s) {
  return {{"rms", s.rms}, {"max", s.max}};
}

json summary_json(const ErrorSummary& s) {
  return {{"mean", s.mean}, {"worst", s.worst}, {"worst_frame", s.worst_frame_number}};
}

// Every option of the table by its name (the node parameter's), and whether a separate neutral
// capture was given.
json options_json(const RetargetOptions& o) {
  json j = json::object();
  for (const RetargetOption& d : retarget_option_table())
    std::visit([&](const auto& value) { j[std::string(d.name)] = value; }, d.get(o));
  j["separate_neutral_capture"] = o.neutral_markers.has_value();
  return j;
}

std::string format_row(const char* label, const ErrorSummary& markers, const ErrorSummary& held_out,
                       const ErrorSummary* surface) {
  char buf[256];
  int n = std::snprintf(buf, sizeof buf, "%-13s %12.6g %12.6g @f%-5d %13.6g", label, markers.mean,
                        markers.worst, markers.worst_frame_number, held_out.mean);
  if (surface && n > 0 && n < static_cast<int>(sizeof buf)) {
    std::snprintf(buf + n, sizeof buf - static_cast<size_t>(n), " %12.6g %12.6g @f%d",
                  surface->mean, surface->worst, surface->worst_frame_number);
  }
  std::string row = buf;
  row += "\n";
  return row;
}

}  // namespace

std::string retarget_report_json(const RetargetResult& r, const RetargetOptions& o,
                                 const RetargetCosts* costs) {
  json j;
  j["format_version"] = 1;
  j["options"] = options_json(o);

  std::vector<int> problematic;
  for (const FrameReport& fr : r.frames)
    if (!fr.problematic_regions.empty()) problematic.push_back(fr.frame_number);
  json summary = {{"frames", r.frames.size()},
                  {"shapes_base", r.base_weights.num_shapes()},
                  {"shapes_added", r.added.size()},
                  {"problematic_frames", problematic},
                  {"marker_rms_base", summary_json(summarize(r, ErrorKind::MarkerBase))},
                  {"marker_rms_final", summary_json(summarize(r, ErrorKind::MarkerFinal))}};
  summary["held_out_marker_rms_base"] = summary_json(summarize(r, ErrorKind::HeldOutBase));
  summary["held_out_marker_rms_final"] = summary_json(summarize(r, ErrorKind::HeldOutFinal));
  if (r.has_truth) {
    summary["surface_rms_base"] = summary_json(summarize(r, ErrorKind::SurfaceBase));
    summary["surface_rms_final"] = summary_json(summarize(r, ErrorKind::SurfaceFinal));
  }
  j["summary"] = summary;
  if (r.choice) {
    json candidates = json::array();
    for (const auto& [name, held_out] : r.choice->held_out)
      candidates.push_back({{"name", name}, {"held_out_marker_rms_final", held_out}});
    j["choice"] = {{"candidates", candidates}, {"chosen", r.choice->chosen_name()}};
  }

  json regions = json::array();
  for (const RegionExpressionSpace& s : r.spaces) {
    json flagged = json::array();
    for (const ProblematicFrame& p : s.problematic) {
      json reasons = json::array();
      for (const AxisExcursion& e : p.reasons)
        reasons.push_back(
            {{"axis", e.axis}, {"above", e.above}, {"value", e.value}, {"limit", e.limit}});
      flagged.push_back(
          {{"frame", r.frames[static_cast<size_t>(p.frame)].frame_number}, {"reasons", reasons}});
    }
    regions.push_back({{"name", s.region},
                       {"markers", s.markers.size()},
                       {"axes", s.num_axes()},
                       {"variance_fraction_kept", s.variance_fraction_kept},
                       {"problematic", flagged}});
  }
  j["regions"] = regions;

  json added = json::array();
  for (const AddedShape& a : r.added) {
    if (!a.mirror_of.empty()) {
      added.push_back({{"name", a.name}, {"region", a.region}, {"mirror_of", a.mirror_of}});
      continue;
    }
    added.push_back({{"name", a.name},
                     {"region", a.region},
                     {"frame", a.frame_number},
                     {"residual_rms", a.residual_rms}});
  }
  j["added_shapes"] = added;

  json frames = json::array();
  for (const FrameReport& fr : r.frames) {
    json f = {{"frame", fr.frame_number},
              {"marker_base", stats_json(fr.marker_base)},
              {"marker_final", stats_json(fr.marker_final)},
              {"problematic_regions", fr.problematic_regions}};
    f["held_out_marker_rms_base"] = fr.held_out_base;
    f["held_out_marker_rms_final"] = fr.held_out_final;
    json by_region = json::object();
    for (const auto& [region, rms] : fr.held_out_final_regions) by_region[region] = rms;
    f["held_out_marker_rms_final_regions"] = by_region;
    if (fr.surface_base) f["surface_base"] = stats_json(*fr.surface_base);
    if (fr.surface_final) f["surface_final"] = stats_json(*fr.surface_final);
    frames.push_back(f);
  }
  j["frames"] = frames;

  json timings = json::object();
  for (const auto& [stage, ms] : costs ? costs->timings_ms : r.timings_ms) timings[stage] = ms;
  j["timings_ms"] = timings;
  if (costs) {
    json bytes = json::object();
    for (const auto& [stage, size] : costs->output_bytes) bytes[stage] = size;
    j["output_bytes"] = bytes;
  }
  return j.dump(2) + "\n";
}

void write_retarget_outputs(const std::filesystem::path& out, const RetargetResult& r,
                            const RetargetOptions& o, double fps) {
  write_rig_obj_folder(out / "rig", r.target);
  GltfWriteOptions go;
  go.fps = fps;
  write_gltf(out / "rig.glb", r.target, &r.weights, go);
  write_weights_csv(out / "weights.csv", r.weights);
  write_weights_csv(out / "weights_base.csv", r.base_weights);
  write_file_atomically(out / "report.json", retarget_report_json(r, o));
}

std::string retarget_summary_table(const RetargetResult& r) {
  std::string out;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-13s %12s %12s %7s %13s", "", "marker mean", "marker worst", "",
                "held-out mean");
  out += buf;
  if (r.has_truth) {
    std::snprintf(buf, sizeof buf, " %12s %12s  (surface vs truth)", "surface mean",
                  "surface worst");
    out += buf;
  }
  out += "\n";
  const ErrorSummary sb = r.has_truth ? summarize(r, ErrorKind::SurfaceBase) : ErrorSummary{};
  const ErrorSummary sf = r.has_truth ? summarize(r, ErrorKind::SurfaceFinal) : ErrorSummary{};
  out += format_row("base", summarize(r, ErrorKind::MarkerBase),
                    summarize(r, ErrorKind::HeldOutBase), r.has_truth ? &sb : nullptr);
  out += format_row("supplemental", summarize(r, ErrorKind::MarkerFinal),
                    summarize(r, ErrorKind::HeldOutFinal), r.has_truth ? &sf : nullptr);
  int problematic = 0;
  for (const FrameReport& fr : r.frames) problematic += fr.problematic_regions.empty() ? 0 : 1;
  std::snprintf(buf, sizeof buf, "%d of %zu frames problematic; %zu shapes added", problematic,
                r.frames.size(), r.added.size());
  out += buf;
  for (size_t i = 0; i < r.added.size() && i < 8; ++i) {
    out += i ? ", " : ": ";
    out += r.added[i].name;
    if (!r.added[i].mirror_of.empty()) out += " (mirror of " + r.added[i].mirror_of + ")";
  }
  if (r.added.size() > 8) out += ", ...";
  out += "\n";
  if (r.choice) {  // the kept one first, then what it was chosen over
    out += "kept " + r.choice->chosen_name() + " (held-out mean";
    for (size_t i = 0; i < r.choice->held_out.size(); ++i) {
      std::snprintf(buf, sizeof buf, "%s %.6g %s", i ? "," : "", r.choice->held_out[i].second,
                    r.choice->held_out[i].first.c_str());
      out += buf;
    }
    out += ")\n";
  }
  return out;
}

}  // namespace fg
