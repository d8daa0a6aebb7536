// MainWindow: open / evaluate / select / inspect through the public API the end-to-end test
// uses, errors in the log panel, the unsaved-changes prompt, an edit cancelling a running
// evaluation, recovery of autosaved edits on open, recent files.
#include <gtest/gtest.h>

#include <QPlainTextEdit>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTest>

#include "graph/preset.hpp"
#include "test_nodes.hpp"
#include "tests/support/temp_folder.hpp"
#include "ui/attribute_editor.hpp"
#include "ui/autosave.hpp"
#include "ui/graph_document.hpp"
#include "ui/graph_scene.hpp"
#include "ui/main_window.hpp"
#include "ui/node_item.hpp"

namespace fg::ui {
namespace {

using fg::testing::TempFolder;
using ui::testing::test_registry;

class UiMainWindow : public ::testing::Test {
 protected:
  UiMainWindow() {
    QStandardPaths::setTestModeEnabled(true);  // recent files go to a test settings file,
    // one per test: CTest runs this file's tests side by side, and each checks its own.
    QSettings::setDefaultFormat(QSettings::IniFormat);
    QSettings::setPath(QSettings::IniFormat, QSettings::UserScope,
                       QString::fromStdString((dir / "settings").string()));
    qputenv("FACEGRAPH_EDITOR_RECOVERY_DIR",
            QByteArray::fromStdString((dir / "recovery").string()));
    // Number1 -> Add1.a -> Slow1 (instant), written as a preset.
    graph::Graph g(test_registry());
    const auto n = g.add_node("Number"), a = g.add_node("Add"), s = g.add_node("Slow");
    g.set_param(n, "value", 2.0);
    g.set_param(s, "milliseconds", std::int64_t{0});
    g.connect({n, "out"}, {a, "a"});
    g.connect({a, "sum"}, {s, "in"});
    for (auto id : {n, a, s}) g.set_position(id, 220.0 * static_cast<double>(id), 0);
    graph::save_preset_file(g, preset.toStdString());
  }
  ~UiMainWindow() override { qunsetenv("FACEGRAPH_EDITOR_RECOVERY_DIR"); }

  QString log_text(const MainWindow& w) const { return w.log_panel()->toPlainText(); }

