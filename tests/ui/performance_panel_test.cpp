// The performance panel and the node boxes show each node's recorded cook (graph::CookStats):
// slowest first, sorted by a click on a column header, a click on a row naming the node.
#include <gtest/gtest.h>

#include <QHeaderView>
#include <QLabel>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTest>

#include "graph/evaluator.hpp"
#include "test_nodes.hpp"
#include "ui/graph_document.hpp"
#include "ui/graph_scene.hpp"
#include "ui/node_item.hpp"
#include "ui/performance_panel.hpp"

namespace fg::ui {
namespace {

using ui::testing::test_registry;

QStringList sorted(QStringList names, bool ascending) {
  std::sort(names.begin(), names.end());
  if (!ascending) std::reverse(names.begin(), names.end());
  return names;
}

TEST(UiPerformancePanel, TextsUseReadableUnits) {
  EXPECT_EQ(duration_text(0.4219), "0.42 ms");
  EXPECT_EQ(duration_text(12.34), "12.3 ms");
  EXPECT_EQ(duration_text(1250), "1.25 s");
  EXPECT_EQ(bytes_text(512), "512 B");
  EXPECT_EQ(bytes_text(4200), "4.1 KB");
  EXPECT_EQ(bytes_text(std::size_t{37} << 20), "37.0 MB");
  EXPECT_EQ(cook_text({}), "");
}

TEST(UiPerformancePanel, ListsEachCookSortsByHeaderClicksAndNamesTheClickedNode) {
  GraphDocument doc(test_registry());
  GraphScene scene(doc);
  QString number, add, slow;
  ASSERT_TRUE(doc.add_node("Number", {0, 0}, &number));
  ASSERT_TRUE(doc.add_node("Add", {220, 0}, &add));
  ASSERT_TRUE(doc.add_node("Slow", {440, 0}, &slow));
  ASSERT_TRUE(doc.set_param(slow, "milliseconds", std::int64_t{40}));
  ASSERT_TRUE(doc.connect_ports(number, "out", add, "a"));
  ASSERT_TRUE(doc.connect_ports(add, "sum", slow, "in"));

  PerformancePanel panel(doc);
  panel.resize(700, 300);
  panel.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&panel));
  QTableWidget* table = panel.table();
  ASSERT_EQ(table->rowCount(), 3);
  EXPECT_EQ(table->item(0, PerformancePanel::kCookTime)->text(), "-");  // nothing cooked yet
  EXPECT_EQ(scene.node_item(slow)->cook_label(), "");

  graph::Evaluator evaluator(doc.graph(), doc.cache());
  ASSERT_TRUE(evaluator.evaluate(doc.graph().plug("Slow1.out")).ok());
  panel.refresh();
  // Slowest first: the 40 ms sleep outlasts a sum by orders of magnitude.
  EXPECT_EQ(panel.node_order().value(0), slow);
  EXPECT_GE(table->item(0, PerformancePanel::kCookTime)->data(Qt::UserRole).toDouble(), 40.0);
  EXPECT_EQ(table->item(0, PerformancePanel::kMemory)->text(),
            bytes_text(graph::make_value(1.0)->byte_size()));
  EXPECT_EQ(table->item(0, PerformancePanel::kCooks)->text(), "1");
  EXPECT_NE(panel.totals()->text().indexOf("3 nodes"), -1);
  // The node boxes carry the same record (the evaluation's notifications came from worker
  // threads: queued for this one).
  EXPECT_TRUE(
      QTest::qWaitFor([&] { return !scene.node_item(slow)->cook_label().isEmpty(); }, 5000));
  EXPECT_EQ(scene.node_item(slow)->cook_label(),
            cook_text(doc.graph().cook_stats(doc.graph().id(slow.toStdString()))));
  EXPECT_NE(scene.node_item(slow)->cook_label().indexOf(" ms"), -1);

  // A click on the Node header sorts by name; a second click reverses it.
  QHeaderView* header = table->horizontalHeader();
  const QPoint node_header(header->sectionViewportPosition(PerformancePanel::kNode) + 10,
                           header->height() / 2);
  QTest::mouseClick(header->viewport(), Qt::LeftButton, {}, node_header);
  const bool ascending = header->sortIndicatorOrder() == Qt::AscendingOrder;
  EXPECT_EQ(panel.node_order(), sorted({number, add, slow}, ascending));
  QTest::mouseClick(header->viewport(), Qt::LeftButton, {}, node_header);
  EXPECT_EQ(panel.node_order(), sorted({number, add, slow}, !ascending));

  // A click on a row names its node (the main window selects it).
  QSignalSpy activated(&panel, &PerformancePanel::node_activated);
  const int row = static_cast<int>(panel.node_order().indexOf(add));
  QTest::mouseClick(table->viewport(), Qt::LeftButton, {},
                    table->visualItemRect(table->item(row, PerformancePanel::kType)).center());
  ASSERT_FALSE(activated.isEmpty());
  EXPECT_EQ(activated.front().front().toString(), add);

  // Bypassing a node shows it as such once it is evaluated again.
  ASSERT_TRUE(doc.set_enabled(slow, false));
  ASSERT_TRUE(evaluator.evaluate(doc.graph().plug("Slow1.out")).ok());
  panel.refresh();
  const int slow_row = static_cast<int>(panel.node_order().indexOf(slow));
  EXPECT_EQ(table->item(slow_row, PerformancePanel::kNote)->text(), "bypassed");
}

}  // namespace
}  // namespace fg::ui
