// Full-mesh animations as OBJ sequences: one OBJ per frame, the frame number in the file name.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/animation.hpp"

namespace fg {

// One file per frame, found either from a printf-style pattern with one integer conversion
// ("frames/frame_%04d.obj", "shot_%d.obj") or from a folder (every *.obj whose name ends in a
// number, e.g. frame_0001.obj). Frames come out ordered by frame number. Throws InputError
// naming the pattern or folder when nothing matches or two files carry the same number, and
// naming the file when it is unreadable or its vertex count differs from the first frame's.
Animation read_obj_sequence(const std::filesystem::path& pattern_or_folder, double fps = 30.0);

// An OBJ sequence opened, not read: its files in frame order, each frame read when asked for
// (from any thread), so that a long sequence (a ground truth the error report reads once) is
// never resident as a whole.
struct ObjSequence {
  std::vector<int> frame_numbers;            // #F, increasing
  std::vector<std::filesystem::path> files;  // #F

  int num_frames() const { return static_cast<int>(files.size()); }
  // Frame index f's positions (#V×3), as read_obj_sequence reads them. Throws InputError naming
  // the file.
  Positions read_frame(int f) const;
};

// The files read_obj_sequence would read (the same errors when none match), none of them read.
ObjSequence open_obj_sequence(const std::filesystem::path& pattern_or_folder);

// Every frame of an opened sequence (all of it, or the frames a caller kept), read as
// read_obj_sequence reads them; `pattern_or_folder` names it in messages.
Animation read_obj_sequence(const ObjSequence& sequence, double fps,
                            const std::filesystem::path& pattern_or_folder);

// Writes every frame of a FullMesh `animation` as folder/<prefix><NNNN>.obj (frame number
// zero-padded to 4 digits) with the faces of `topology`, atomically. Throws InputError naming
// `folder` if the animation is not FullMesh or a frame's vertex count differs from `topology`'s.
void write_obj_sequence(const std::filesystem::path& folder, const Mesh& topology,
                        const Animation& animation, const std::string& prefix = "frame_");

// The file name write_obj_sequence uses for `frame` ("frame_0001.obj").
std::string sequence_file_name(const std::string& prefix, int frame);

}  // namespace fg
