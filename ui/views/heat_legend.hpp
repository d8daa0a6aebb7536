// The heat map's legend: the colour ramp the viewport paints (heat_color) from 0 to the shared
// scale, with tick values and what the errors measure.
#pragma once

#include <QString>
#include <QWidget>

namespace fg::ui {

class HeatLegend : public QWidget {
  Q_OBJECT
 public:
  explicit HeatLegend(QWidget* parent = nullptr);
  void set_scale(double top, const QString& title);
  double scale() const { return top_; }
  QString title() const { return title_; }
  // The tick labels drawn under the ramp ("0", the middle, the top).
  QStringList tick_labels() const;
  QSize sizeHint() const override { return {260, 44}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  double top_ = 1;
  QString title_;
};

}  // namespace fg::ui
