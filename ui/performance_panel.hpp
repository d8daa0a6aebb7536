// Per-node cook time and memory, as Houdini's Performance Monitor lists them: one row per node
// of the graph with the evaluator's record (graph::CookStats) — last cook time, the bytes of its
// outputs, how often it cooked and whether its last evaluation was a cache hit — sortable by any
// column (slowest first by default), with the totals below. A view of the document: it reads the
// graph after evaluations and never changes it; activating a row asks for that node's selection.
#pragma once

#include <QString>
#include <QWidget>
#include <cstddef>

#include "graph/graph.hpp"

class QLabel;
class QTableWidget;
class QTimer;

namespace fg::ui {

class GraphDocument;

// "0.42 ms", "12.3 ms", "1.25 s": three significant figures.
QString duration_text(double milliseconds);
// "512 B", "4.1 KB", "37.5 MB", "1.2 GB" (powers of 1024).
QString bytes_text(std::size_t bytes);
// What a node's record says, for its node box: "12.3 ms · 4.1 MB", or "" before its first cook.
QString cook_text(const graph::CookStats& stats);

class PerformancePanel : public QWidget {
  Q_OBJECT
 public:
  enum Column { kNode, kType, kCookTime, kMemory, kCooks, kNote, kColumns };

  explicit PerformancePanel(GraphDocument& document, QWidget* parent = nullptr);

  QTableWidget* table() const { return table_; }
  QLabel* totals() const { return totals_; }
  // Rereads every node's record now (it also does so by itself after evaluation states change).
  void refresh();
  // The node names in the table's current (sorted) order.
  QStringList node_order() const;

 signals:
  void node_activated(QString name);

 private:
  GraphDocument& document_;
  QTableWidget* table_;
  QLabel* totals_;
  QTimer* refresh_timer_;
};

}  // namespace fg::ui
