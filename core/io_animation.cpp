#include "core/io_animation.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdio>
#include <regex>

#include "core/error.hpp"
#include "core/io_obj.hpp"
#include "core/io_text.hpp"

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

std::string regex_escape(const std::string& s) {
  static const std::string special = R"(\^$.|?*+()[]{})";
  std::string out;
  for (char c : s) {
    if (special.find(c) != std::string::npos) out += '\\';
    out += c;
  }
  return out;
}

// Splits "frame_%04d.obj" into a regex "frame_(\d+)\.obj"; throws unless there is exactly one
// %d-style conversion.
std::regex pattern_regex(const std::string& name, const fs::path& pattern) {
  static const std::regex conversion(R"(%0?\d*d)");
  std::smatch m;
  if (!std::regex_search(name, m, conversion) ||
      std::regex_search(m.suffix().first, name.end(), conversion)) {
    throw InputError(pattern.string() +
                     ": a frame pattern needs exactly one %d conversion (e.g. frame_%04d.obj)");
  }
  return std::regex(regex_escape(m.prefix().str()) + R"((-?\d+))" + regex_escape(m.suffix().str()));
}

std::vector<NumberedFile> find_frames(const fs::path& pattern_or_folder) {
  fs::path folder;
  std::regex name_regex;
  if (fs::is_directory(pattern_or_folder)) {
    folder = pattern_or_folder;
    name_regex = std::regex(R"(.*?(\d+)\.[oO][bB][jJ])");
  } else {
    folder = pattern_or_folder.parent_path();
    if (folder.empty()) folder = ".";
    const std::string name = pattern_or_folder.filename().string();
    if (name.find('%') == std::string::npos) {
      throw InputError(pattern_or_folder.string() +
                       ": neither a folder nor a frame pattern such as frame_%04d.obj");
    }
    name_regex = pattern_regex(name, pattern_or_folder);
    if (!fs::is_directory(folder))
      throw InputError(pattern_or_folder.string() + ": no such folder " + folder.string());
  }
  std::vector<NumberedFile> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    if (!entry.is_regular_file() || !is_obj(entry.path())) continue;
    const std::string name = entry.path().filename().string();
    std::smatch m;
    if (!std::regex_match(name, m, name_regex)) continue;
    int frame = 0;
    if (!parse_int(m[1].str(), frame)) continue;
    files.push_back({frame, entry.path()});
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
  const std::vector<NumberedFile> files = find_frames(pattern_or_folder);
  Animation animation;
  animation.kind = Animation::Kind::FullMesh;
  animation.fps = fps;
  animation.frames.resize(files.size());
  tbb::parallel_for(size_t{0}, files.size(),
                    [&](size_t i) { animation.frames[i] = read_obj(files[i].path).V; });
  for (size_t i = 0; i < files.size(); ++i) {
    animation.frame_numbers.push_back(files[i].frame);
    if (animation.frames[i].rows() != animation.frames[0].rows()) {
      throw InputError(files[i].path.string() + ": " + std::to_string(animation.frames[i].rows()) +
                       " vertices but " + files[0].path.filename().string() + " has " +
                       std::to_string(animation.frames[0].rows()));
    }
  }
  return animation;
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
