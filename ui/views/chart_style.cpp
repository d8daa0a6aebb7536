#include "ui/views/chart_style.hpp"

#include <QAbstractAxis>
#include <QAbstractSeries>
#include <QChart>
#include <QChartView>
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

QChart* install_chart(QChartView* view, std::initializer_list<QAbstractSeries*> series) {
  auto* chart = new QChart;
  for (QAbstractSeries* s : series) chart->addSeries(s);
  chart->createDefaultAxes();
  compact_fonts(chart);
  chart->legend()->setAlignment(Qt::AlignBottom);
  chart->setMargins(QMargins(4, 4, 4, 4));
  view->setChart(chart);
  view->setRenderHint(QPainter::Antialiasing);
  view->setMinimumSize(240, 150);
  return chart;
}

}  // namespace fg::ui
