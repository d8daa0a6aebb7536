#include "ui/file_params.hpp"

#include <QDir>
#include <QFileDialog>
#include <QFileInfo>

#include "ui/graph_document.hpp"

namespace fg::ui {
namespace {

QString file_filter(const graph::ParamSpec& spec) {
  // "file:*.obj" or "file:*.glb *.csv|folder": the patterns before any '|'.
  QString hint = QString::fromStdString(spec.ui_hint);
  if (!hint.startsWith("file:")) return {};
  hint = hint.mid(5).section('|', 0, 0);
  if (hint.isEmpty() || hint == "save") return {};
  return QString::fromStdString(spec.name) + " (" + hint + ");;All files (*)";
}

}  // namespace

QString choose_path_with_dialog(const graph::ParamSpec& spec, const QString& current, bool folder) {
  const QString title = "Choose " + QString::fromStdString(spec.name);
  if (folder) return QFileDialog::getExistingDirectory(nullptr, title, current);
  if (spec.ui_hint == "file:save") return QFileDialog::getSaveFileName(nullptr, title, current);
  return QFileDialog::getOpenFileName(nullptr, title, current, file_filter(spec));
}

bool is_file_param(const graph::ParamSpec& spec) {
  return spec.kind == graph::ParamKind::Path || spec.output_file;
}

bool allows_folder(const graph::ParamSpec& spec) {
  return QString::fromStdString(spec.ui_hint).contains("|folder");
}

std::vector<graph::ParamSpec> file_params(const graph::Node& node) {
  std::vector<graph::ParamSpec> out;
  for (const graph::ParamSpec& spec : node.params())
    if (is_file_param(spec)) out.push_back(spec);
  return out;
}

namespace {
// The folder a relative value of `spec` lies in: the output folder, or the graph's base folder.
QString base_folder(const GraphDocument& document, const graph::Graph& graph,
                    const graph::ParamSpec& spec) {
  return spec.output_file ? document.output_folder() : QString::fromStdString(graph.base_dir());
}
}  // namespace

QString resolved_path(const GraphDocument& document, const graph::Graph& graph, graph::NodeId id,
                      const graph::ParamSpec& spec) {
  const graph::ParamValue value = graph.param(id, spec.name);
  const auto* text = std::get_if<std::string>(&value);
  if (!text || text->empty()) return {};
  const QString path = QString::fromStdString(*text);
  if (QDir::isAbsolutePath(path)) return QDir::cleanPath(path);
  const QString base = base_folder(document, graph, spec);
  if (base.isEmpty()) return spec.output_file ? QString() : QFileInfo(path).absoluteFilePath();
  return QDir::cleanPath(QDir(base).filePath(path));
}

QString stored_path(const GraphDocument& document, const graph::Graph& graph,
                    const graph::ParamSpec& spec, const QString& path) {
  const QString base = base_folder(document, graph, spec);
  if (base.isEmpty() || !QDir::isAbsolutePath(path)) return path;
  const QString relative = QDir(base).relativeFilePath(path);
  if (relative.startsWith("..") || QDir::isAbsolutePath(relative)) return path;
  return relative;
}

QUrl reveal_url(const QString& path) {
  const QFileInfo info(path);
  return QUrl::fromLocalFile(info.isDir() ? info.absoluteFilePath() : info.absolutePath());
}

}  // namespace fg::ui
