// Play / pause and a scrub slider over the frames of what the inspector shows; emits the frame
// index (0 … count − 1) as it changes, looping while playing at the animation's fps.
#pragma once

#include <QWidget>
#include <vector>

class QLabel;
class QSlider;
class QTimer;
class QToolButton;

namespace fg::ui {

class TimelineWidget : public QWidget {
  Q_OBJECT
 public:
  explicit TimelineWidget(QWidget* parent = nullptr);

  // `frame_numbers` (#count, or empty: 1 … count) label the frames.
  void set_frames(int count, double fps, std::vector<int> frame_numbers = {});
  int count() const { return count_; }
  int frame() const;
  void set_frame(int frame);
  bool playing() const;
  void play();
  void pause();

 signals:
  void frame_changed(int frame);

 private:
  void show_label();

  QToolButton* play_button_;
  QSlider* slider_;
  QLabel* label_;
  QTimer* timer_;
  int count_ = 0;
  std::vector<int> frame_numbers_;
};

}  // namespace fg::ui
