// The inspector's charts share a dock with the viewport: small fonts keep their axes readable.
#pragma once

#include <initializer_list>

class QAbstractSeries;
class QChart;
class QChartView;

namespace fg::ui {

// A new chart on `view` holding `series` with default axes, compact fonts, the legend below and
// tight margins: the look both inspector charts share. Returns the chart (owned by the view).
QChart* install_chart(QChartView* view, std::initializer_list<QAbstractSeries*> series);

// Smaller title, legend and axis fonts for `chart` (call after its axes exist).
void compact_fonts(QChart* chart);

}  // namespace fg::ui
