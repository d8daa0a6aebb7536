#include "ui/views/error_plot_widget.hpp"

#include <QChart>
#include <QChartView>
#include <QLineSeries>
#include <QMouseEvent>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>
#include <cmath>

#include "ui/views/chart_style.hpp"

namespace fg::ui {

namespace {

QLineSeries* curve(const QString& name, QColor color, Qt::PenStyle style) {
  auto* series = new QLineSeries;
  series->setName(name);
  QPen pen(color);
  pen.setWidthF(2);
  pen.setStyle(style);
  series->setPen(pen);
  return series;
}

void fill(QLineSeries* series, const std::vector<QPointF>& points) {
  series->replace(QList<QPointF>(points.begin(), points.end()));
}

}  // namespace

ErrorCurves error_curves(const RetargetResult& result) {
  ErrorCurves out;
  const bool held_out = std::any_of(result.frames.begin(), result.frames.end(),
                                    [](const FrameReport& f) { return f.held_out_final > 0; });
  for (const FrameReport& frame : result.frames) {
    const double x = frame.frame_number;
    out.marker_base.emplace_back(x, frame.marker_base.rms);
    out.marker_final.emplace_back(x, frame.marker_final.rms);
    if (held_out) {
      out.held_out_base.emplace_back(x, frame.held_out_base);
      out.held_out_final.emplace_back(x, frame.held_out_final);
    }
    if (frame.surface_base) out.surface_base.emplace_back(x, frame.surface_base->rms);
    if (frame.surface_final) out.surface_final.emplace_back(x, frame.surface_final->rms);
  }
  return out;
}

ErrorPlotWidget::ErrorPlotWidget(QWidget* parent)
    : QWidget(parent),
      view_(new QChartView(this)),
      marker_base_(curve(tr("markers, base"), QColor(220, 80, 40), Qt::SolidLine)),
      marker_final_(curve(tr("markers, supplemental"), QColor(40, 110, 220), Qt::SolidLine)),
      held_out_base_(curve(tr("held-out markers, base"), QColor(220, 80, 40), Qt::DashDotLine)),
      held_out_final_(
          curve(tr("held-out markers, supplemental"), QColor(40, 110, 220), Qt::DashDotLine)),
      surface_base_(curve(tr("surface, base"), QColor(220, 80, 40), Qt::DashLine)),
      surface_final_(curve(tr("surface, supplemental"), QColor(40, 110, 220), Qt::DashLine)),
      cursor_(curve(tr("frame"), QColor(90, 90, 90), Qt::DotLine)) {
  install_chart(view_, {marker_base_, marker_final_, held_out_base_, held_out_final_, surface_base_,
                        surface_final_, cursor_});
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(view_);
  view_->viewport()->installEventFilter(this);
}

int ErrorPlotWidget::frame_at(QPoint pos) const {
  if (!report_ || report_->result.frames.empty()) return -1;
  QChart* chart = view_->chart();
  const QPointF in_chart = chart->mapFromScene(view_->mapToScene(pos));
  if (!chart->plotArea().contains(in_chart)) return -1;
  const double x = chart->mapToValue(in_chart, marker_base_).x();
  int best = 0;
  const auto& frames = report_->result.frames;
  for (int f = 1; f < int(frames.size()); ++f)
    if (std::abs(frames[f].frame_number - x) < std::abs(frames[best].frame_number - x)) best = f;
  return best;
}

bool ErrorPlotWidget::eventFilter(QObject* watched, QEvent* event) {
  if (watched == view_->viewport() && event->type() == QEvent::MouseButtonPress) {
    const auto* press = static_cast<QMouseEvent*>(event);
    if (press->button() == Qt::LeftButton)
      if (const int f = frame_at(press->position().toPoint()); f >= 0) emit frame_clicked(f);
  }
  return QWidget::eventFilter(watched, event);
}

void ErrorPlotWidget::set_report(std::shared_ptr<const nodes::RetargetReport> report) {
  report_ = std::move(report);
  const ErrorCurves curves = report_ ? error_curves(report_->result) : ErrorCurves{};
  fill(marker_base_, curves.marker_base);
  fill(marker_final_, curves.marker_final);
  fill(held_out_base_, curves.held_out_base);
  fill(held_out_final_, curves.held_out_final);
  held_out_base_->setVisible(!curves.held_out_base.empty());
  held_out_final_->setVisible(!curves.held_out_final.empty());
  fill(surface_base_, curves.surface_base);
  fill(surface_final_, curves.surface_final);
  surface_base_->setVisible(!curves.surface_base.empty());
  surface_final_->setVisible(!curves.surface_final.empty());

  double x0 = 0, x1 = 1;
  y_max_ = 0;
  if (!curves.marker_base.empty()) {
    x0 = curves.marker_base.front().x();
    x1 = std::max(curves.marker_base.back().x(), x0 + 1);
  }
  for (const auto* points : {&curves.marker_base, &curves.marker_final, &curves.held_out_base,
                             &curves.held_out_final, &curves.surface_base, &curves.surface_final})
    for (const QPointF& p : *points) y_max_ = std::max(y_max_, p.y());
  y_max_ = y_max_ > 0 ? 1.08 * y_max_ : 1;
  QChart* chart = view_->chart();
  const auto axes_x = chart->axes(Qt::Horizontal), axes_y = chart->axes(Qt::Vertical);
  if (!axes_x.isEmpty() && !axes_y.isEmpty()) {
    axes_x.front()->setRange(x0, x1);
    axes_y.front()->setRange(0, y_max_);
    axes_x.front()->setTitleText(tr("frame"));
    axes_y.front()->setTitleText(tr("RMS"));
  }
  chart->setTitle(report_ ? tr("Per-frame RMS error, before / after (%1 shapes added)")
                                .arg(report_->result.added.size())
                          : tr("Error Report: no report"));
  set_current_frame(0);
}

void ErrorPlotWidget::clear() {
  set_report(nullptr);
}

void ErrorPlotWidget::set_current_frame(int frame) {
  cursor_->clear();
  if (!report_ || frame < 0 || frame >= int(report_->result.frames.size())) return;
  const double x = report_->result.frames[frame].frame_number;
  cursor_->append(x, 0);
  cursor_->append(x, y_max_);
}

}  // namespace fg::ui
