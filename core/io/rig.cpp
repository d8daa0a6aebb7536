#include "core/io/rig.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>

#include "core/error.hpp"
#include "core/io/assimp.hpp"
#include "core/io/gltf.hpp"
#include "core/io/obj.hpp"
#include "core/io/rig_description.hpp"

namespace fg {
namespace {

namespace fs = std::filesystem;

std::string lower_extension(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// *.obj files of `folder` other than `exclude`, sorted by name.
std::vector<fs::path> obj_files(const fs::path& folder, const fs::path& exclude) {
  if (!fs::is_directory(folder)) throw InputError(folder.string() + ": no such folder");
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    if (!entry.is_regular_file() || lower_extension(entry.path()) != ".obj") continue;
    if (!exclude.empty() && fs::equivalent(entry.path(), exclude)) continue;
    files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

Rig read_rig_from_files(const fs::path& neutral_obj, const std::vector<fs::path>& shape_files) {
  Rig rig;
  std::vector<Mesh> shapes(shape_files.size() + 1);
  // Neutral and shapes together: the whole folder is parsed in parallel.
  tbb::parallel_for(size_t{0}, shapes.size(), [&](size_t i) {
    shapes[i] = read_obj(i == 0 ? neutral_obj : shape_files[i - 1]);
  });
  rig.neutral = std::move(shapes[0]);
  for (size_t i = 0; i < shape_files.size(); ++i) {
    const Mesh& shape = shapes[i + 1];
    const std::string file = shape_files[i].string();
    if (shape.num_vertices() != rig.num_vertices()) {
      throw InputError(file + ": " + std::to_string(shape.num_vertices()) +
                       " vertices but the neutral " + neutral_obj.filename().string() + " has " +
                       std::to_string(rig.num_vertices()));
    }
    if (!same_topology(shape, rig.neutral)) {
      throw InputError(file + ": the faces differ from the neutral " +
                       neutral_obj.filename().string() + "'s (vertex order changed?)");
    }
    rig.add_shape_positions(shape_files[i].stem().string(), shape.V, file);
  }
  return rig;
}

}  // namespace

Rig read_rig_obj_folder(const fs::path& neutral_obj, const fs::path& shapes_folder) {
  const std::vector<fs::path> files = obj_files(shapes_folder, neutral_obj);
  if (files.empty()) throw InputError(shapes_folder.string() + ": no shape OBJ files");
  return read_rig_from_files(neutral_obj, files);
}

Rig read_rig_geometry(const fs::path& path) {
  if (fs::is_directory(path)) {
    const fs::path neutral = path / "neutral.obj";
    if (!fs::exists(neutral)) throw InputError(path.string() + ": a rig folder needs neutral.obj");
    if (fs::is_directory(path / "shapes")) return read_rig_obj_folder(neutral, path / "shapes");
    return read_rig_from_files(neutral, obj_files(path, neutral));
  }
  if (!fs::exists(path)) throw InputError(path.string() + ": no such file or folder");
  const std::string ext = lower_extension(path);
  if (ext == ".gltf" || ext == ".glb") return read_gltf_rig(path);
  return read_assimp_rig(path);
}

void read_rig_description_beside(const fs::path& rig_path, Rig& rig) {
  const fs::path description = rig_description_path(rig_path);
  if (fs::exists(description)) rig.description = read_rig_description(description, rig.shape_names);
}

Rig read_rig(const fs::path& path) {
  Rig rig = read_rig_geometry(path);
  read_rig_description_beside(path, rig);
  return rig;
}

void write_rig_obj_folder(const fs::path& folder, const Rig& rig) {
  rig.validate(folder.string());
  for (const std::string& name : rig.shape_names) {
    if (name == "." || name == ".." || name.find_first_of("/\\:*?\"<>|") != std::string::npos ||
        name.find('\0') != std::string::npos) {
      throw InputError(folder.string() + ": shape name '" + name + "' cannot be a file name");
    }
  }
  write_obj(folder / "neutral.obj", rig.neutral);
  // The description goes with the rig; an older one must not outlive a rig without one.
  const fs::path description = folder / "rig.json";  // rig_description_path of the folder
  if (!rig.description.empty())
    write_rig_description(description, rig.description);
  else if (fs::exists(description))
    fs::remove(description);
  tbb::parallel_for(size_t{0}, rig.shape_names.size(), [&](size_t k) {
    write_obj(folder / "shapes" / (rig.shape_names[k] + ".obj"),
              with_positions(rig.neutral, rig.shape_positions(static_cast<int>(k))));
  });
}

}  // namespace fg
