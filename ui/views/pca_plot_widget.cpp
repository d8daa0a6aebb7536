#include "ui/views/pca_plot_widget.hpp"

#include <QMouseEvent>
#include <cmath>

#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineSeries>
#include <QScatterSeries>
#include <QSignalBlocker>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>

#include "ui/views/chart_style.hpp"

namespace fg::ui {

namespace {

double coordinate(const Eigen::MatrixXd& projections, int row, int axis) {
  return axis < projections.cols() ? projections(row, axis) : 0.0;
}

double bound(const Eigen::VectorXd& v, int axis) {
  return axis < v.size() ? v(axis) : 0.0;
}

QScatterSeries* scatter(const QString& name, QColor color, double size,
                        QScatterSeries::MarkerShape shape) {
  auto* series = new QScatterSeries;
  series->setName(name);
  series->setColor(color);
  series->setBorderColor(color.darker(130));
  series->setMarkerSize(size);
  series->setMarkerShape(shape);
  return series;
}

}  // namespace

PcaScatter pca_scatter(const RegionExpressionSpace& space, int axis_x, int axis_y) {
  PcaScatter out;
  for (Eigen::Index k = 0; k < space.target_projections.rows(); ++k)
    out.target.emplace_back(coordinate(space.target_projections, int(k), axis_x),
                            coordinate(space.target_projections, int(k), axis_y));
  for (Eigen::Index f = 0; f < space.source_projections.rows(); ++f) {
    const QPointF p(coordinate(space.source_projections, int(f), axis_x),
                    coordinate(space.source_projections, int(f), axis_y));
    const bool flagged = f < Eigen::Index(space.is_problematic.size()) && space.is_problematic[f];
    (flagged ? out.problematic : out.source).push_back(p);
    (flagged ? out.problematic_frames : out.source_frames).push_back(int(f));
  }
  out.range = QRectF(QPointF(bound(space.target_min, axis_x), bound(space.target_min, axis_y)),
                     QPointF(bound(space.target_max, axis_x), bound(space.target_max, axis_y)));
  return out;
}

PcaPlotWidget::PcaPlotWidget(QWidget* parent)
    : QWidget(parent),
      region_box_(new QComboBox(this)),
      axis_x_box_(new QComboBox(this)),
      axis_y_box_(new QComboBox(this)),
      view_(new QChartView(this)),
      target_(scatter(tr("target shapes"), QColor(40, 110, 220), 9,
                      QScatterSeries::MarkerShapeRectangle)),
      source_(scatter(tr("source frames"), QColor(150, 150, 150), 6,
                      QScatterSeries::MarkerShapeCircle)),
      problematic_(scatter(tr("problematic frames"), QColor(230, 30, 30), 9,
                           QScatterSeries::MarkerShapeCircle)),
      current_(
          scatter(tr("current frame"), QColor(0, 0, 0, 0), 16, QScatterSeries::MarkerShapeCircle)),
      range_box_(new QLineSeries) {
  current_->setBorderColor(QColor(20, 20, 20));
  range_box_->setName(tr("target range"));
  QPen pen(QColor(40, 110, 220));
  pen.setWidthF(1.5);
  pen.setStyle(Qt::DashLine);
  range_box_->setPen(pen);

  install_chart(view_, {range_box_, source_, target_, problematic_, current_});

  auto* choosers = new QHBoxLayout;
  choosers->addWidget(new QLabel(tr("Region"), this));
  choosers->addWidget(region_box_);
  choosers->addSpacing(12);
  choosers->addWidget(new QLabel(tr("x"), this));
  choosers->addWidget(axis_x_box_);
  choosers->addWidget(new QLabel(tr("y"), this));
  choosers->addWidget(axis_y_box_);
  choosers->addStretch();
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addLayout(choosers);
  layout->addWidget(view_, 1);

  view_->viewport()->installEventFilter(this);
  connect(region_box_, &QComboBox::currentIndexChanged, this,
          [this](int r) { set_view(r, axis_x_, axis_y_); });
  connect(axis_x_box_, &QComboBox::currentIndexChanged, this,
          [this](int a) { set_view(region_, a, axis_y_); });
  connect(axis_y_box_, &QComboBox::currentIndexChanged, this,
          [this](int a) { set_view(region_, axis_x_, a); });
}

void PcaPlotWidget::set_spaces(std::shared_ptr<const nodes::ExpressionSpaces> spaces) {
  spaces_ = std::move(spaces);
  {
    const QSignalBlocker block(region_box_);
    region_box_->clear();
    if (spaces_)
      for (const auto& space : spaces_->regions)
        region_box_->addItem(tr("%1 (%2 axes, %3 problematic)")
                                 .arg(QString::fromStdString(space.region))
                                 .arg(space.num_axes())
                                 .arg(space.problematic.size()));
  }
  // Start where Fig. 4 has something to show: the first region with problematic frames, the
  // axis that flagged its first one against the strongest other axis.
  region_ = 0;
  axis_x_ = 0;
  axis_y_ = 1;
  if (spaces_)
    for (int r = 0; r < int(spaces_->regions.size()); ++r) {
      const auto& space = spaces_->regions[r];
      if (space.problematic.empty() || space.problematic.front().reasons.empty()) continue;
      region_ = r;
      axis_x_ = space.problematic.front().reasons.front().axis;
      axis_y_ = axis_x_ == 0 ? 1 : 0;
      break;
    }
  {
    const QSignalBlocker block(region_box_);
    region_box_->setCurrentIndex(region_);
  }
  fill_axis_choosers();
  rebuild();
}

void PcaPlotWidget::clear() {
  set_spaces(nullptr);
}

void PcaPlotWidget::set_view(int region, int axis_x, int axis_y) {
  const int regions = spaces_ ? int(spaces_->regions.size()) : 0;
  const bool region_changed = std::clamp(region, 0, std::max(regions - 1, 0)) != region_;
  region_ = std::clamp(region, 0, std::max(regions - 1, 0));
  const int axes = regions > 0 ? spaces_->regions[region_].num_axes() : 0;
  // A region with one kept axis plots it against 0 (axis 1 reads as 0).
  axis_x_ = std::clamp(axis_x, 0, std::max(axes - 1, 0));
  axis_y_ = std::clamp(axis_y, 0, std::max(axes - 1, 1));
  if (region_changed) {
    const QSignalBlocker block(region_box_);
    region_box_->setCurrentIndex(region_);
  }
  fill_axis_choosers();
  rebuild();
}

void PcaPlotWidget::fill_axis_choosers() {
  const int axes =
      spaces_ && region_ < int(spaces_->regions.size()) ? spaces_->regions[region_].num_axes() : 0;
  for (QComboBox* box : {axis_x_box_, axis_y_box_}) {
    const QSignalBlocker block(box);
    box->clear();
    for (int a = 0; a < std::max(axes, 2); ++a) {
      QString label = tr("PC %1").arg(a + 1);
      if (a < axes) {
        const auto& space = spaces_->regions[region_];
        label += tr(" (%1%)").arg(
            100.0 * space.variance(a) / std::max(space.total_variance, 1e-300), 0, 'f', 1);
      }
      box->addItem(label);
    }
  }
  const QSignalBlocker block_x(axis_x_box_), block_y(axis_y_box_);
  axis_x_box_->setCurrentIndex(axis_x_);
  axis_y_box_->setCurrentIndex(axis_y_);
}

void PcaPlotWidget::set_current_frame(int frame) {
  current_frame_ = frame;
  current_->clear();
  if (!spaces_ || region_ >= int(spaces_->regions.size())) return;
  const auto& space = spaces_->regions[region_];
  if (frame < 0 || frame >= space.source_projections.rows()) return;
  current_->append(coordinate(space.source_projections, frame, axis_x_),
                   coordinate(space.source_projections, frame, axis_y_));
}

void PcaPlotWidget::rebuild() {
  for (QXYSeries* series :
       std::initializer_list<QXYSeries*>{target_, source_, problematic_, range_box_})
    series->clear();
  shown_ = {};
  QChart* chart = view_->chart();
  if (!spaces_ || spaces_->regions.empty()) {
    chart->setTitle(tr("PCA Compare: no expression space"));
    set_current_frame(-1);
    return;
  }
  const auto& space = spaces_->regions[region_];
  const PcaScatter data = pca_scatter(space, axis_x_, axis_y_);
  shown_ = data;
  target_->append(QList<QPointF>(data.target.begin(), data.target.end()));
  source_->append(QList<QPointF>(data.source.begin(), data.source.end()));
  problematic_->append(QList<QPointF>(data.problematic.begin(), data.problematic.end()));
  const QRectF r = data.range;
  range_box_->append(
      QList<QPointF>{r.topLeft(), r.topRight(), r.bottomRight(), r.bottomLeft(), r.topLeft()});
  chart->setTitle(tr("Region %1: target range and source frames (%2 problematic)")
                      .arg(QString::fromStdString(space.region))
                      .arg(data.problematic.size()));

  // Axes around everything, with a margin.
  double x0 = r.left(), x1 = r.right(), y0 = r.top(), y1 = r.bottom();
  for (const auto* points : {&data.target, &data.source, &data.problematic})
    for (const QPointF& p : *points) {
      x0 = std::min(x0, p.x());
      x1 = std::max(x1, p.x());
      y0 = std::min(y0, p.y());
      y1 = std::max(y1, p.y());
    }
  const double mx = std::max((x1 - x0) * 0.08, 1e-9), my = std::max((y1 - y0) * 0.08, 1e-9);
  const auto axes_x = chart->axes(Qt::Horizontal), axes_y = chart->axes(Qt::Vertical);
  if (!axes_x.isEmpty() && !axes_y.isEmpty()) {
    axes_x.front()->setRange(x0 - mx, x1 + mx);
    axes_y.front()->setRange(y0 - my, y1 + my);
    axes_x.front()->setTitleText(axis_x_box_->currentText());
    axes_y.front()->setTitleText(axis_y_box_->currentText());
  }
  set_current_frame(current_frame_);
}

int PcaPlotWidget::frame_at(QPoint pos) const {
  constexpr double kReach = 8;  // pixels: about a marker's size
  const QPointF at = view_->mapToScene(pos);
  QChart* chart = view_->chart();
  int best = -1;
  double best_distance = kReach;
  const auto consider = [&](const std::vector<QPointF>& points, const std::vector<int>& frames,
                            QScatterSeries* series) {
    for (size_t i = 0; i < points.size() && i < frames.size(); ++i) {
      const QPointF p = chart->mapToScene(chart->mapToPosition(points[i], series));
      const double d = std::hypot(p.x() - at.x(), p.y() - at.y());
      if (d <= best_distance) {
        best_distance = d;
        best = frames[i];
      }
    }
  };
  consider(shown_.source, shown_.source_frames, source_);
  consider(shown_.problematic, shown_.problematic_frames, problematic_);
  return best;
}

bool PcaPlotWidget::eventFilter(QObject* watched, QEvent* event) {
  if (watched == view_->viewport() && event->type() == QEvent::MouseButtonPress) {
    const auto* press = static_cast<QMouseEvent*>(event);
    if (press->button() == Qt::LeftButton)
      if (const int f = frame_at(press->position().toPoint()); f >= 0) emit frame_clicked(f);
  }
  return QWidget::eventFilter(watched, event);
}

}  // namespace fg::ui
