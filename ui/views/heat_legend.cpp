#include "ui/views/heat_legend.hpp"

#include <QLinearGradient>
#include <QPainter>

#include "ui/views/mesh_renderer.hpp"

namespace fg::ui {

HeatLegend::HeatLegend(QWidget* parent) : QWidget(parent) {
  setMinimumHeight(44);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
}

void HeatLegend::set_scale(double top, const QString& title) {
  top_ = top;
  title_ = title;
  setToolTip(title +
             QString(": 0 … %1, the same scale for base and supplemental").arg(top, 0, 'g', 3));
  update();
}

QStringList HeatLegend::tick_labels() const {
  return {"0", QString::number(top_ / 2, 'g', 3),
          QString::fromUtf8("\u2265 ") + QString::number(top_, 'g', 3)};
}

void HeatLegend::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  QFont font = painter.font();
  font.setPointSizeF(font.pointSizeF() * 0.85);
  painter.setFont(font);
  const double line = painter.fontMetrics().height();
  painter.setPen(palette().color(QPalette::WindowText));
  painter.drawText(QRectF(4, 0, width() - 8, line), Qt::AlignLeft | Qt::AlignVCenter, title_);
  const QRectF bar(4, line + 1, width() - 8, 9);
  QLinearGradient ramp(bar.topLeft(), bar.topRight());
  for (int i = 0; i < kHeatStops; ++i) ramp.setColorAt(double(i) / (kHeatStops - 1), heat_stop(i));
  painter.fillRect(bar, ramp);
  const QStringList ticks = tick_labels();
  const QRectF text(bar.left(), bar.bottom() + 1, bar.width(), line);
  painter.drawText(text, Qt::AlignLeft | Qt::AlignTop, ticks[0]);
  painter.drawText(text, Qt::AlignHCenter | Qt::AlignTop, ticks[1]);
  painter.drawText(text, Qt::AlignRight | Qt::AlignTop, ticks[2]);
}

}  // namespace fg::ui
