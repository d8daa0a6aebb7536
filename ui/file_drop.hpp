// What a file dropped on the node editor becomes: the Load node that reads it and the parameter
// its path goes into, decided by the file itself — a folder holding neutral.obj is a rig, other
// folders of OBJs an OBJ sequence; .obj a mesh; .glb / .gltf / .fbx / .dae a rig; .csv / .trc
// marker mocap; markers.json markers; another .json a preset (opened, not loaded into a node).
#pragma once

#include <QString>

namespace fg::ui {

struct FileDrop {
  enum Kind { None, LoadNode, Preset } kind = None;
  QString node_type;  // LoadNode: e.g. "Load Rig"
  QString param;      // LoadNode: the parameter the path goes into
};

FileDrop file_drop_for(const QString& path);

}  // namespace fg::ui
