// Crash recovery files: the editor periodically writes the edited graph (atomically) to a
// recovery file; on the next start a recovery file newer than its preset means the last session
// ended with unsaved edits, which the editor then offers to restore.
#pragma once

#include <QString>
#include <string>

namespace fg::ui {

// $FACEGRAPH_EDITOR_RECOVERY_DIR if set (tests), else the application's local data folder +
// "/recovery".
QString recovery_folder();
// The recovery file of a preset (one per absolute path; "untitled" for an unsaved document).
QString recovery_file(const QString& preset_path);
// recovery_file(preset_path) if it exists and is newer than the preset (or the preset is gone
// or untitled), else "".
QString pending_recovery(const QString& preset_path);
// Throws fg::InputError naming the recovery file if it cannot be written.
void write_recovery(const QString& preset_path, const std::string& preset_text);
void discard_recovery(const QString& preset_path);

}  // namespace fg::ui
