#include "ui/views/timeline_widget.hpp"

#include <QHBoxLayout>
#include <QLabel>
#include <QSlider>
#include <QStyle>
#include <QTimer>
#include <QToolButton>
#include <algorithm>
#include <cmath>

namespace fg::ui {

TimelineWidget::TimelineWidget(QWidget* parent)
    : QWidget(parent),
      play_button_(new QToolButton(this)),
      slider_(new QSlider(Qt::Horizontal, this)),
      label_(new QLabel(this)),
      timer_(new QTimer(this)) {
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(4, 2, 4, 2);
  play_button_->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
  play_button_->setToolTip(tr("Play / pause"));
  label_->setMinimumWidth(120);
  layout->addWidget(play_button_);
  layout->addWidget(slider_, 1);
  layout->addWidget(label_);
  connect(play_button_, &QToolButton::clicked, this, [this] { playing() ? pause() : play(); });
  connect(slider_, &QSlider::valueChanged, this, [this](int value) {
    show_label();
    emit frame_changed(value);
  });
  connect(timer_, &QTimer::timeout, this,
          [this] { slider_->setValue(count_ > 0 ? (slider_->value() + 1) % count_ : 0); });
  set_frames(0, 30);
}

void TimelineWidget::set_frames(int count, double fps, std::vector<int> frame_numbers) {
  pause();
  count_ = std::max(count, 0);
  frame_numbers_ = std::move(frame_numbers);
  timer_->setInterval(std::max(1, int(std::lround(1000.0 / std::max(fps, 1e-3)))));
  const bool blocked = slider_->blockSignals(true);
  slider_->setRange(0, std::max(count_ - 1, 0));
  slider_->setValue(0);
  slider_->blockSignals(blocked);
  setEnabled(count_ > 1);
  show_label();
}

int TimelineWidget::frame() const {
  return slider_->value();
}

void TimelineWidget::set_frame(int frame) {
  slider_->setValue(frame);
}

bool TimelineWidget::playing() const {
  return timer_->isActive();
}

void TimelineWidget::play() {
  if (count_ < 2) return;
  timer_->start();
  play_button_->setIcon(style()->standardIcon(QStyle::SP_MediaPause));
}

void TimelineWidget::pause() {
  timer_->stop();
  play_button_->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
}

void TimelineWidget::show_label() {
  const int f = slider_->value();
  const int number = f < int(frame_numbers_.size()) ? frame_numbers_[f] : f + 1;
  label_->setText(count_ == 0 ? tr("no frames")
                              : tr("frame %1 (%2 / %3)").arg(number).arg(f + 1).arg(count_));
}

}  // namespace fg::ui
