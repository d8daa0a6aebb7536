// The rig description (core/rig_description.hpp) in its JSON file beside the rig.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/rig_description.hpp"

namespace fg {

// Where the description of the rig at `rig_path` lives: FOLDER/rig.json for a rig folder,
// DIR/NAME.rig.json beside a rig file DIR/NAME.EXT.
std::filesystem::path rig_description_path(const std::filesystem::path& rig_path);

// The description file Load Rig reads: `given` (its `description` parameter) when set, else
// rig_description_path(rig_path).
std::filesystem::path rig_description_file(const std::filesystem::path& rig_path,
                                           const std::filesystem::path& given);

// Reads that file. Every error (malformed JSON, unknown key, a shape the rig does not have —
// `shape_names`, #K — min > max, a zero multiplier, a group of one, …) names the file and the
// shape. Throws InputError.
RigDescription read_rig_description(const std::filesystem::path& path,
                                    const std::vector<std::string>& shape_names);

// The same from the file's text (an edit checked before it is saved); messages name `path`.
RigDescription parse_rig_description(const std::string& text, const std::filesystem::path& path,
                                     const std::vector<std::string>& shape_names);

// The file's text: only the keys that differ from the defaults, indented, ending in a newline.
std::string rig_description_text(const RigDescription& description);

// Writes rig_description_text atomically (temporary file, then rename).
void write_rig_description(const std::filesystem::path& path, const RigDescription& description);

}  // namespace fg
