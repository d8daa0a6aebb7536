// The attribute editor: one widget per parameter spec (ranges, sliders, enums, paths, doubles,
// doc tooltips, exposed marks), each driving an undoable document edit, and following the model.
#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QContextMenuEvent>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QSignalSpy>
#include <QSlider>
#include <QSpinBox>
#include <QTest>
#include <QToolButton>
#include <QUndoStack>
#include <memory>

#include "test_nodes.hpp"
#include "ui/attribute_editor.hpp"
#include "ui/graph_document.hpp"

namespace fg::ui {
namespace {

using ui::testing::test_registry;

class UiAttributeEditor : public ::testing::Test {
 protected:
  UiAttributeEditor() : editor(doc) {
    EXPECT_TRUE(doc.add_node("Knobs", {0, 0}));
    editor.resize(400, 600);
    editor.show();
    editor.show_node("Knobs1");
  }
  graph::ParamValue param(const char* name) const {
    return doc.graph().param(doc.graph().id("Knobs1"), name);
  }
  const AttributeEditor::Row& row(const char* name) {
    const AttributeEditor::Row* r = editor.row(name);
    EXPECT_NE(r, nullptr) << name;
    return *r;
  }
  // Types into a line edit (or a spin box's) like a user and presses Enter.
  void type_into(QLineEdit* line, const QString& text) {
    line->setFocus();
    line->selectAll();
    QTest::keyClicks(line, text);
    QTest::keyClick(line, Qt::Key_Return);
  }

