#include "core/io_mocap.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/io_csv.hpp"
#include "core/io_text.hpp"

namespace fg {
namespace {

namespace fs = std::filesystem;

// Times written as frame / fps read back a hair off an integer rate: snap to it.
double snap_rate(double fps) {
  return std::abs(fps - std::round(fps)) < 1e-6 * fps ? std::round(fps) : fps;
}

// fps from the median spacing of increasing times; throws naming the line of a non-increasing one.
double fps_from_times(const std::vector<double>& times, const std::vector<int>& lines,
                      const fs::path& path) {
  std::vector<double> steps;
  for (size_t i = 1; i < times.size(); ++i) {
    if (!(times[i] > times[i - 1])) {
      throw InputError(file_line(path, lines[i]) + ": time " + std::to_string(times[i]) +
                       " does not follow " + std::to_string(times[i - 1]));
    }
    steps.push_back(times[i] - times[i - 1]);
  }
  if (steps.empty()) return 30.0;  // a single frame has no rate: the project default
  // The lower median: a few dropped frames do not move it.
  const size_t median = (steps.size() - 1) / 2;
  std::nth_element(steps.begin(), steps.begin() + static_cast<long>(median), steps.end());
  return snap_rate(1.0 / steps[median]);
}

std::vector<int> frames_from_times(const std::vector<double>& times, double fps) {
  std::vector<int> frames;
  for (double t : times) frames.push_back(1 + static_cast<int>(std::lround((t - times[0]) * fps)));
  return frames;
}

}  // namespace

Animation read_marker_csv(const fs::path& path, std::optional<double> fps) {
  const CsvTable table = read_numeric_csv(path);
  const int time_column = table.find_column("time");
  if (time_column < 0) throw InputError(file_line(path, 1) + ": no 'time' column");
  const int frame_column = table.find_column("frame");

  Animation animation;
  animation.kind = Animation::Kind::MarkersOnly;
  std::vector<std::array<int, 3>> xyz_columns;
  for (size_t c = 0; c < table.columns.size(); ++c) {
    const std::string& column = table.columns[c];
    if (static_cast<int>(c) == time_column || static_cast<int>(c) == frame_column) continue;
    if (column.size() < 3 || column.compare(column.size() - 2, 2, "_x") != 0) {
      if (column.size() >= 3 && (column.ends_with("_y") || column.ends_with("_z"))) continue;
      throw InputError(file_line(path, 1) + ": column '" + column +
                       "' is neither time, frame nor NAME_x/_y/_z");
    }
    const std::string name = column.substr(0, column.size() - 2);
    const int y = table.find_column(name + "_y");
    const int z = table.find_column(name + "_z");
    if (y < 0 || z < 0)
      throw InputError(file_line(path, 1) + ": marker '" + name + "' lacks its _y or _z column");
    animation.marker_names.push_back(name);
    xyz_columns.push_back({static_cast<int>(c), y, z});
  }
  // Every _y/_z column must belong to an _x column.
  for (const std::string& column : table.columns) {
    if (column.ends_with("_y") || column.ends_with("_z")) {
      const std::string name = column.substr(0, column.size() - 2);
      if (std::find(animation.marker_names.begin(), animation.marker_names.end(), name) ==
          animation.marker_names.end())
        throw InputError(file_line(path, 1) + ": column '" + column + "' has no '" + name + "_x'");
    }
  }
  if (animation.marker_names.empty()) throw InputError(path.string() + ": no marker columns");

  std::vector<double> times(static_cast<size_t>(table.values.rows()));
  for (Eigen::Index r = 0; r < table.values.rows(); ++r)
    times[static_cast<size_t>(r)] = table.values(r, time_column);
  animation.fps = fps ? *fps : fps_from_times(times, table.lines, path);
  if (frame_column >= 0) {
    animation.frame_numbers = table.integer_column(frame_column, path);
    // With frame numbers the rate is exact even across dropped frames.
    const double frames = animation.frame_numbers.back() - animation.frame_numbers.front();
    if (!fps && frames > 0) animation.fps = snap_rate(frames / (times.back() - times.front()));
  } else {
    animation.frame_numbers = frames_from_times(times, animation.fps);
  }
  if (!(animation.fps > 0.0)) throw InputError(path.string() + ": fps must be positive");
  const auto markers = static_cast<Eigen::Index>(xyz_columns.size());
  for (Eigen::Index r = 0; r < table.values.rows(); ++r) {
    Positions P(markers, 3);
    for (Eigen::Index m = 0; m < markers; ++m)
      for (int a = 0; a < 3; ++a) P(m, a) = table.values(r, xyz_columns[static_cast<size_t>(m)][a]);
    animation.frames.push_back(std::move(P));
  }
  animation.validate(path.string());
  return animation;
}

Animation read_marker_trc(const fs::path& path) {
  const std::string text = read_file(path);
  const std::vector<std::string_view> lines = split_lines(text);
  const auto where = [&](size_t l) { return file_line(path, static_cast<int>(l) + 1); };
  if (lines.size() < 5 || !lines[0].starts_with("PathFileType"))
    throw InputError(where(0) + ": not a TRC file (expected a 'PathFileType' header)");

  // Line 2 names the fields of line 3 (DataRate CameraRate NumFrames NumMarkers Units ...).
  const std::vector<std::string_view> keys = split_fields(lines[1], '\t');
  const std::vector<std::string_view> values = split_fields(lines[2], '\t');
  double fps = 0.0;
  int declared_markers = -1;
  for (size_t i = 0; i < keys.size() && i < values.size(); ++i) {
    if (keys[i] == "DataRate" && !parse_double(values[i], fps))
      throw InputError(where(2) + ": cannot read DataRate '" + std::string(values[i]) + "'");
    if (keys[i] == "NumMarkers" && !parse_int(values[i], declared_markers))
      throw InputError(where(2) + ": cannot read NumMarkers '" + std::string(values[i]) + "'");
  }
  if (!(fps > 0.0) || !std::isfinite(fps))
    throw InputError(where(2) + ": DataRate must be a positive number");

  // Line 4: "Frame#  Time  NAME1  <tab> <tab> NAME2 ..." (each name spans 3 columns).
  const std::vector<std::string_view> header = split_fields(lines[3], '\t');
  if (header.size() < 3 || header[0] != "Frame#" || header[1] != "Time")
    throw InputError(where(3) + ": expected 'Frame#<TAB>Time<TAB>marker names'");
  Animation animation;
  animation.kind = Animation::Kind::MarkersOnly;
  animation.fps = fps;
  for (size_t i = 2; i < header.size(); ++i)
    if (!header[i].empty()) animation.marker_names.emplace_back(header[i]);
  if (animation.marker_names.empty()) throw InputError(where(3) + ": no marker names");
  if (declared_markers >= 0 &&
      declared_markers != static_cast<int>(animation.marker_names.size())) {
    throw InputError(where(3) + ": " + std::to_string(animation.marker_names.size()) +
                     " marker names but NumMarkers is " + std::to_string(declared_markers));
  }
  const size_t markers = animation.marker_names.size();

  // Line 5 is the X1 Y1 Z1 row; data follows (often after a blank line).
  for (size_t l = 5; l < lines.size(); ++l) {
    if (is_blank(lines[l])) continue;
    const std::vector<std::string_view> fields = split_fields(lines[l], '\t');
    if (fields.size() < 2 + 3 * markers) {
      // A trailing gap can shorten a row: name the first missing marker.
      const size_t marker = fields.size() < 2 ? 0 : (fields.size() - 2) / 3;
      throw InputError(where(l) + ": " + std::to_string(fields.size()) + " fields where " +
                       std::to_string(2 + 3 * markers) + " are expected (marker '" +
                       animation.marker_names[std::min(marker, markers - 1)] + "' is missing)");
    }
    int frame = 0;
    if (!parse_int(fields[0], frame))
      throw InputError(where(l) + ": cannot read frame number '" + std::string(fields[0]) + "'");
    Positions P(static_cast<Eigen::Index>(markers), 3);
    for (size_t m = 0; m < markers; ++m) {
      for (int a = 0; a < 3; ++a) {
        const std::string_view field = fields[2 + 3 * m + static_cast<size_t>(a)];
        double value = 0.0;
        if (field.empty()) {
          throw InputError(where(l) + ": marker '" + animation.marker_names[m] +
                           "' has a gap (empty field) in frame " + std::to_string(frame));
        }
        if (!parse_double(field, value) || !std::isfinite(value)) {
          throw InputError(where(l) + ": marker '" + animation.marker_names[m] +
                           "': cannot read '" + std::string(field) + "' as a finite number");
        }
        P(static_cast<Eigen::Index>(m), a) = value;
      }
    }
    animation.frame_numbers.push_back(frame);
    animation.frames.push_back(std::move(P));
  }
  animation.validate(path.string());
  return animation;
}

Animation read_mocap(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".csv") return read_marker_csv(path);
  if (ext == ".trc") return read_marker_trc(path);
  throw InputError(path.string() + ": unknown mocap format (expected .csv or .trc)");
}

void write_marker_csv(const fs::path& path, const Animation& markers) {
  if (markers.kind != Animation::Kind::MarkersOnly)
    throw InputError(path.string() + ": only marker animations are written as marker CSV");
  markers.validate(path.string());
  std::string out = "frame,time";
  for (const std::string& name : markers.marker_names) {
    if (name.find_first_of(",\"\n\r") != std::string::npos)
      throw InputError(path.string() + ": marker name '" + name + "' cannot be a CSV column");
    out += "," + name + "_x," + name + "_y," + name + "_z";
  }
  out += '\n';
  for (size_t f = 0; f < markers.frames.size(); ++f) {
    out += std::to_string(markers.frame_numbers[f]);
    out += ',';
    append_double(out, markers.frame_numbers[f] / markers.fps);
    const Positions& P = markers.frames[f];
    for (Eigen::Index m = 0; m < P.rows(); ++m) {
      for (int a = 0; a < 3; ++a) {
        out += ',';
        append_double(out, P(m, a));
      }
    }
    out += '\n';
  }
  write_file_atomically(path, out);
}

}  // namespace fg
