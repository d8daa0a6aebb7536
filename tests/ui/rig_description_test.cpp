// The attribute editor's Rig Description section on a real rig folder: selecting a Load Rig
// shows the rig's shapes, the file's relations and the effective ones; typing in the table,
// picking shapes for groups and pairs and the default-relations switch each write the file as one
// undo step; undo puts the file back byte for byte (or removes the file the edit created); Load
// Rig and what follows re-evaluate with the new description; refused edits and a bad file are
// named and change nothing.
#include <gtest/gtest.h>

#include <QApplication>
#include <QCheckBox>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTest>
#include <QTreeWidget>
#include <QUndoStack>
#include <algorithm>
#include <filesystem>
#include <optional>

#include "core/io/atomic_file.hpp"
#include "core/io/rig.hpp"
#include "core/io/rig_description.hpp"
#include "graph/evaluator.hpp"
#include "nodes/face_nodes.hpp"
#include "nodes/face_values.hpp"
#include "tests/support/temp_folder.hpp"
#include "tests/support/test_rigs.hpp"
#include "ui/attribute_editor.hpp"
#include "ui/graph_document.hpp"
#include "ui/rig_description_editor.hpp"
#include "ui/rig_description_model.hpp"

// Readable failures for QString values.
inline void PrintTo(const QString& s, std::ostream* os) {
  *os << '"' << s.toStdString() << '"';
}

namespace fg::ui {
namespace {

namespace fs = std::filesystem;
using Editor = RigDescriptionEditor;

// grid_rig's jawOpen, mouthSmile_L, browInnerUp plus ICT eye shapes, so defaults apply.
Rig eye_rig() {
  Rig rig = testing::grid_rig();
  double scale = 0.3;
  for (const char* name : {"eyeBlink_L", "eyeBlink_R", "eyeWide_L"}) {
    rig.add_shape_delta(name, rig.deltas[0] * scale, "eye_rig");
    scale += 0.1;
  }
  return rig;
}

std::optional<std::string> file_text(const fs::path& file) {
  if (!fs::exists(file)) return std::nullopt;
  return read_file(file);
}

class UiRigDescription : public ::testing::Test {
 protected:
  UiRigDescription() : editor(doc) {
    write_rig_obj_folder(dir / "rig", eye_rig());
    QString name;
    EXPECT_TRUE(doc.add_node(nodes::kLoadRig, {0, 0}, &name));
    rig_node = name.toStdString();
    EXPECT_TRUE(doc.set_param(name, "path", (dir / "rig").string()));
    EXPECT_TRUE(doc.add_node(nodes::kSubdivide, {200, 0}, &name));
    sub_node = name.toStdString();
    EXPECT_TRUE(doc.connect_ports(QString::fromStdString(rig_node), "rig", name, "rig"));
    EXPECT_TRUE(doc.set_param(name, "levels", std::int64_t{0}));
    editor.resize(600, 900);
    editor.show();
    editor.show_node(QString::fromStdString(rig_node));
  }
  Editor& section() {
    Editor* e = editor.rig_description_editor();
    EXPECT_NE(e, nullptr);
    return *e;
  }
  int row_of(const char* shape) {
    const auto& names = editor.rig_description_model().shape_names();
    return static_cast<int>(std::find(names.begin(), names.end(), shape) - names.begin());
  }
  // Clicks a cell of `table`, opens its editor with F2, types `text` and presses Enter, as a
  // user does.
  void type_into_cell(QTableWidget* table, int row, int column, const QString& text) {
    settle();  // no closed editor left over
    QTableWidgetItem* item = table->item(row, column);
    ASSERT_NE(item, nullptr);
    table->scrollToItem(item);
    QTest::mouseClick(table->viewport(), Qt::LeftButton, {}, table->visualItemRect(item).center());
    ASSERT_EQ(table->currentItem(), item);
    QTest::keyClick(table, Qt::Key_F2);
    const QList<QLineEdit*> editors = table->viewport()->findChildren<QLineEdit*>();
    ASSERT_EQ(editors.size(), 1) << "no cell editor opened";
    QLineEdit* line = editors.front();
    line->selectAll();
    QTest::keyClicks(line, text);
    QTest::keyClick(line, Qt::Key_Return);
    settle();
  }
  // Runs the queued view refresh (the cell editor closing may post it late), and deletes closed
  // cell editors.
  static void settle() {
    QCoreApplication::processEvents();
    QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
    QCoreApplication::processEvents();
  }
  // Evaluates the node downstream of Load Rig and gives its rig's description.
  RigDescription downstream_description() {
    graph::Evaluator evaluator(doc.graph(), doc.cache());
    const graph::EvalResult r = evaluator.evaluate(doc.graph().plug(sub_node + ".rig"));
    EXPECT_TRUE(r.ok()) << r.error;
    return r.ok() ? graph::value_if<Rig>(*r.value)->description : RigDescription{};
  }
  graph::NodeState state(const std::string& node) const {
    return doc.graph().state(doc.graph().id(node));
  }
  QStringList effective_texts(int section_index) {
    QStringList out;
    const QTreeWidgetItem* top = section().effective_tree()->topLevelItem(section_index);
    for (int i = 0; top && i < top->childCount(); ++i)
      out.push_back(top->child(i)->text(0) + " | " + top->child(i)->text(1));
    return out;
  }
  RigDescription on_disk() { return read_rig_description(file, eye_rig().shape_names); }