  GraphDocument doc{test_registry()};
  AttributeEditor editor;
};

TEST_F(UiAttributeEditor, BuildsOneWidgetPerSpec) {
  EXPECT_NE(row("flag").check, nullptr);
  ASSERT_NE(row("count").int_spin, nullptr);
  EXPECT_EQ(row("count").int_spin->minimum(), 0);
  EXPECT_EQ(row("count").int_spin->maximum(), 10);
  EXPECT_EQ(row("count").int_spin->value(), 3);
  ASSERT_NE(row("count").slider, nullptr);
  ASSERT_NE(row("gain").double_spin, nullptr);
  EXPECT_EQ(row("gain").double_spin->maximum(), 2.0);
  EXPECT_EQ(row("gain").double_spin->value(), 0.5);
  ASSERT_NE(row("gain").slider, nullptr);
  EXPECT_EQ(row("free").slider, nullptr);  // no range, no slider
  ASSERT_NE(row("mode").combo, nullptr);
  EXPECT_EQ(row("mode").combo->count(), 3);
  EXPECT_EQ(row("mode").combo->currentText(), "auto");
  EXPECT_EQ(row("label").line->text(), "hello");
  EXPECT_EQ(row("file").line->text(), "in.obj");
  EXPECT_NE(row("file").browse, nullptr);
  EXPECT_EQ(row("colour").line->text(), "0.1, 0.2, 0.3");
  EXPECT_NE(row("gain").label->toolTip().indexOf("how much"), -1);
  EXPECT_NE(row("gain").label->toolTip().indexOf("range 0 .. 2"), -1);
  EXPECT_TRUE(row("gain").exposed_as.isEmpty());
  EXPECT_FALSE(editor.enabled_check()->isEnabled());  // Knobs has no pass-through
}

TEST_F(UiAttributeEditor, EveryWidgetMakesAnUndoableEdit) {
  QUndoStack* undo = doc.undo_stack();
  row("flag").check->setFocus();
  QTest::keyClick(row("flag").check, Qt::Key_Space);
  EXPECT_EQ(param("flag"), graph::ParamValue(true));
  type_into(row("count").int_spin->findChild<QLineEdit*>(), "7");
  EXPECT_EQ(param("count"), graph::ParamValue(std::int64_t{7}));
  EXPECT_EQ(row("count").slider->value(), 7);
  type_into(row("gain").double_spin->findChild<QLineEdit*>(), "1.5");
  EXPECT_EQ(param("gain"), graph::ParamValue(1.5));
  EXPECT_EQ(row("gain").slider->value(), 750);
  row("mode").combo->setCurrentIndex(0);
  EXPECT_EQ(param("mode"), graph::ParamValue(std::string("fast")));
  type_into(row("label").line, "world");
  EXPECT_EQ(param("label"), graph::ParamValue(std::string("world")));
  type_into(row("colour").line, "1, 2.5, 3");
  EXPECT_EQ(param("colour"), graph::ParamValue(std::vector<double>{1, 2.5, 3}));
  EXPECT_EQ(undo->count(), 7);  // the add and six edits
  // Undo walks back through each, and the widgets follow the model.
  for (int i = 0; i < 6; ++i) undo->undo();
  EXPECT_FALSE(row("flag").check->isChecked());
  EXPECT_EQ(row("count").int_spin->value(), 3);
  EXPECT_EQ(row("gain").double_spin->value(), 0.5);
  EXPECT_EQ(row("mode").combo->currentText(), "auto");
  EXPECT_EQ(row("label").line->text(), "hello");
  EXPECT_EQ(row("colour").line->text(), "0.1, 0.2, 0.3");
  EXPECT_EQ(param("gain"), graph::ParamValue(0.5));
}

// Numbers show as typed, the shortest text that reads back as the value: 0.1, not 0.100000 or
// 0.10000000000000001; and every digit typed is kept.
TEST_F(UiAttributeEditor, NumbersShowAsTyped) {
  QLineEdit* gain = row("gain").double_spin->findChild<QLineEdit*>();
  EXPECT_EQ(gain->text(), "0.5");
  QLineEdit* free = row("free").double_spin->findChild<QLineEdit*>();
  for (const auto& [typed, value] : {std::pair<QString, double>{"0.1", 0.1},
                                     {"1e-07", 1e-7},
                                     {"0.123456789012345", 0.123456789012345},
                                     {"-2500", -2500.0}}) {
    type_into(free, typed);
    EXPECT_EQ(param("free"), graph::ParamValue(value)) << typed.toStdString();
    EXPECT_EQ(free->text(), typed);
  }
  // The arrow key steps from the value as typed.
  type_into(gain, "0.1");
  QTest::keyClick(gain, Qt::Key_Up);
  EXPECT_EQ(gain->text(), "0.12");
  EXPECT_NE(row("gain").label->toolTip().indexOf("range 0 .. 2"), -1);
}

TEST_F(UiAttributeEditor, SliderDragIsOneUndoStep) {
  QSlider* slider = row("gain").slider;
  const int index = doc.undo_stack()->index();
  slider->setSliderDown(true);
  for (int position : {100, 300, 500}) slider->setValue(position);
  slider->setSliderDown(false);
  EXPECT_EQ(param("gain"), graph::ParamValue(1.0));
  EXPECT_EQ(row("gain").double_spin->value(), 1.0);
  EXPECT_EQ(doc.undo_stack()->index(), index + 1);
  doc.undo_stack()->undo();
  EXPECT_EQ(param("gain"), graph::ParamValue(0.5));
  EXPECT_EQ(slider->value(), 250);
}

TEST_F(UiAttributeEditor, BadTextIsRefusedAndReverted) {
  QSignalSpy failures(&doc, &GraphDocument::edit_failed);
  type_into(row("colour").line, "1, x");
  EXPECT_EQ(failures.count(), 1);
  EXPECT_NE(failures[0][0].toString().indexOf("colour"), -1);
  EXPECT_EQ(row("colour").line->text(), "0.1, 0.2, 0.3");
  EXPECT_EQ(doc.undo_stack()->count(), 1);
}

TEST_F(UiAttributeEditor, PathsComeFromTheFileDialog) {
  bool asked_folder = true;
  editor.set_path_chooser([&](const graph::ParamSpec& spec, const QString& current, bool folder) {
    EXPECT_EQ(spec.ui_hint, "file:*.obj");
    EXPECT_EQ(current, "in.obj");
    asked_folder = folder;
    return QString("/data/face.obj");
  });
  QTest::mouseClick(row("file").browse, Qt::LeftButton);
  EXPECT_FALSE(asked_folder);
  EXPECT_EQ(param("file"), graph::ParamValue(std::string("/data/face.obj")));
  EXPECT_EQ(row("file").line->text(), "/data/face.obj");
  doc.undo_stack()->undo();
  EXPECT_EQ(row("file").line->text(), "in.obj");
}

TEST_F(UiAttributeEditor, ExposedParametersAreMarked) {
  doc.graph().expose("knob_gain", doc.graph().id("Knobs1"), "gain");
  editor.show_node("Knobs1");
  EXPECT_EQ(row("gain").exposed_as, "knob_gain");
  EXPECT_TRUE(row("gain").label->text().startsWith(QString::fromUtf8("\u25C6")));
  EXPECT_NE(row("gain").label->toolTip().indexOf("exposed as 'knob_gain'"), -1);
  EXPECT_TRUE(row("count").exposed_as.isEmpty());
}

// A label's right-click menu promotes the parameter, renames its public name and un-promotes it,
// each one undo step; the label follows.
TEST_F(UiAttributeEditor, LabelMenusExposeRenameAndUnexpose) {
  QString answer = "knob_gain";
  editor.set_name_prompt([&](const QString&, const QString& current) {
    EXPECT_FALSE(current.isEmpty());
    return answer;
  });
  const auto trigger = [&](const char* param, const QString& text) {
    std::unique_ptr<QMenu> menu(editor.parameter_menu(param));
    for (QAction* a : menu->actions())
      if (a->text() == text) return a->trigger(), true;
    return false;
  };
  // A real right-click on the label pops its menu up.
  QLabel* label = row("gain").label;
  QContextMenuEvent click(QContextMenuEvent::Mouse, QPoint(2, 2), label->mapToGlobal(QPoint(2, 2)));
  QApplication::sendEvent(label, &click);
  auto* popup = qobject_cast<QMenu*>(QApplication::activePopupWidget());
  ASSERT_NE(popup, nullptr);
  EXPECT_EQ(popup->actions().value(0)->text(), "Expose...");
  popup->close();

  ASSERT_TRUE(trigger("gain", "Expose..."));
  ASSERT_EQ(doc.graph().exposed().size(), 1u);
  EXPECT_EQ(doc.graph().exposed()[0].name, "knob_gain");
  EXPECT_EQ(row("gain").exposed_as, "knob_gain");
  answer = "gain_of_knobs";
  ASSERT_TRUE(trigger("gain", "Rename Exposed Name..."));
  EXPECT_EQ(doc.graph().exposed()[0].name, "gain_of_knobs");
  EXPECT_EQ(row("gain").exposed_as, "gain_of_knobs");
  ASSERT_TRUE(trigger("gain", "Unexpose"));
  EXPECT_TRUE(doc.graph().exposed().empty());
  EXPECT_TRUE(row("gain").exposed_as.isEmpty());
  doc.undo_stack()->undo();
  EXPECT_EQ(row("gain").exposed_as, "gain_of_knobs");
  doc.undo_stack()->undo();
  EXPECT_EQ(row("gain").exposed_as, "knob_gain");
  doc.undo_stack()->undo();
  EXPECT_TRUE(doc.graph().exposed().empty());
  EXPECT_TRUE(row("gain").exposed_as.isEmpty());
  // A clash is refused with the engine's reason.
  doc.graph().expose("taken", doc.graph().id("Knobs1"), "count");
  editor.show_node("Knobs1");
  answer = "taken";
  QSignalSpy failures(&doc, &GraphDocument::edit_failed);
  ASSERT_TRUE(trigger("gain", "Expose..."));
  ASSERT_EQ(failures.count(), 1);
  EXPECT_NE(failures[0][0].toString().indexOf("already exists"), -1);
}

TEST_F(UiAttributeEditor, RenamesAndBypassesTheNode) {
  ASSERT_TRUE(doc.add_node("Slow", {0, 200}));
  editor.show_node("Slow1");
  type_into(editor.name_edit(), "Wait");
  EXPECT_NE(doc.graph().find("Wait"), graph::kNoNode);
  EXPECT_EQ(editor.node(), "Wait");
  ASSERT_TRUE(editor.enabled_check()->isEnabled());
  editor.enabled_check()->setFocus();
  QTest::keyClick(editor.enabled_check(), Qt::Key_Space);
  EXPECT_FALSE(doc.graph().enabled(doc.graph().id("Wait")));
  doc.undo_stack()->undo();
  EXPECT_TRUE(editor.enabled_check()->isChecked());
  doc.undo_stack()->undo();
  EXPECT_EQ(editor.node(), "Slow1");
  EXPECT_EQ(editor.name_edit()->text(), "Slow1");
  // Removing the node empties the editor.
  ASSERT_TRUE(doc.remove_nodes({"Slow1"}));
  EXPECT_TRUE(editor.node().isEmpty());
}

}  // namespace
}  // namespace fg::ui
