#include "ui/views/chart_style.hpp"

#include <QAbstractAxis>
#include <QChart>
#include <QLegend>
#include <algorithm>

namespace fg::ui {

void compact_fonts(QChart* chart) {
  QFont font = chart->font();
  font.setPointSizeF(std::max(font.pointSizeF() - 1.5, 7.0));
  chart->setTitleFont(font);
  chart->legend()->setFont(font);
  for (QAbstractAxis* axis : chart->axes()) {
    axis->setLabelsFont(font);
    axis->setTitleFont(font);
  }
}

}  // namespace fg::ui
