#include "ui/performance_panel.hpp"

#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <array>

#include "ui/graph_document.hpp"

namespace fg::ui {
namespace {

// A cell that sorts by the number in its UserRole, not by its text ("9 ms" < "10 ms").
class NumberItem final : public QTableWidgetItem {
 public:
  NumberItem(const QString& text, double number) : QTableWidgetItem(text) {
    setData(Qt::UserRole, number);
    setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  }
  bool operator<(const QTableWidgetItem& other) const override {
    return data(Qt::UserRole).toDouble() < other.data(Qt::UserRole).toDouble();
  }
};

QString three_figures(double value) {
  return QString::number(value, 'f', value < 10 ? 2 : value < 100 ? 1 : 0);
}

}  // namespace

QString duration_text(double ms) {
  return ms < 1000 ? three_figures(ms) + " ms" : three_figures(ms / 1000) + " s";
}

QString bytes_text(std::size_t bytes) {
  static constexpr std::array<const char*, 4> kUnits = {"KB", "MB", "GB", "TB"};
  if (bytes < 1024) return QString::number(bytes) + " B";
  double value = static_cast<double>(bytes) / 1024;
  std::size_t unit = 0;
  while (value >= 1024 && unit + 1 < kUnits.size()) {
    value /= 1024;
    ++unit;
  }
  return QString::number(value, 'f', value < 100 ? 1 : 0) + " " + kUnits[unit];
}

QString cook_text(const graph::CookStats& s) {
  if (s.cooks == 0) return {};
  return duration_text(s.cook_ms) + QString::fromUtf8(" · ") + bytes_text(s.output_bytes);
}

PerformancePanel::PerformancePanel(GraphDocument& document, QWidget* parent)
    : QWidget(parent),
      document_(document),
      table_(new QTableWidget(0, kColumns, this)),
      totals_(new QLabel(this)),
      refresh_timer_(new QTimer(this)) {
  table_->setHorizontalHeaderLabels({"Node", "Type", "Cook time", "Memory", "Cooks", ""});
  table_->horizontalHeaderItem(kMemory)->setToolTip("the bytes of the node's outputs");
  table_->horizontalHeaderItem(kCookTime)->setToolTip("wall time of the node's last cook");
  table_->verticalHeader()->hide();
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->setSortingEnabled(true);
  table_->sortByColumn(kCookTime, Qt::DescendingOrder);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(table_);
  layout->addWidget(totals_);
  // Evaluation states arrive node by node; one reread per burst.
  refresh_timer_->setSingleShot(true);
  refresh_timer_->setInterval(50);
  connect(refresh_timer_, &QTimer::timeout, this, &PerformancePanel::refresh);
  const auto later = [this] { refresh_timer_->start(); };
  connect(&document_, &GraphDocument::state_changed, this, later);
  connect(&document_, &GraphDocument::node_added, this, later);
  connect(&document_, &GraphDocument::node_removed, this, later);
  connect(&document_, &GraphDocument::node_renamed, this, later);
  connect(&document_, &GraphDocument::node_replaced, this, later);
  connect(&document_, &GraphDocument::graph_reset, this, &PerformancePanel::refresh);
  connect(table_, &QTableWidget::cellActivated, this, [this](int row, int) {
    if (QTableWidgetItem* item = table_->item(row, kNode)) emit node_activated(item->text());
  });
  connect(table_, &QTableWidget::cellClicked, this, [this](int row, int) {
    if (QTableWidgetItem* item = table_->item(row, kNode)) emit node_activated(item->text());
  });
  refresh();
}

void PerformancePanel::refresh() {
  const graph::Graph& g = document_.view();
  const std::vector<graph::NodeId> ids = g.nodes();
  table_->setSortingEnabled(false);  // rows filled in place, sorted once at the end
  table_->setRowCount(static_cast<int>(ids.size()));
  double total_ms = 0;
  std::size_t total_bytes = 0;
  int row = 0;
  for (graph::NodeId id : ids) {
    const graph::CookStats s = g.cook_stats(id);
    const bool cooked = s.cooks > 0;
    total_ms += s.cook_ms;
    total_bytes += s.output_bytes;
    QString note;
    if (g.state(id) == graph::NodeState::Failed)
      note = "failed";
    else if (!g.enabled(id))
      note = "bypassed";
    else if (s.cached)
      note = "cache hit";
    else if (g.state(id) != graph::NodeState::Clean)
      note = "dirty";
    table_->setItem(row, kNode, new QTableWidgetItem(QString::fromStdString(g.name(id))));
    table_->setItem(row, kType, new QTableWidgetItem(QString::fromStdString(g.type(id))));
    table_->setItem(row, kCookTime,
                    new NumberItem(cooked ? duration_text(s.cook_ms) : QString("-"), s.cook_ms));
    table_->setItem(row, kMemory,
                    new NumberItem(cooked ? bytes_text(s.output_bytes) : QString("-"),
                                   static_cast<double>(s.output_bytes)));
    table_->setItem(row, kCooks,
                    new NumberItem(QString::number(s.cooks), static_cast<double>(s.cooks)));
    table_->setItem(row, kNote, new QTableWidgetItem(note));
    ++row;
  }
  table_->setSortingEnabled(true);
  table_->resizeColumnsToContents();
  totals_->setText(QString("%1 nodes · %2 of cooks · %3 of outputs")
                       .arg(ids.size())
                       .arg(duration_text(total_ms))
                       .arg(bytes_text(total_bytes)));
}

QStringList PerformancePanel::node_order() const {
  QStringList names;
  for (int r = 0; r < table_->rowCount(); ++r)
    if (QTableWidgetItem* item = table_->item(r, kNode)) names.push_back(item->text());
  return names;
}

}  // namespace fg::ui
