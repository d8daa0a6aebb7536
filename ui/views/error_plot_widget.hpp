// Error Report's per-frame errors: marker RMS before (base weights) and after (supplemental
// shapes), the held-out marker RMS (leave-markers-out validation, the estimate a capture without
// truth gives) before and after, and the full-surface RMS against the truth when the report has
// it; the timeline's current frame is a vertical line. A click in the plot names the frame under
// the cursor.
#pragma once

#include <QPointF>
#include <QWidget>
#include <memory>
#include <vector>

#include "nodes/face_values.hpp"

class QChartView;
class QLineSeries;

namespace fg::ui {

// One curve per figure, x = frame number, y = RMS; surface curves empty without truth, held-out
// curves empty where the report has no held-out figures.
struct ErrorCurves {
  std::vector<QPointF> marker_base, marker_final, held_out_base, held_out_final, surface_base,
      surface_final;
};
ErrorCurves error_curves(const RetargetResult& result);

class ErrorPlotWidget : public QWidget {
  Q_OBJECT
 public:
  explicit ErrorPlotWidget(QWidget* parent = nullptr);

  void set_report(std::shared_ptr<const nodes::RetargetReport> report);
  void clear();
  void set_current_frame(int frame);  // frame index

  QChartView* chart_view() const { return view_; }
  QLineSeries* marker_base_series() const { return marker_base_; }
  QLineSeries* marker_final_series() const { return marker_final_; }
  QLineSeries* held_out_base_series() const { return held_out_base_; }
  QLineSeries* held_out_final_series() const { return held_out_final_; }
  QLineSeries* surface_base_series() const { return surface_base_; }
  QLineSeries* surface_final_series() const { return surface_final_; }
  // The frame index nearest the chart view position `pos` (viewport pixels), or −1.
  int frame_at(QPoint pos) const;

 signals:
  void frame_clicked(int frame);  // frame index

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  std::shared_ptr<const nodes::RetargetReport> report_;
  QChartView* view_;
  QLineSeries *marker_base_, *marker_final_, *held_out_base_, *held_out_final_, *surface_base_,
      *surface_final_, *cursor_;
  double y_max_ = 1;
};

}  // namespace fg::ui
