// GraphDocument: every kind of edit, its undo and redo (graph equal before/after, including
// structure_hash), refused edits, copy/paste, grouping, files, autosave and crash recovery, and
// an edit cancelling a running evaluation.
#include <gtest/gtest.h>

#include <QSignalSpy>
#include <QTest>
#include <filesystem>
#include <fstream>

#include "graph/evaluator.hpp"
#include "graph/preset.hpp"
#include "nodes/face_nodes.hpp"
#include "test_nodes.hpp"
#include "tests/support/temp_folder.hpp"
#include "ui/autosave.hpp"
#include "ui/evaluation_worker.hpp"
#include "ui/graph_document.hpp"

namespace fg::ui {
namespace {

using fg::testing::TempFolder;
using fg::testing::write_text;
using ui::testing::test_registry;

struct State {
  std::string preset;
  graph::Hash128 structure;
  bool operator==(const State&) const = default;
};

State state_of(const GraphDocument& doc) {
  return {doc.preset_text(), doc.graph().structure_hash()};
}

double evaluate_number(GraphDocument& doc, const std::string& dotted) {
  graph::Evaluator evaluator(doc.graph(), doc.cache());
  const graph::EvalResult r = evaluator.evaluate(doc.graph().plug(dotted));
  EXPECT_TRUE(r.ok()) << r.error;
  return r.ok() ? *graph::value_if<double>(*r.value) : 0.0;
}

// Runs `edit`, checks it changed the document, then that undo restores the state before
// exactly, redo the state after, and undo again the state before (where it leaves the document).
template <class Edit>
void expect_undoable(GraphDocument& doc, Edit edit) {
  const State before = state_of(doc);
  const int index = doc.undo_stack()->index();
  QSignalSpy failures(&doc, &GraphDocument::edit_failed);
  ASSERT_TRUE(edit()) << failures.value(0).value(0).toString().toStdString();
  const State after = state_of(doc);
  EXPECT_NE(before.preset, after.preset);
  EXPECT_EQ(doc.undo_stack()->index(), index + 1);
  doc.undo_stack()->undo();
  EXPECT_EQ(state_of(doc), before);
  doc.undo_stack()->redo();
  EXPECT_EQ(state_of(doc), after);
  doc.undo_stack()->undo();
  EXPECT_EQ(state_of(doc), before);
}

// A -> Add.a, B -> Add.b, Add -> Slow: four nodes with positions.
void build_chain(GraphDocument& doc) {
  ASSERT_TRUE(doc.add_node("Number", {0, 0}));
  ASSERT_TRUE(doc.add_node("Number", {0, 100}));
  ASSERT_TRUE(doc.add_node("Add", {200, 50}));
  ASSERT_TRUE(doc.add_node("Slow", {400, 50}));
  ASSERT_TRUE(doc.set_param("Slow1", "milliseconds", std::int64_t{0}));
  ASSERT_TRUE(doc.connect_ports("Number1", "out", "Add1", "a"));
  ASSERT_TRUE(doc.connect_ports("Number2", "out", "Add1", "b"));
  ASSERT_TRUE(doc.connect_ports("Add1", "sum", "Slow1", "in"));
  ASSERT_TRUE(doc.set_param("Number2", "value", 2.5));
}

TEST(UiDocument, EveryCommandUndoesAndRedoesExactly) {
  GraphDocument doc(test_registry());
  build_chain(doc);
  EXPECT_EQ(evaluate_number(doc, "Slow1.out"), 3.5);
  expect_undoable(doc, [&] { return doc.add_node("Knobs", {10, 300}); });
  expect_undoable(doc, [&] { return doc.remove_nodes({"Add1"}); });  // a middle node
  expect_undoable(doc, [&] { return doc.remove_nodes({"Number1", "Slow1"}); });
  expect_undoable(doc, [&] { return doc.disconnect_port("Add1", "b"); });
  expect_undoable(doc,
                  [&] { return doc.connect_ports("Number2", "out", "Add1", "a"); });  // replaces
  expect_undoable(doc, [&] { return doc.move_nodes({{"Add1", {250, 75}}, {"Slow1", {500, 0}}}); });
  expect_undoable(doc, [&] { return doc.rename_node("Add1", "Sum"); });
  expect_undoable(doc, [&] { return doc.set_param("Number1", "value", 4.0); });
  expect_undoable(doc, [&] { return doc.set_enabled("Slow1", false); });
  expect_undoable(doc, [&] { return doc.paste(doc.copy({"Number1", "Add1"}), {30, 30}); });
  expect_undoable(doc, [&] { return doc.group({"Number2", "Add1"}); });
  expect_undoable(doc, [&] { return doc.expose_param("Number1", "value", "base_value"); });
  ASSERT_TRUE(doc.expose_param("Number1", "value", "base_value"));
  ASSERT_TRUE(doc.expose_param("Slow1", "milliseconds", "wait"));
  expect_undoable(doc, [&] { return doc.rename_exposed("base_value", "start"); });  // order kept
  expect_undoable(doc, [&] { return doc.unexpose_param("base_value"); });
  ASSERT_TRUE(doc.rename_exposed("base_value", "start"));
  EXPECT_EQ(doc.graph().exposed().front().name, "start");
  EXPECT_FALSE(doc.rename_exposed("start", "wait"));  // taken: refused, nothing changes
  EXPECT_FALSE(doc.unexpose_param("nothing"));
  EXPECT_EQ(evaluate_number(doc, "Slow1.out"), 3.5);
  // Unwinding the whole history gives the empty graph back.
  while (doc.undo_stack()->canUndo()) doc.undo_stack()->undo();
  EXPECT_TRUE(doc.graph().nodes().empty());
}

TEST(UiDocument, RefusedEditsChangeNothingAndSayWhy) {
  GraphDocument doc(test_registry());
  build_chain(doc);
  QSignalSpy failures(&doc, &GraphDocument::edit_failed);
  const State before = state_of(doc);
  const int count = doc.undo_stack()->count();
  EXPECT_FALSE(doc.connect_ports("Slow1", "out", "Add1", "a"));  // a cycle
  EXPECT_FALSE(doc.connect_ports("Number1", "out", "Nope", "a"));
  EXPECT_FALSE(doc.rename_node("Add1", "Number1"));
  EXPECT_FALSE(doc.rename_node("Add1", "bad.name"));
  EXPECT_FALSE(doc.set_param("Number1", "value", 1000.0));  // out of range
  EXPECT_FALSE(doc.set_param("Number1", "value", 1.0));     // unchanged
  EXPECT_FALSE(doc.set_enabled("Number1", false));          // no pass-through
  EXPECT_FALSE(doc.add_node("No Such Type", {0, 0}));
  EXPECT_FALSE(doc.paste("{ not json", {0, 0}));
  EXPECT_FALSE(doc.group({}));
  EXPECT_EQ(state_of(doc), before);
  EXPECT_EQ(doc.undo_stack()->count(), count);
  ASSERT_EQ(failures.count(), 10);
  EXPECT_NE(failures[0][0].toString().indexOf("cycle"), -1)
      << failures[0][0].toString().toStdString();
  EXPECT_NE(failures[4][0].toString().indexOf("Number1"), -1);
  EXPECT_NE(failures[8][0].toString().indexOf("<clipboard>"), -1);
}

TEST(UiDocument, SliderDragsMergeIntoOneUndoStep) {
  GraphDocument doc(test_registry());
  ASSERT_TRUE(doc.add_node("Number", {0, 0}));
  const int count = doc.undo_stack()->count();
  for (double v : {2.0, 3.0, 4.0}) ASSERT_TRUE(doc.set_param("Number1", "value", v, true));
  EXPECT_EQ(doc.undo_stack()->count(), count + 1);
  doc.undo_stack()->undo();
  EXPECT_EQ(std::get<double>(doc.graph().param(doc.graph().id("Number1"), "value")), 1.0);
}

TEST(UiDocument, CopyPasteJsonRoundTrips) {
  GraphDocument doc(test_registry());
  build_chain(doc);
  ASSERT_TRUE(doc.set_enabled("Slow1", false));
  const QString copied = doc.copy({"Number2", "Add1", "Slow1"});
  // Only the wires among the copied nodes travel.
  EXPECT_EQ(copied.count("\"from\""), 2) << copied.toStdString();

  GraphDocument other(test_registry());
  QStringList pasted;
  ASSERT_TRUE(other.paste(copied, {0, 0}, &pasted));
  EXPECT_EQ(pasted, (QStringList{"Number2", "Add1", "Slow1"}));
  EXPECT_EQ(other.copy(pasted), copied);  // byte-identical round trip
  EXPECT_FALSE(other.graph().enabled(other.graph().id("Slow1")));

  // Pasting into the same graph renames, offsets, and rewires the copies among themselves.
  ASSERT_TRUE(doc.paste(copied, {50, 20}, &pasted));
  EXPECT_EQ(pasted, (QStringList{"Number3", "Add2", "Slow2"}));
  const graph::Graph& g = doc.graph();
  EXPECT_EQ(g.source(g.plug("Add2.b")), g.plug("Number3.out"));
  EXPECT_FALSE(g.source(g.plug("Add2.a")).has_value());
  const auto original = *g.position(g.id("Add1")), copy = *g.position(g.id("Add2"));
  EXPECT_EQ(copy[0], original[0] + 50);
  EXPECT_EQ(copy[1], original[1] + 20);
}

TEST(UiDocument, GroupingKeepsResultsAndExposures) {
  GraphDocument doc(test_registry());
  build_chain(doc);
  doc.graph().expose("second", doc.graph().id("Number2"), "value");
  const double before = evaluate_number(doc, "Slow1.out");
  QString group;
  ASSERT_TRUE(doc.group({"Number2", "Add1"}, &group));
  EXPECT_EQ(group, "Group1");
  const graph::Graph& g = doc.graph();
  EXPECT_EQ(g.find("Add1"), graph::kNoNode);
  const auto node = g.node(g.id("Group1"));
  ASSERT_EQ(node->inputs().size(), 1u);   // from Number1.out
  ASSERT_EQ(node->outputs().size(), 1u);  // to Slow1.in
  EXPECT_EQ(node->inputs()[0].type, "Double");
  EXPECT_EQ(g.source(g.plug("Slow1.in"))->node, g.id("Group1"));
  EXPECT_EQ(evaluate_number(doc, "Slow1.out"), before);
  // The exposed parameter now drives the group, under the same public name.
  ASSERT_TRUE(doc.set_param("Group1", "second", 10.0));
  EXPECT_EQ(evaluate_number(doc, "Slow1.out"), 11.0);
  EXPECT_EQ(g.exposed().at(0).name, "second");
  // Groups copy and paste with their inner graph.
  QStringList pasted;
  ASSERT_TRUE(doc.paste(doc.copy({"Group1"}), {0, 200}, &pasted));
  ASSERT_TRUE(doc.connect_ports("Number1", "out", pasted[0], "Number1_out"));
  EXPECT_EQ(evaluate_number(doc, (pasted[0] + ".Add1_sum").toStdString()), 11.0);
}

TEST(UiDocument, GroupsAndUndoesOnTheSamplePreset) {
  GraphDocument doc(nodes::face_registry());
  doc.open(QString(FACEGRAPH_SOURCE_DIR) + "/samples/supplemental_retarget.json");
  const State before = state_of(doc);
  expect_undoable(doc, [&] { return doc.group({"Compare", "BaseSolve", "Sculpt"}); });
  expect_undoable(doc, [&] { return doc.remove_nodes({"Markers"}); });
  EXPECT_EQ(state_of(doc), before);
}

TEST(UiDocument, SaveOpenAndTheModifiedFlag) {
  TempFolder dir;
  GraphDocument doc(test_registry());
  QSignalSpy modified(&doc, &GraphDocument::modified_changed);
  EXPECT_FALSE(doc.is_modified());
  build_chain(doc);
  EXPECT_TRUE(doc.is_modified());
  const QString path = QString::fromStdString((dir / "chain.json").string());
  doc.save_as(path);
  EXPECT_FALSE(doc.is_modified());
  EXPECT_EQ(doc.file_path(), path);
  ASSERT_TRUE(doc.set_param("Number1", "value", 7.0));
  EXPECT_TRUE(doc.is_modified());
  doc.undo_stack()->undo();
  EXPECT_FALSE(doc.is_modified());  // back at the saved state
  EXPECT_GE(modified.count(), 3);

  GraphDocument reopened(test_registry());
  reopened.open(path);
  EXPECT_EQ(reopened.preset_text(), doc.preset_text());
  EXPECT_THROW(reopened.open(QString::fromStdString((dir / "missing.json").string())),
               std::exception);
  EXPECT_EQ(reopened.preset_text(), doc.preset_text());  // unchanged by the failed open
}

// Export-like nodes write relative paths under the document's output folder: out/ beside the
// preset by default, or the folder set (an undoable edit saved in the preset's ui section, kept
// relative when inside the preset's folder); an untitled document says it has none.
TEST(UiDocument, OutputsGoUnderTheDocumentsOutputFolder) {
  TempFolder dir;
  GraphDocument doc(test_registry());
  QString number, write;
  ASSERT_TRUE(doc.add_node("Number", {0, 0}, &number));
  ASSERT_TRUE(doc.add_node("Write", {220, 0}, &write));
  ASSERT_TRUE(doc.connect_ports(number, "out", write, "in"));
  EXPECT_EQ(doc.output_folder(), "");
  EXPECT_NE(doc.unplaced_outputs().indexOf("Write1 (path 'number.txt')"), -1)
      << doc.unplaced_outputs().toStdString();

  const QString preset = QString::fromStdString((dir / "shot" / "graph.json").string());
  std::filesystem::create_directories(dir / "shot");
  doc.save_as(preset);
  const std::filesystem::path shot = dir / "shot";
  EXPECT_EQ(doc.output_folder(), QString::fromStdString((shot / "out").string()));
  EXPECT_EQ(doc.unplaced_outputs(), "");
  const auto written = [&](const std::string& dotted) {
    graph::Evaluator evaluator(doc.graph(), doc.cache());
    const graph::EvalResult r = evaluator.evaluate(doc.graph().plug(dotted));
    EXPECT_TRUE(r.ok()) << r.error;
    return r.ok() ? *graph::value_if<std::string>(*r.value) : std::string();
  };
  EXPECT_EQ(written("Write1.path"), (shot / "out" / "number.txt").string());
  EXPECT_TRUE(std::filesystem::exists(shot / "out" / "number.txt"));

  expect_undoable(doc, [&] {
    return doc.set_output_folder(QString::fromStdString((shot / "renders").string()));
  });
  ASSERT_TRUE(doc.set_output_folder(QString::fromStdString((shot / "renders").string())));
  EXPECT_EQ(doc.output_folder_setting(), "renders");  // inside the preset's folder: relative
  EXPECT_NE(doc.preset_text().find("\"output_folder\": \"renders\""), std::string::npos);
  EXPECT_EQ(written("Write1.path"), (shot / "renders" / "number.txt").string());  // re-ran
  EXPECT_TRUE(std::filesystem::exists(shot / "renders" / "number.txt"));
  const QString elsewhere = QString::fromStdString((dir / "elsewhere").string());
  ASSERT_TRUE(doc.set_output_folder(elsewhere));
  EXPECT_EQ(doc.output_folder_setting(), elsewhere);  // outside it: absolute
  doc.undo_stack()->undo();
  doc.save();

  GraphDocument reopened(test_registry());
  reopened.open(preset);
  EXPECT_EQ(reopened.output_folder_setting(), "renders");
  EXPECT_EQ(reopened.output_folder(), QString::fromStdString((shot / "renders").string()));
  EXPECT_EQ(reopened.graph().output_dir(), (shot / "renders").string());
}

TEST(UiDocument, AutosaveRecoversAfterACrash) {
  TempFolder dir;
  qputenv("FACEGRAPH_EDITOR_RECOVERY_DIR", QByteArray::fromStdString((dir / "recovery").string()));
  const QString path = QString::fromStdString((dir / "chain.json").string());
  std::string edited;
  {
    auto* doc = new GraphDocument(test_registry());
    build_chain(*doc);
    doc->save_as(path);
    EXPECT_TRUE(pending_recovery(path).isEmpty());
    QSignalSpy autosaved(doc, &GraphDocument::autosaved);
    doc->set_autosave_interval(20);
    ASSERT_TRUE(doc->set_param("Number1", "value", 9.0));
    ASSERT_TRUE(autosaved.wait(5000));
    EXPECT_EQ(autosaved[0][0].toString(), recovery_file(path));
    edited = doc->preset_text();
    // The "crash": the document is never closed, its recovery file stays behind.
    doc->set_autosave_interval(0);
    doc->blockSignals(true);
  }
  ASSERT_FALSE(pending_recovery(path).isEmpty());
  GraphDocument restarted(test_registry());
  restarted.recover(path);
  EXPECT_EQ(restarted.preset_text(), edited);
  EXPECT_TRUE(restarted.is_modified());
  EXPECT_EQ(restarted.file_path(), path);
  EXPECT_EQ(evaluate_number(restarted, "Slow1.out"), 11.5);
  restarted.save();
  EXPECT_TRUE(pending_recovery(path).isEmpty());
  qunsetenv("FACEGRAPH_EDITOR_RECOVERY_DIR");
}

TEST(UiDocument, AnEditCancelsARunningEvaluation) {
  GraphDocument doc(test_registry());
  build_chain(doc);
  ASSERT_TRUE(doc.set_param("Slow1", "milliseconds", std::int64_t{20000}));
  const graph::NodeId slow = doc.graph().id("Slow1");
  bool running = false, done = false;
  double progress = 0;
  std::vector<graph::EvalResult> results;
  QObject::connect(&doc, &GraphDocument::state_changed, [&](quint64 id, int state) {
    if (id == slow && state == static_cast<int>(graph::NodeState::Computing)) running = true;
  });
  QObject::connect(&doc, &GraphDocument::progress_changed, [&](quint64 id, double fraction) {
    if (id == slow) progress = fraction;
  });
  doc.worker().submit(doc.shared_graph(), {doc.graph().plug("Slow1.out")},
                      [&](const std::vector<graph::EvalResult>& r) {
                        results = r;
                        done = true;
                      });
  EXPECT_TRUE(doc.worker().busy());
  ASSERT_TRUE(QTest::qWaitFor([&] { return running && progress > 0; }, 10000));
  ASSERT_TRUE(doc.set_param("Number1", "value", 5.0));  // the edit, on the GUI thread
  ASSERT_TRUE(QTest::qWaitFor([&] { return done; }, 10000));
  ASSERT_EQ(results.size(), 1u);
  EXPECT_TRUE(results[0].cancelled);
  EXPECT_FALSE(doc.worker().busy());
  EXPECT_EQ(doc.graph().state(slow), graph::NodeState::Dirty);
}

// --- inside groups ---

// Edits made while a group's graph is shown are undo steps like any other: undo restores the
// whole document exactly (also from the root, after going back up), and the group is dirtied
// and evaluates with the edit.
TEST(UiDocumentGroups, EditsInsideAGroupAreUndoableAndRecompute) {
  GraphDocument doc(test_registry());
  ASSERT_TRUE(doc.add_node("Number", {0, 0}));
  ASSERT_TRUE(doc.add_node("Add", {200, 0}));
  ASSERT_TRUE(doc.connect_ports("Number1", "out", "Add1", "a"));
  QString group, out, two;
  ASSERT_TRUE(doc.group({"Add1"}, &group));
  ASSERT_TRUE(doc.dive(group));
  ASSERT_TRUE(doc.add_node("Output", {400, 0}, &out));
  ASSERT_TRUE(doc.connect_ports("Add1", "sum", out, "value"));
  ASSERT_TRUE(doc.go_up());
  const std::string result = group.toStdString() + "." + out.toStdString();
  EXPECT_EQ(evaluate_number(doc, result), 1.0);

  ASSERT_TRUE(doc.dive(group));
  expect_undoable(doc, [&] { return doc.add_node("Number", {0, 200}); });
  ASSERT_TRUE(doc.add_node("Number", {0, 200}, &two));
  expect_undoable(doc, [&] { return doc.set_param(two, "value", 2.0); });
  ASSERT_TRUE(doc.set_param(two, "value", 2.0));
  expect_undoable(doc, [&] { return doc.connect_ports(two, "out", "Add1", "b"); });
  ASSERT_TRUE(doc.connect_ports(two, "out", "Add1", "b"));
  expect_undoable(doc, [&] { return doc.move_nodes({{two, QPointF(50, 250)}}); });
  expect_undoable(doc, [&] { return doc.rename_node(two, "Two"); });
  expect_undoable(doc, [&] { return doc.remove_nodes({two}); });
  EXPECT_TRUE(doc.undo_stack()->undoText().endsWith(" in " + group))
      << doc.undo_stack()->undoText().toStdString();
  ASSERT_TRUE(doc.go_up());
  EXPECT_EQ(doc.graph().state(doc.graph().id(group.toStdString())), graph::NodeState::Dirty);
  EXPECT_EQ(evaluate_number(doc, result), 3.0);
  doc.undo_stack()->undo();  // the wire into Add1.b, undone from the root
  EXPECT_TRUE(doc.view_path().isEmpty());
  EXPECT_EQ(evaluate_number(doc, result), 1.0);
  doc.undo_stack()->redo();
  EXPECT_EQ(evaluate_number(doc, result), 3.0);
}

// A parameter exposed by the group shows, inside, the group's value (set at the root, not yet
// evaluated), and an edit of it inside is undone back to that value.
TEST(UiDocumentGroups, ExposedParametersInsideShowAndRestoreTheGroupsValue) {
  GraphDocument doc(test_registry());
  ASSERT_TRUE(doc.add_node("Knobs", {0, 0}));
  QString group;
  ASSERT_TRUE(doc.group({"Knobs1"}, &group));
  ASSERT_TRUE(doc.dive(group));
  ASSERT_TRUE(doc.expose_param("Knobs1", "gain", "level"));
  ASSERT_TRUE(doc.go_up());
  const auto level = [&] {
    return doc.graph().param(doc.graph().id(group.toStdString()), "level");
  };
  ASSERT_TRUE(doc.set_param(group, "level", 1.5));
  ASSERT_TRUE(doc.dive(group));
  const graph::NodeId knobs = doc.view().id("Knobs1");
  EXPECT_EQ(doc.view_param(knobs, "gain"), graph::ParamValue(1.5));
  ASSERT_TRUE(doc.set_param("Knobs1", "gain", 0.7));
  EXPECT_EQ(level(), graph::ParamValue(0.7));
  doc.undo_stack()->undo();
  EXPECT_EQ(level(), graph::ParamValue(1.5));
  EXPECT_EQ(doc.view_param(doc.view().id("Knobs1"), "gain"), graph::ParamValue(1.5));
}

// Leaving the levels that are gone: undoing the group's creation while inside it shows the root.
TEST(UiDocumentGroups, UndoingTheGroupShownGoesToTheRoot) {
  GraphDocument doc(test_registry());
  build_chain(doc);
  QString group;
  ASSERT_TRUE(doc.group({"Add1", "Slow1"}, &group));
  ASSERT_TRUE(doc.dive(group));
  QSignalSpy changed(&doc, &GraphDocument::view_changed);
  doc.undo_stack()->undo();
  EXPECT_TRUE(doc.view_path().isEmpty());
  EXPECT_EQ(&doc.view(), &doc.graph());
  EXPECT_GE(changed.count(), 1);
  EXPECT_FALSE(doc.dive("Number1"));  // not a group
}

}  // namespace
}  // namespace fg::ui
