#include "ui/autosave.hpp"

#include <QCryptographicHash>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QStandardPaths>

#include "core/io/atomic_file.hpp"

namespace fg::ui {

QString recovery_folder() {
  const QString overridden = qEnvironmentVariable("FACEGRAPH_EDITOR_RECOVERY_DIR");
  if (!overridden.isEmpty()) return overridden;
  return QStandardPaths::writableLocation(QStandardPaths::AppLocalDataLocation) + "/recovery";
}

QString recovery_file(const QString& preset_path) {
  if (preset_path.isEmpty()) return recovery_folder() + "/untitled.json";
  const QFileInfo info(preset_path);
  // Two presets of the same name in different folders must not share a recovery file.
  const QByteArray digest =
      QCryptographicHash::hash(info.absoluteFilePath().toUtf8(), QCryptographicHash::Sha1)
          .toHex()
          .left(12);
  return recovery_folder() + "/" + info.completeBaseName() + "-" + QString::fromLatin1(digest) +
         ".json";
}

QString pending_recovery(const QString& preset_path) {
  const QFileInfo recovery(recovery_file(preset_path));
  if (!recovery.exists()) return {};
  const QFileInfo preset(preset_path);
  if (preset_path.isEmpty() || !preset.exists() || recovery.lastModified() > preset.lastModified())
    return recovery.absoluteFilePath();
  return {};
}

void write_recovery(const QString& preset_path, const std::string& preset_text) {
  write_file_atomically(recovery_file(preset_path).toStdString(), preset_text);
}

void discard_recovery(const QString& preset_path) {
  QFile::remove(recovery_file(preset_path));
}

}  // namespace fg::ui
