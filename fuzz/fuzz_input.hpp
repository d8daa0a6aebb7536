// Shared by the fuzz targets: the readers take paths, so each input's bytes go to a file in a
// per-process scratch folder first (tmpfs when there is one), and the reader runs on that file.
// A clean fg::InputError (or graph::PresetError) is a correct answer to bad bytes; anything else
// escaping the reader (another exception, a sanitizer report, a crash) is a finding.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace fg::fuzz {

inline const std::filesystem::path& scratch_folder() {
  static const std::filesystem::path folder = [] {
    const std::filesystem::path shm = "/dev/shm";
    const std::filesystem::path base =
        std::filesystem::is_directory(shm) ? shm : std::filesystem::temp_directory_path();
    std::filesystem::path p = base / ("facegraph-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(p);
    return p;
  }();
  return folder;
}

// Writes the input to scratch_folder()/name (e.g. "input.csv") and returns that path.
inline std::filesystem::path input_file(const uint8_t* data, size_t size, const std::string& name) {
  std::filesystem::path path = scratch_folder() / name;
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

inline std::string_view as_text(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace fg::fuzz
