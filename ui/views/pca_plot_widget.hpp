// PCA Compare's scatter (Kim et al. 2011, Fig. 4): for one region and a chosen pair of kept axes,
// the deformed target's shapes (and neutral), the source frames, the target's range box, and the
// problematic source frames in red; the timeline's current frame is ringed. A click on a source
// point names its frame.
#pragma once

#include <QPointF>
#include <QRectF>
#include <QWidget>
#include <memory>
#include <vector>

#include "nodes/face_values.hpp"

class QChartView;
class QComboBox;
class QLineSeries;
class QScatterSeries;

namespace fg::ui {

// The plot's content for axes (axis_x, axis_y) of `space`; an axis ≥ num_axes() reads as 0 (a
// region with one kept axis is drawn on a line).
struct PcaScatter {
  std::vector<QPointF> target;                         // #K+1 target rows (neutral first)
  std::vector<QPointF> source;                         // source frames that are not problematic
  std::vector<QPointF> problematic;                    // problematic source frames
  std::vector<int> source_frames, problematic_frames;  // frame index of each point above
  QRectF range;                                        // target min … max on both axes
};
PcaScatter pca_scatter(const RegionExpressionSpace& space, int axis_x, int axis_y);

class PcaPlotWidget : public QWidget {
  Q_OBJECT
 public:
  explicit PcaPlotWidget(QWidget* parent = nullptr);

  // Shows `spaces` (kept alive by the pointer), first region, axes 0 and 1.
  void set_spaces(std::shared_ptr<const nodes::ExpressionSpaces> spaces);
  void clear();
  const std::shared_ptr<const nodes::ExpressionSpaces>& spaces() const { return spaces_; }
  // Region index and axis pair; out-of-range values are clamped.
  void set_view(int region, int axis_x, int axis_y);
  int region() const { return region_; }
  int axis_x() const { return axis_x_; }
  int axis_y() const { return axis_y_; }
  void set_current_frame(int frame);

  QChartView* chart_view() const { return view_; }
  QScatterSeries* target_series() const { return target_; }
  QScatterSeries* source_series() const { return source_; }
  QScatterSeries* problematic_series() const { return problematic_; }
  QLineSeries* range_box() const { return range_box_; }
  // The frame index of the source point within a few pixels of chart view position `pos`
  // (viewport pixels), or −1.
  int frame_at(QPoint pos) const;

 signals:
  void frame_clicked(int frame);  // frame index

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void rebuild();
  void fill_axis_choosers();

  std::shared_ptr<const nodes::ExpressionSpaces> spaces_;
  int region_ = 0, axis_x_ = 0, axis_y_ = 1, current_frame_ = -1;
  QComboBox *region_box_, *axis_x_box_, *axis_y_box_;
  QChartView* view_;
  QScatterSeries *target_, *source_, *problematic_, *current_;
  QLineSeries* range_box_;
  PcaScatter shown_;  // what rebuild() drew (the points' frames)
};

}  // namespace fg::ui