  testing::TempFolder dir;
  fs::path file = dir / "rig" / "rig.json";
  GraphDocument doc{nodes::face_registry()};
  AttributeEditor editor;
  std::string rig_node, sub_node;
};

TEST_F(UiRigDescription, ShowsTheShapesTheFileAndTheEffectiveRelations) {
  Editor& e = section();
  EXPECT_EQ(e.shapes_table()->rowCount(), 6);
  EXPECT_EQ(e.shapes_table()->item(row_of("jawOpen"), Editor::kShape)->text(), "jawOpen");
  EXPECT_EQ(e.shapes_table()->item(row_of("jawOpen"), Editor::kMax)->text(), "1");
  EXPECT_NE(e.file_label()->text().indexOf("rig.json"), -1);
  EXPECT_NE(e.file_label()->text().indexOf("not written yet"), -1);
  EXPECT_TRUE(e.default_relations_check()->isChecked());
  EXPECT_TRUE(e.shapes_table()->isEnabled());
  // No file yet: the effective relations are the defaults, resolved for this rig's names.
  EXPECT_EQ(effective_texts(0),
            QStringList{QString::fromUtf8("eyeBlink_L \u00b7 eyeWide_L | default")});
  EXPECT_EQ(effective_texts(1),
            QStringList{QString::fromUtf8("eyeBlink_L \u2194 eyeBlink_R | default")});

  // Another node type has no section.
  QString other;
  ASSERT_TRUE(doc.add_node(nodes::kLoadMesh, {0, 200}, &other));
  editor.show_node(other);
  EXPECT_EQ(editor.rig_description_editor(), nullptr);
}

TEST_F(UiRigDescription, TypingALimitWritesTheFileUndoRestoresItAndDownstreamFollows) {
  EXPECT_EQ(downstream_description(), RigDescription{});
  const auto cooks = doc.graph().cook_stats(doc.graph().id(rig_node)).cooks;
  const int steps = doc.undo_stack()->count();
  ASSERT_FALSE(fs::exists(file));

  type_into_cell(section().shapes_table(), row_of("jawOpen"), Editor::kMax, "1.4");
  ASSERT_TRUE(fs::exists(file));
  RigDescription expected;
  expected.shapes["jawOpen"].max = 1.4;
  EXPECT_EQ(on_disk(), expected);
  EXPECT_EQ(doc.undo_stack()->count(), steps + 1);
  EXPECT_EQ(doc.undo_stack()->undoText(), "Rig description: limits of jawOpen");
  EXPECT_EQ(section().shapes_table()->item(row_of("jawOpen"), Editor::kMax)->text(), "1.4");
  EXPECT_EQ(state(rig_node), graph::NodeState::Dirty);
  EXPECT_EQ(state(sub_node), graph::NodeState::Dirty);
  EXPECT_EQ(downstream_description(), expected);
  EXPECT_EQ(doc.graph().cook_stats(doc.graph().id(rig_node)).cooks, cooks + 1);

  // The next edit's undo gives back the first file byte for byte.
  const std::string first = read_file(file);
  section().shapes_table()->setCurrentCell(row_of("browInnerUp"), Editor::kActive);
  QTest::keyClick(section().shapes_table(), Qt::Key_Space);
  settle();
  expected.inactive = {"browInnerUp"};
  EXPECT_EQ(on_disk(), expected);
  EXPECT_EQ(downstream_description(), expected);
  EXPECT_EQ(effective_texts(3), QStringList{"browInnerUp | file"});

  doc.undo_stack()->undo();
  settle();
  EXPECT_EQ(file_text(file), first);
  EXPECT_EQ(section().shapes_table()->item(row_of("browInnerUp"), Editor::kActive)->checkState(),
            Qt::Checked);
  EXPECT_EQ(state(sub_node), graph::NodeState::Dirty);
  expected.inactive.clear();
  EXPECT_EQ(downstream_description(), expected);

  doc.undo_stack()->undo();  // the edit that created the file removes it
  settle();
  EXPECT_FALSE(fs::exists(file));
  EXPECT_EQ(downstream_description(), RigDescription{});
  EXPECT_EQ(section().shapes_table()->item(row_of("jawOpen"), Editor::kMax)->text(), "1");

  doc.undo_stack()->redo();
  settle();
  EXPECT_EQ(file_text(file), first);
  expected.shapes["jawOpen"].max = 1.4;
  EXPECT_EQ(downstream_description(), expected);
}

TEST_F(UiRigDescription, RefusedEditsNameTheFileAndChangeNothing) {
  QSignalSpy failed(&doc, &GraphDocument::edit_failed);
  const int steps = doc.undo_stack()->count();
  type_into_cell(section().shapes_table(), row_of("jawOpen"), Editor::kMin, "2");
  ASSERT_EQ(failed.count(), 1);
  const QString message = failed.at(0).at(0).toString();
  EXPECT_NE(message.indexOf(QString::fromStdString(file.string())), -1) << message.toStdString();
  EXPECT_NE(message.indexOf("jawOpen"), -1) << message.toStdString();
  EXPECT_NE(message.indexOf("above max"), -1) << message.toStdString();
  EXPECT_FALSE(fs::exists(file));
  EXPECT_EQ(doc.undo_stack()->count(), steps);
  EXPECT_EQ(section().shapes_table()->item(row_of("jawOpen"), Editor::kMin)->text(), "0");

  type_into_cell(section().shapes_table(), row_of("jawOpen"), Editor::kMultiplier, "0");
  EXPECT_EQ(failed.count(), 2);
  EXPECT_NE(failed.at(1).at(0).toString().indexOf("multiplier"), -1);
  EXPECT_FALSE(fs::exists(file));
  EXPECT_EQ(doc.undo_stack()->count(), steps);
}

// The file changed on disk after an edit (another tool, a text editor): undo keeps those bytes,
// names the file, and drops the edit, whose inverse no longer applies. An edit made on top of
// the changed file undoes back to it.
TEST_F(UiRigDescription, UndoKeepsAFileChangedOnDiskSinceTheEdit) {
  QSignalSpy failed(&doc, &GraphDocument::edit_failed);
  const int steps = doc.undo_stack()->count();
  type_into_cell(section().shapes_table(), row_of("jawOpen"), Editor::kMax, "1.4");
  ASSERT_EQ(doc.undo_stack()->count(), steps + 1);
  const std::string theirs = "{\"shapes\": {\"jawOpen\": {\"max\": 1.2}}}\n";
  write_file_atomically(file, theirs);

  doc.undo_stack()->undo();
  settle();
  EXPECT_EQ(file_text(file), theirs);
  ASSERT_EQ(failed.count(), 1);
  const QString message = failed.at(0).at(0).toString();
  EXPECT_NE(message.indexOf(QString::fromStdString(file.string())), -1) << message.toStdString();
  EXPECT_NE(message.indexOf("changed on disk"), -1) << message.toStdString();
  EXPECT_EQ(doc.undo_stack()->count(), steps);  // the edit left the history
  EXPECT_FALSE(doc.undo_stack()->canRedo());

  type_into_cell(section().shapes_table(), row_of("jawOpen"), Editor::kMax, "1.5");
  EXPECT_EQ(on_disk().shapes.at("jawOpen").max, 1.5);
  doc.undo_stack()->undo();
  settle();
  EXPECT_EQ(file_text(file), theirs);
  EXPECT_EQ(failed.count(), 1);
}

// A description edit is written at once: the preset is still as saved, so the document is not
// modified (no prompt to save on close), though the edit is undoable. A preset edit still is.
TEST_F(UiRigDescription, AFileEditLeavesThePresetUnmodified) {
  QSignalSpy modified(&doc, &GraphDocument::modified_changed);
  doc.save_as(QString::fromStdString((dir / "graph.json").string()));
  ASSERT_FALSE(doc.is_modified());
  const int signals_before = modified.count();
  type_into_cell(section().shapes_table(), row_of("jawOpen"), Editor::kMax, "1.4");
  ASSERT_TRUE(doc.undo_stack()->canUndo());
  EXPECT_FALSE(doc.is_modified());
  EXPECT_EQ(modified.count(), signals_before);
  EXPECT_TRUE(doc.set_param(QString::fromStdString(sub_node), "levels", std::int64_t{1}));
  EXPECT_TRUE(doc.is_modified());
  ASSERT_EQ(modified.count(), signals_before + 1);
  EXPECT_TRUE(modified.last().at(0).toBool());
  doc.undo_stack()->undo();  // the preset edit: as saved again
  EXPECT_FALSE(doc.is_modified());
  doc.undo_stack()->undo();  // the file edit
  settle();
  EXPECT_FALSE(doc.is_modified());
  EXPECT_FALSE(fs::exists(file));
}

TEST_F(UiRigDescription, GroupsPairsAndTheDefaultsSwitchAreUndoableFileEdits) {
  QStringList picked;
  int minimum = -1, maximum = -1;
  editor.set_shape_picker([&](const QString&, const QStringList& shapes, const QStringList&,
                              int min_count, int max_count) {
    EXPECT_EQ(shapes.size(), 6);  // offered the rig's shapes
    minimum = min_count;
    maximum = max_count;
    return picked;
  });
  Editor& e = section();
  e.tabs()->setCurrentIndex(1);  // Exclusive
  picked = {"jawOpen", "browInnerUp"};
  QTest::mouseClick(e.add_exclusive_button(), Qt::LeftButton);
  settle();
  EXPECT_EQ(minimum, 2);
  EXPECT_EQ(maximum, 0);
  EXPECT_EQ(on_disk().exclusive,
            (std::vector<std::vector<std::string>>{{"jawOpen", "browInnerUp"}}));
  ASSERT_EQ(e.exclusive_list()->count(), 1);
  EXPECT_EQ(e.exclusive_list()->item(0)->text(), QString::fromUtf8("jawOpen \u00b7 browInnerUp"));
  EXPECT_EQ(effective_texts(0).front(), QString::fromUtf8("browInnerUp \u00b7 jawOpen | file"));

  e.tabs()->setCurrentIndex(2);  // Symmetry
  picked = {"eyeBlink_L", "eyeWide_L"};
  QTest::mouseClick(e.add_symmetry_button(), Qt::LeftButton);
  settle();
  EXPECT_EQ(maximum, 2);
  ASSERT_EQ(on_disk().symmetry.size(), 1u);
  EXPECT_EQ(on_disk().symmetry[0], (SymmetryPair{"eyeBlink_L", "eyeWide_L", 1.0}));
  type_into_cell(e.symmetry_table(), 0, 2, "2.5");
  EXPECT_EQ(on_disk().symmetry[0].weight, 2.5);

  QTest::keyClick(e.default_relations_check(), Qt::Key_Space);
  settle();
  EXPECT_FALSE(on_disk().default_relations);
  EXPECT_FALSE(section().default_relations_check()->isChecked());
  // Only the file's relations are left in force.
  EXPECT_EQ(effective_texts(0),
            QStringList{QString::fromUtf8("browInnerUp \u00b7 jawOpen | file")});
  EXPECT_EQ(effective_texts(1),
            QStringList{QString::fromUtf8("eyeBlink_L \u2194 eyeWide_L | file")});
  EXPECT_FALSE(downstream_description().default_relations);

  const std::string before_remove = read_file(file);
  e.tabs()->setCurrentIndex(1);
  e.exclusive_list()->setCurrentRow(0);
  QTest::mouseClick(section().remove_exclusive_button(), Qt::LeftButton);
  settle();
  EXPECT_TRUE(on_disk().exclusive.empty());
  doc.undo_stack()->undo();
  settle();
  EXPECT_EQ(file_text(file), before_remove);
  EXPECT_EQ(section().exclusive_list()->count(), 1);

  // Every step undoes back to no file at all.
  while (doc.undo_stack()->undoText().startsWith("Rig description")) doc.undo_stack()->undo();
  settle();
  EXPECT_FALSE(fs::exists(file));
  EXPECT_TRUE(section().default_relations_check()->isChecked());
}

TEST_F(UiRigDescription, ABadFileIsNamedAndNeverOverwritten) {
  write_file_atomically(file, std::string("{\"shapes\": {\"noSuchShape\": {\"max\": 2}}}"));
  const std::string bad = read_file(file);
  editor.rig_description_model().reload();
  settle();
  Editor& e = section();
  EXPECT_TRUE(e.error_label()->isVisibleTo(&editor));
  EXPECT_NE(e.error_label()->text().indexOf(QString::fromStdString(file.string())), -1);
  EXPECT_NE(e.error_label()->text().indexOf("noSuchShape"), -1);
  EXPECT_FALSE(e.shapes_table()->isEnabled());
  EXPECT_EQ(e.shapes_table()->rowCount(), 6);  // the shapes still list
  QSignalSpy failed(&doc, &GraphDocument::edit_failed);
  EXPECT_FALSE(editor.rig_description_model().set_limit("jawOpen", {0, 2, 1, 0}));
  EXPECT_EQ(failed.count(), 1);
  EXPECT_EQ(read_file(file), bad);

  write_file_atomically(file, std::string("{\"inactive\": [\"jawOpen\"]}\n"));
  QPushButton* reload = nullptr;
  for (QPushButton* b : section().findChildren<QPushButton*>())
    if (b->text() == "Reload") reload = b;
  ASSERT_NE(reload, nullptr);
  QTest::mouseClick(reload, Qt::LeftButton);
  settle();
  EXPECT_FALSE(section().error_label()->isVisibleTo(&editor));
  EXPECT_TRUE(section().shapes_table()->isEnabled());
  EXPECT_EQ(section().shapes_table()->item(row_of("jawOpen"), Editor::kActive)->checkState(),
            Qt::Unchecked);
}

}  // namespace
}  // namespace fg::ui
