#include "ui/file_drop.hpp"

#include <QDir>
#include <QFileInfo>

#include "nodes/face_nodes.hpp"

namespace fg::ui {

FileDrop file_drop_for(const QString& path) {
  const QFileInfo info(path);
  const auto load = [](const char* type, const char* param) {
    return FileDrop{FileDrop::LoadNode, type, param};
  };
  if (info.isDir()) {
    const QDir dir(path);
    if (dir.exists("neutral.obj")) return load(nodes::kLoadRig, "path");
    if (!dir.entryList({"*.obj"}, QDir::Files).isEmpty())
      return load(nodes::kLoadAnimation, "path");
    return {};
  }
  const QString suffix = info.suffix().toLower();
  if (suffix == "obj") return load(nodes::kLoadMesh, "path");
  if (suffix == "glb" || suffix == "gltf" || suffix == "fbx" || suffix == "dae")
    return load(nodes::kLoadRig, "path");
  if (suffix == "csv" || suffix == "trc") return load(nodes::kLoadAnimation, "path");
  if (suffix == "json")
    return info.fileName() == "markers.json" ? load(nodes::kLoadMarkers, "markers")
                                             : FileDrop{FileDrop::Preset, {}, {}};
  return {};
}

}  // namespace fg::ui
