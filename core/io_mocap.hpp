// Marker motion capture: MarkersOnly animations from CSV or TRC files.
//   CSV  header "time,NAME_x,NAME_y,NAME_z,..." (an optional "frame" column gives the frame
//        numbers; without it they are 1 + round((t − t0) · fps))
//   TRC  the standard PathFileType 4 (X/Y/Z) tab-separated layout: a 3-line header block
//        (DataRate ... Units ...), the Frame# / Time / marker-name row, the X1 Y1 Z1 row, data.
#pragma once

#include <filesystem>
#include <optional>

#include "core/animation.hpp"

namespace fg {

// fps: `fps` if given, else from the frame and time columns, else from the median time spacing.
// Throws InputError naming the file and line on a missing time column, a marker without all of
// _x/_y/_z, a row with the wrong field count, a non-numeric value or a gap (empty field), or times
// that do not increase.
Animation read_marker_csv(const std::filesystem::path& path, std::optional<double> fps = {});

// fps from the header's DataRate. Same errors as read_marker_csv (a gap names the marker).
Animation read_marker_trc(const std::filesystem::path& path);

// By extension: .csv or .trc.
Animation read_mocap(const std::filesystem::path& path);

// Writes "frame,time,NAME_x,NAME_y,NAME_z,..." (time = frame / fps), exactly, atomically.
void write_marker_csv(const std::filesystem::path& path, const Animation& markers);

}  // namespace fg
