// The inspector's timeline: scrubbing emits the frame index, play advances at the fps and loops,
// a new range stops playback and starts over at frame 0.
#include <gtest/gtest.h>

#include <QSignalSpy>
#include <QSlider>
#include <QTest>

#include "ui/views/timeline_widget.hpp"

namespace fg::ui {
namespace {

TEST(ViewsTimeline, ScrubEmitsTheFrameIndexAndClampsToTheRange) {
  TimelineWidget timeline;
  timeline.set_frames(10, 30, {101, 102, 103, 104, 105, 106, 107, 108, 109, 110});
  QSignalSpy changed(&timeline, &TimelineWidget::frame_changed);
  timeline.set_frame(4);
  ASSERT_EQ(changed.size(), 1);
  EXPECT_EQ(changed.front().front().toInt(), 4);
  timeline.set_frame(99);
  EXPECT_EQ(timeline.frame(), 9);
  // Dragging the slider is the same signal.
  timeline.findChild<QSlider*>()->setValue(2);
  EXPECT_EQ(changed.back().front().toInt(), 2);
}

TEST(ViewsTimeline, PlayAdvancesAndLoopsUntilPaused) {
  TimelineWidget timeline;
  timeline.set_frames(3, 200);  // 5 ms a frame
  QSignalSpy changed(&timeline, &TimelineWidget::frame_changed);
  timeline.play();
  EXPECT_TRUE(timeline.playing());
  // Past the last frame it wraps to 0.
  QTRY_VERIFY_WITH_TIMEOUT(changed.size() >= 4, 5000);
  EXPECT_EQ(changed.at(0).front().toInt(), 1);
  EXPECT_EQ(changed.at(1).front().toInt(), 2);
  EXPECT_EQ(changed.at(2).front().toInt(), 0);
  timeline.pause();
  EXPECT_FALSE(timeline.playing());
  const int after_pause = changed.size();
  QTest::qWait(50);
  EXPECT_EQ(changed.size(), after_pause);
}

TEST(ViewsTimeline, NewRangeStopsPlaybackAndSingleFramesDoNotPlay) {
  TimelineWidget timeline;
  timeline.set_frames(5, 30);
  timeline.set_frame(3);
  timeline.play();
  timeline.set_frames(8, 30);
  EXPECT_FALSE(timeline.playing());
  EXPECT_EQ(timeline.frame(), 0);
  EXPECT_EQ(timeline.count(), 8);
  timeline.set_frames(1, 30);
  timeline.play();
  EXPECT_FALSE(timeline.playing());
}

}  // namespace
}  // namespace fg::ui
