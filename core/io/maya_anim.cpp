#include "core/io/maya_anim.hpp"

#include <cctype>
#include <cmath>
#include <utility>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/text.hpp"

namespace fg {
namespace {

bool is_maya_name(const std::string& name) {
  if (name.empty() || std::isdigit(static_cast<unsigned char>(name[0]))) return false;
  for (const char c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  return true;
}

// Maya's time unit for `fps`, or "" when it has none (then keys are in milliseconds).
std::string time_unit(double fps) {
  // clang-format off
  static const std::pair<double, const char*> named[] = {
      {15, "game"}, {24, "film"}, {25, "pal"}, {30, "ntsc"}, {48, "show"}, {50, "palf"},
      {60, "ntscf"}};
  static const int rates[] = {2, 3, 4, 5, 6, 8, 10, 12, 16, 20, 40, 75, 80, 100, 120, 125, 150,
                              200, 240, 250, 300, 375, 400, 500, 600, 750, 1200, 1500, 2000,
                              3000, 6000};
  // clang-format on
  for (const auto& [rate, unit] : named)
    if (fps == rate) return unit;
  for (const int rate : rates)
    if (fps == rate) return std::to_string(rate) + "fps";
  return "";
}

}  // namespace

void write_maya_anim(const std::filesystem::path& path, const Weights& w,
                     const MayaAnimOptions& options) {
  if (!(options.fps > 0.0) || !std::isfinite(options.fps))
    throw InputError(path.string() + ": fps must be positive");
  check_keyframes(w, path.string());
  if (!is_maya_name(options.node))
    throw InputError(path.string() + ": blendShape node name '" + options.node +
                     "' is not a Maya name (letters, digits, _; not starting with a digit)");
  for (const std::string& name : w.shape_names)
    if (!is_maya_name(name))
      throw InputError(path.string() + ": shape name '" + name +
                       "' is not a Maya attribute name (letters, digits, _; not starting with a "
                       "digit)");
  const std::string unit = time_unit(options.fps);
  const auto key_time = [&](int frame) {
    std::string t;
    append_double(t, unit.empty() ? frame / options.fps * 1000.0 : frame);
    return t;
  };
  std::string out = "animVersion 1.1;\nmayaVersion 2018;\n";
  out += "timeUnit " + (unit.empty() ? std::string("millisec") : unit) + ";\n";
  out += "linearUnit cm;\nangularUnit deg;\n";
  out += "startTime " + key_time(w.frame_numbers.front()) + ";\n";
  out += "endTime " + key_time(w.frame_numbers.back()) + ";\n";
  for (int k = 0; k < w.num_shapes(); ++k) {
    const std::string& name = w.shape_names[static_cast<size_t>(k)];
    out += "anim weight." + name + " " + name + " " + options.node + " 0 0 " + std::to_string(k) +
           ";\n";
    out +=
        "animData {\n  input time;\n  output unitless;\n  weighted 0;\n"
        "  preInfinity constant;\n  postInfinity constant;\n  keys {\n";
    for (int f = 0; f < w.num_frames(); ++f) {
      out += "    " + key_time(w.frame_numbers[static_cast<size_t>(f)]) + " ";
      append_double(out, w.W(f, k));
      out += " linear linear 1 1 0;\n";
    }
    out += "  }\n}\n";
  }
  write_file_atomically(path, out);
}

}  // namespace fg
