#include "core/io/animation.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <optional>

#include "core/error.hpp"
#include "core/io/obj.hpp"
#include "core/io/text.hpp"

namespace fg {
namespace {

namespace fs = std::filesystem;

struct NumberedFile {
  int frame;
  fs::path path;
};

bool is_obj(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == ".obj";
}

// A frame file name: literal prefix, the frame number, literal suffix. Plain matching, not
// std::regex (slow, and GCC 12's <regex> trips -Wmaybe-uninitialized under the sanitizers).
struct NamePattern {
  std::string prefix;
  std::string suffix;  // for a folder: ".obj" (any case) after the digits

  // The frame number of `name`, if it is one of this pattern's files.
  std::optional<int> frame_of(const std::string& name, bool any_prefix) const {
    if (name.size() < prefix.size() + suffix.size() + 1) return std::nullopt;
    if (!any_prefix && name.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
    std::string tail = name.substr(name.size() - suffix.size());
    if (any_prefix)
      std::transform(tail.begin(), tail.end(), tail.begin(),
                     [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (tail != suffix) return std::nullopt;
    const size_t end = name.size() - suffix.size();
    size_t begin = end;
    while (begin > (any_prefix ? 0 : prefix.size()) &&
           std::isdigit(static_cast<unsigned char>(name[begin - 1])))
      --begin;
    if (begin == end || (!any_prefix && begin != prefix.size())) return std::nullopt;
    int frame = 0;
    if (!parse_int(std::string_view(name).substr(begin, end - begin), frame)) return std::nullopt;
    return frame;
  }
};

// Splits "frame_%04d.obj" at its one %d-style conversion (%d, %4d, %04d).
NamePattern parse_pattern(const std::string& name, const fs::path& pattern) {
  const size_t percent = name.find('%');
  size_t end = percent + 1;
  while (end < name.size() && std::isdigit(static_cast<unsigned char>(name[end]))) ++end;
  if (end >= name.size() || name[end] != 'd' || name.find('%', end) != std::string::npos) {
    throw InputError(pattern.string() +
                     ": a frame pattern needs exactly one %d conversion (e.g. frame_%04d.obj)");
  }
  return {name.substr(0, percent), name.substr(end + 1)};
}

std::vector<NumberedFile> find_frames(const fs::path& pattern_or_folder) {
  fs::path folder;
  NamePattern pattern{"", ".obj"};
  const bool whole_folder = fs::is_directory(pattern_or_folder);
  if (whole_folder) {
    folder = pattern_or_folder;
  } else {
    folder = pattern_or_folder.parent_path();
    if (folder.empty()) folder = ".";
    const std::string name = pattern_or_folder.filename().string();
    if (name.find('%') == std::string::npos) {
      throw InputError(pattern_or_folder.string() +
                       ": neither a folder nor a frame pattern such as frame_%04d.obj");
    }
    pattern = parse_pattern(name, pattern_or_folder);
    if (!fs::is_directory(folder))
      throw InputError(pattern_or_folder.string() + ": no such folder " + folder.string());
  }
  std::vector<NumberedFile> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    if (!entry.is_regular_file() || !is_obj(entry.path())) continue;
    if (const std::optional<int> frame =
            pattern.frame_of(entry.path().filename().string(), whole_folder))
      files.push_back({*frame, entry.path()});
  }
  if (files.empty())
    throw InputError(pattern_or_folder.string() + ": no numbered OBJ frames found");
  std::sort(files.begin(), files.end(),
            [](const NumberedFile& a, const NumberedFile& b) { return a.frame < b.frame; });
  for (size_t i = 1; i < files.size(); ++i) {
    if (files[i].frame == files[i - 1].frame) {
      throw InputError(pattern_or_folder.string() + ": frame " + std::to_string(files[i].frame) +
                       " appears twice (" + files[i - 1].path.filename().string() + ", " +
                       files[i].path.filename().string() + ")");
    }
  }
  return files;
}

}  // namespace

Animation read_obj_sequence(const fs::path& pattern_or_folder, double fps) {
  if (!(fps > 0.0)) throw InputError(pattern_or_folder.string() + ": fps must be positive");
  return read_obj_sequence(open_obj_sequence(pattern_or_folder), fps, pattern_or_folder);
}

Animation read_obj_sequence(const ObjSequence& sequence, double fps,
                            const fs::path& pattern_or_folder) {
  if (!(fps > 0.0)) throw InputError(pattern_or_folder.string() + ": fps must be positive");
  if (sequence.files.empty()) throw InputError(pattern_or_folder.string() + ": no frames");
  Animation animation;
  animation.kind = Animation::Kind::FullMesh;
  animation.fps = fps;
  animation.frame_numbers = sequence.frame_numbers;
  animation.frames.resize(sequence.files.size());
  tbb::parallel_for(0, sequence.num_frames(), [&](int f) {
    animation.frames[static_cast<size_t>(f)] = sequence.read_frame(f);
  });
  for (size_t i = 0; i < animation.frames.size(); ++i) {
    if (animation.frames[i].rows() != animation.frames[0].rows()) {
      throw InputError(sequence.files[i].string() + ": " +
                       std::to_string(animation.frames[i].rows()) + " vertices but " +
                       sequence.files[0].filename().string() + " has " +
                       std::to_string(animation.frames[0].rows()));
    }
  }
  return animation;
}

ObjSequence open_obj_sequence(const fs::path& pattern_or_folder) {
  ObjSequence sequence;
  for (NumberedFile& file : find_frames(pattern_or_folder)) {
    sequence.frame_numbers.push_back(file.frame);
    sequence.files.push_back(std::move(file.path));
  }
  return sequence;
}

Positions ObjSequence::read_frame(int f) const {
  if (f < 0 || f >= num_frames())
    throw InputError("OBJ sequence: no frame index " + std::to_string(f) + " (it has " +
                     std::to_string(num_frames()) + ")");
  return read_obj_positions(files[static_cast<size_t>(f)]);
}

std::string sequence_file_name(const std::string& prefix, int frame) {
  char digits[32];
  std::snprintf(digits, sizeof digits, "%04d", frame);
  return prefix + digits + ".obj";
}

void write_obj_sequence(const fs::path& folder, const Mesh& topology, const Animation& animation,
                        const std::string& prefix) {
  if (animation.kind != Animation::Kind::FullMesh)
    throw InputError(folder.string() + ": only full-mesh animations can be written as OBJ");
  animation.validate(folder.string());
  if (animation.points_per_frame() != topology.num_vertices()) {
    throw InputError(folder.string() + ": frames have " +
                     std::to_string(animation.points_per_frame()) + " vertices but the mesh has " +
                     std::to_string(topology.num_vertices()));
  }
  tbb::parallel_for(size_t{0}, animation.frames.size(), [&](size_t i) {
    write_obj(folder / sequence_file_name(prefix, animation.frame_numbers[i]),
              with_positions(topology, animation.frames[i]));
  });
}

}  // namespace fg
