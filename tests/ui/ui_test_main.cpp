// main() of every editor test: GoogleTest inside a QApplication. Listing the tests (CTest's
// discovery) creates no QApplication, so it needs no display.
#include <gtest/gtest.h>

#include <QApplication>

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (GTEST_FLAG_GET(list_tests)) return RUN_ALL_TESTS();
  QApplication app(argc, argv);
  QApplication::setApplicationName("facegraph-editor-tests");
  return RUN_ALL_TESTS();
}