  TempFolder dir;
  QString preset = QString::fromStdString((dir / "chain.json").string());
};

TEST_F(UiMainWindow, OpensEvaluatesSelectsAndInspects) {
  MainWindow window(test_registry());  // never shown: the inspector's OpenGL needs a display
  ASSERT_TRUE(window.open_preset(preset));
  EXPECT_EQ(window.scene()->node_items().size(), 3u);
  EXPECT_TRUE(window.windowTitle().startsWith("chain.json"));
  QSignalSpy finished(&window, &MainWindow::evaluation_finished);
  window.evaluate();
  ASSERT_TRUE(finished.wait(10000));
  EXPECT_TRUE(finished[0][0].toBool());
  for (NodeItem* item : window.scene()->node_items())
    EXPECT_EQ(item->state(), graph::NodeState::Clean) << item->name().toStdString();
  QSignalSpy shown(&window, &MainWindow::inspection_shown);
  window.select_node("Add1");
  ASSERT_TRUE(shown.wait(10000));
  EXPECT_EQ(window.scene()->selected_names(), QStringList{"Add1"});
  EXPECT_EQ(window.attribute_editor()->node(), "Add1");
  EXPECT_EQ(window.recent_files().value(0), QFileInfo(preset).absoluteFilePath());
}

// Inside a group after an evaluation: the inner nodes' badges say cached with their cook times
// (the group's compute evaluated them), the Performance panel lists them, and selecting one
// inspects it from the cache.
TEST_F(UiMainWindow, InsideAGroupTheInnerNodesShowTheirCooks) {
  MainWindow window(test_registry());
  // Through the document: the window's recent files (shared by the tests running beside this
  // one) stay as they are.
  window.document()->open(preset);
  QString group;
  ASSERT_TRUE(window.document()->group({"Number1", "Add1"}, &group));
  QSignalSpy finished(&window, &MainWindow::evaluation_finished);
  window.evaluate();
  ASSERT_TRUE(finished.wait(10000));
  ASSERT_TRUE(finished[0][0].toBool());
  ASSERT_TRUE(window.document()->dive(group));
  ASSERT_NE(window.scene()->node_item(QString("Add1")), nullptr);
  for (const char* name : {"Number1", "Add1"}) {
    NodeItem* item = window.scene()->node_item(QString(name));
    EXPECT_EQ(item->state(), graph::NodeState::Clean) << name;
    EXPECT_EQ(item->cook().cooks, 1u) << name;
  }
  QSignalSpy shown(&window, &MainWindow::inspection_shown);
  window.select_node("Add1");
  ASSERT_TRUE(shown.wait(10000));
  EXPECT_EQ(window.attribute_editor()->node(), "Add1");
  EXPECT_TRUE(window.document()->view_read_only().isEmpty());
}

TEST_F(UiMainWindow, ErrorsGoToTheLogPanel) {
  MainWindow window(test_registry());
  EXPECT_FALSE(window.open_preset(QString::fromStdString((dir / "missing.json").string())));
  EXPECT_NE(log_text(window).indexOf("missing.json"), -1) << log_text(window).toStdString();
  ASSERT_TRUE(window.open_preset(preset));
  ASSERT_TRUE(window.document()->disconnect_port("Add1", "a"));
  QSignalSpy finished(&window, &MainWindow::evaluation_finished);
  window.evaluate();
  ASSERT_TRUE(finished.wait(10000));
  EXPECT_FALSE(finished[0][0].toBool());
  EXPECT_NE(log_text(window).indexOf("Add1.a"), -1) << log_text(window).toStdString();
  EXPECT_EQ(window.scene()->node_item(QString("Add1"))->state(), graph::NodeState::Failed);
  EXPECT_FALSE(window.document()->connect_ports("Slow1", "out", "Add1", "a") &&
               window.document()->connect_ports("Slow1", "out", "Add1", "a"));
  EXPECT_NE(log_text(window).indexOf("error:"), -1);
}

TEST_F(UiMainWindow, AnEditCancelsTheRunningEvaluation) {
  MainWindow window(test_registry());
  ASSERT_TRUE(window.open_preset(preset));
  ASSERT_TRUE(window.document()->set_param("Slow1", "milliseconds", std::int64_t{30000}));
  QSignalSpy finished(&window, &MainWindow::evaluation_finished);
  window.evaluate();
  NodeItem* slow = window.scene()->node_item(QString("Slow1"));
  ASSERT_TRUE(QTest::qWaitFor([&] { return slow->state() == graph::NodeState::Computing; }, 10000));
  EXPECT_TRUE(window.evaluating());
  ASSERT_TRUE(window.document()->set_param("Number1", "value", 3.0));
  ASSERT_TRUE(finished.wait(10000));
  EXPECT_FALSE(finished[0][0].toBool());
  EXPECT_FALSE(window.evaluating());
  EXPECT_NE(log_text(window).indexOf("cancelled"), -1);
}

TEST_F(UiMainWindow, CancelStopsTheEvaluationAndANewOneSupersedesTheOld) {
  MainWindow window(test_registry());
  ASSERT_TRUE(window.open_preset(preset));
  ASSERT_TRUE(window.document()->set_param("Slow1", "milliseconds", std::int64_t{30000}));
  QSignalSpy finished(&window, &MainWindow::evaluation_finished);
  window.evaluate();
  window.evaluate();  // the first is cancelled and reports nothing
  NodeItem* slow = window.scene()->node_item(QString("Slow1"));
  ASSERT_TRUE(QTest::qWaitFor([&] { return slow->state() == graph::NodeState::Computing; }, 10000));
  window.cancel_evaluation();  // reports at once if the second was still queued
  ASSERT_TRUE(QTest::qWaitFor([&] { return finished.count() > 0; }, 10000));
  QTest::qWait(50);
  ASSERT_EQ(finished.count(), 1);
  EXPECT_FALSE(finished[0][0].toBool());
  EXPECT_FALSE(window.evaluating());
  EXPECT_NE(slow->state(), graph::NodeState::Computing)
      << "graph says " << graph::to_string(window.document()->graph().state(slow->id()));
}

TEST_F(UiMainWindow, UnsavedChangesPrompt) {
  auto window = std::make_unique<MainWindow>(test_registry());
  ASSERT_TRUE(window->open_preset(preset));
  ASSERT_TRUE(window->document()->set_param("Number1", "value", 5.0));
  EXPECT_TRUE(window->isWindowModified());
  int asked = 0;
  QMessageBox::StandardButton answer = QMessageBox::Cancel;
  window->set_prompt([&](const QString&, const QString&, QMessageBox::StandardButtons) {
    ++asked;
    return answer;
  });
  EXPECT_FALSE(window->close());  // Cancel keeps the window
  EXPECT_TRUE(window->document()->is_modified());
  answer = QMessageBox::Save;
  EXPECT_TRUE(window->close());
  EXPECT_EQ(asked, 2);
  EXPECT_FALSE(window->document()->is_modified());
  GraphDocument reread(test_registry());
  reread.open(preset);
  EXPECT_EQ(std::get<double>(reread.graph().param(reread.graph().id("Number1"), "value")), 5.0);
}

TEST_F(UiMainWindow, OfferstoRecoverAutosavedEditsOnOpen) {
  std::string edited;
  {
    MainWindow crashed(test_registry());
    ASSERT_TRUE(crashed.open_preset(preset));
    ASSERT_TRUE(crashed.document()->set_param("Number1", "value", 8.0));
    crashed.document()->autosave_now();
    edited = crashed.document()->preset_text();
    crashed.set_prompt([](auto&&...) { return QMessageBox::Cancel; });
    crashed.document()->blockSignals(true);  // gone without closing: the recovery file stays
  }
  ASSERT_FALSE(pending_recovery(preset).isEmpty());
  MainWindow next(test_registry());
  QString question;
  next.set_prompt([&](const QString&, const QString& q, QMessageBox::StandardButtons) {
    question = q;
    return QMessageBox::Yes;
  });
  ASSERT_TRUE(next.open_preset(preset));
  EXPECT_NE(question.indexOf("chain.json"), -1);
  EXPECT_EQ(next.document()->preset_text(), edited);
  EXPECT_TRUE(next.document()->is_modified());
  // Declining drops the recovery file and opens the preset as saved.
  MainWindow declined(test_registry());
  declined.set_prompt([](auto&&...) { return QMessageBox::No; });
  ASSERT_TRUE(declined.open_preset(preset));
  EXPECT_FALSE(declined.document()->is_modified());
  EXPECT_TRUE(pending_recovery(preset).isEmpty());
}

}  // namespace
}  // namespace fg::ui
