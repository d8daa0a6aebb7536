#include "core/io/mocap.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/csv.hpp"
#include "core/io/text.hpp"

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

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

// Two markers of one name would make the first column win silently; names that differ only in
// case are one marker to a person reading the solve (and to some exporters).
void check_unique_marker_names(const std::vector<std::string>& names, const std::string& where) {
  std::map<std::string, std::string> seen;  // lower case -> as written
  for (const std::string& name : names) {
    const auto [it, added] = seen.emplace(lower(name), name);
    if (added) continue;
    if (it->second == name) throw InputError(where + ": marker '" + name + "' appears twice");
    throw InputError(where + ": markers '" + it->second + "' and '" + name +
                     "' differ only in case; rename one");
  }
}

// Fills the NaN rows (a marker missing in a frame: occluded) of a marker animation: a run of at
// most max_gap frames between two recorded frames is interpolated linearly in frame number; one
// at the start or end is held at the nearest recorded position. A longer run is filled the same
// way, so every position stays finite, but recorded as "dropped": the solves leave the marker out
// of those frames (core/retarget_stages.hpp, SourceMarkers::dropped). A marker never recorded is
// an error naming it. Every fill is recorded.
void fill_marker_gaps(Animation& a, int max_gap, const fs::path& path) {
  const auto F = static_cast<size_t>(a.num_frames());
  const auto missing = [&](size_t f, Eigen::Index m) { return !a.frames[f].row(m).allFinite(); };
  for (Eigen::Index m = 0; m < a.points_per_frame(); ++m) {
    const std::string& name = a.marker_names[static_cast<size_t>(m)];
    for (size_t f = 0; f < F;) {
      if (!missing(f, m)) {
        ++f;
        continue;
      }
      size_t end = f;  // one past the gap
      while (end < F && missing(end, m)) ++end;
      const int first = a.frame_numbers[f], last = a.frame_numbers[end - 1];
      const int length = last - first + 1;
      if (f == 0 && end == F)
        throw InputError(path.string() + ": marker '" + name + "' has no recorded frame");
      std::string method = length > max_gap ? "dropped" : "linear";
      if (f == 0 || end == F) {
        if (method != "dropped") method = "hold";
        const Eigen::RowVector3d held = a.frames[f == 0 ? end : f - 1].row(m);
        for (size_t g = f; g < end; ++g) a.frames[g].row(m) = held;
      } else {
        const Eigen::RowVector3d before = a.frames[f - 1].row(m), after = a.frames[end].row(m);
        const double t0 = a.frame_numbers[f - 1], t1 = a.frame_numbers[end];
        for (size_t g = f; g < end; ++g) {
          const double t = (a.frame_numbers[g] - t0) / (t1 - t0);
          a.frames[g].row(m) = (1.0 - t) * before + t * after;
        }
      }
      a.gap_fills.push_back({name, first, last, method});
      f = end;
    }
  }
}

}  // namespace

Animation read_marker_csv(const fs::path& path, std::optional<double> fps, int max_gap) {
  const CsvTable table = read_numeric_csv(path, /*empty_as_nan=*/true);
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

  check_unique_marker_names(animation.marker_names, file_line(path, 1));
  for (const int c : {time_column, frame_column})
    for (Eigen::Index r = 0; c >= 0 && r < table.values.rows(); ++r)
      if (std::isnan(table.values(r, c)))
        throw InputError(file_line(path, table.lines[static_cast<size_t>(r)]) + ": column '" +
                         table.columns[static_cast<size_t>(c)] + "' is empty");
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
    // Any empty coordinate makes the whole marker missing in that frame (a gap).
    for (Eigen::Index m = 0; m < markers; ++m)
      if (!P.row(m).allFinite()) P.row(m).setConstant(std::numeric_limits<double>::quiet_NaN());
    animation.frames.push_back(std::move(P));
  }
  fill_marker_gaps(animation, max_gap, path);
  animation.validate(path.string());
  return animation;
}

Animation read_marker_trc(const fs::path& path, int max_gap) {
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
  check_unique_marker_names(animation.marker_names, where(3));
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
    if (fields.size() < 2) {
      throw InputError(where(l) + ": " + std::to_string(fields.size()) + " fields where " +
                       std::to_string(2 + 3 * markers) + " are expected (no frame and time)");
    }
    if (fields.size() > 2 + 3 * markers) {
      throw InputError(where(l) + ": " + std::to_string(fields.size()) + " fields where " +
                       std::to_string(2 + 3 * markers) + " are expected");
    }
    if (fields.size() < 2 + 3 * markers && (fields.size() - 2) % 3 != 0) {
      // Trailing whole markers may be left out (gaps); a marker cut inside is a truncated row.
      const size_t marker = (fields.size() - 2) / 3;
      throw InputError(where(l) + ": " + std::to_string(fields.size()) + " fields where " +
                       std::to_string(2 + 3 * markers) + " are expected (marker '" +
                       animation.marker_names[marker] + "' is missing)");
    }
    int frame = 0;
    if (!parse_int(fields[0], frame))
      throw InputError(where(l) + ": cannot read frame number '" + std::string(fields[0]) + "'");
    Positions P(static_cast<Eigen::Index>(markers), 3);
    for (size_t m = 0; m < markers; ++m) {
      for (int a = 0; a < 3; ++a) {
        // Exporters leave an occluded marker's fields empty, or end the row early at a trailing
        // one: both are a gap, filled below.
        const size_t at = 2 + 3 * m + static_cast<size_t>(a);
        const std::string_view field = at < fields.size() ? fields[at] : std::string_view();
        double value = 0.0;
        if (field.empty()) {
          P.row(static_cast<Eigen::Index>(m)).setConstant(std::numeric_limits<double>::quiet_NaN());
          break;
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
  if (animation.frames.empty()) throw InputError(path.string() + ": no data rows");
  for (size_t f = 1; f < animation.frame_numbers.size(); ++f)
    if (animation.frame_numbers[f] <= animation.frame_numbers[f - 1])
      throw InputError(path.string() + ": frame " + std::to_string(animation.frame_numbers[f]) +
                       " does not follow frame " + std::to_string(animation.frame_numbers[f - 1]));
  fill_marker_gaps(animation, max_gap, path);
  animation.validate(path.string());
  return animation;
}

Animation read_mocap(const fs::path& path, int max_gap) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".csv") return read_marker_csv(path, std::nullopt, max_gap);
  if (ext == ".trc") return read_marker_trc(path, max_gap);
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
