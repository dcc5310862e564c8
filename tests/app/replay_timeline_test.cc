// The replay playhead: what the timeline's buttons, keys and slider do to the cycle shown.
#include "app/replay/replay_timeline.h"

#include <gtest/gtest.h>

#include <limits>

namespace tendril::app {
namespace {

constexpr double kDt = 0.001;

// 5 s of cycles with events at cycles 1000 (t 1.0), 2500 and 2500 again, and 4000.
ReplayTimeline FiveSeconds() {
  return ReplayTimeline(
      5000, kDt,
      {{4000, 4.0, "fault"}, {1000, 1.0, "obstacles"}, {2500, 2.5, "param"}, {2500, 2.5, "pause"}});
}

TEST(ReplayTimeline, StartsPausedAtTheFirstCycle) {
  const ReplayTimeline t = FiveSeconds();
  EXPECT_FALSE(t.playing());
  EXPECT_EQ(t.cycle(), 0u);
  EXPECT_DOUBLE_EQ(t.duration(), 5.0);
  EXPECT_EQ(t.CurrentEvent(), -1);
  // Events come sorted by cycle, equal cycles in file order.
  ASSERT_EQ(t.events().size(), 4u);
  EXPECT_EQ(t.events()[0].label, "obstacles");
  EXPECT_EQ(t.events()[1].label, "param");
  EXPECT_EQ(t.events()[2].label, "pause");
}

TEST(ReplayTimeline, PlaysInRecordedTimeTimesSpeedAndStopsAtTheEnd) {
  ReplayTimeline t = FiveSeconds();
  t.Advance(1.0);
  EXPECT_EQ(t.cycle(), 0u) << "a paused playhead moved";
  t.Play();
  t.Advance(0.5);
  EXPECT_EQ(t.cycle(), 500u);
  t.SetSpeed(4);
  t.Advance(0.25);  // 1 s of recording
  EXPECT_EQ(t.cycle(), 1500u);
  t.Advance(100);
  EXPECT_EQ(t.cycle(), 4999u);
  EXPECT_FALSE(t.playing()) << "the end pauses";
  EXPECT_TRUE(t.at_end());
  t.Play();  // at the end: from the start again
  EXPECT_TRUE(t.playing());
  EXPECT_EQ(t.cycle(), 0u);
}

TEST(ReplayTimeline, IgnoresBadWallSteps) {
  ReplayTimeline t = FiveSeconds();
  t.Play();
  t.Advance(std::numeric_limits<double>::quiet_NaN());
  t.Advance(-1);
  t.Advance(std::numeric_limits<double>::infinity());
  EXPECT_EQ(t.cycle(), 0u);
  t.Seek(std::numeric_limits<double>::quiet_NaN());
  t.SetSpeed(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(t.cycle(), 0u);
  EXPECT_EQ(t.speed(), 1.0);
}

TEST(ReplayTimeline, SpeedStepsAndClamps) {
  ReplayTimeline t = FiveSeconds();
  t.Faster();
  EXPECT_EQ(t.speed(), 2.0);
  t.Slower();
  t.Slower();
  EXPECT_EQ(t.speed(), 0.5);
  t.SetSpeed(1000);
  EXPECT_EQ(t.speed(), 10.0);
  t.Faster();
  EXPECT_EQ(t.speed(), 10.0);
  t.SetSpeed(0.3);  // off the list: the steps go to the neighbours
  t.Slower();
  EXPECT_EQ(t.speed(), 0.25);
  t.SetSpeed(0);
  EXPECT_EQ(t.speed(), 0.05);
}

TEST(ReplayTimeline, ScrubsAndStepsWithinTheRecording) {
  ReplayTimeline t = FiveSeconds();
  t.Seek(2.0);
  EXPECT_EQ(t.cycle(), 2000u);
  t.Seek(-3);
  EXPECT_EQ(t.cycle(), 0u);
  t.Seek(99);
  EXPECT_EQ(t.cycle(), 4999u);
  t.Seek(4.0);
  t.Play();
  t.Step(-10);
  EXPECT_FALSE(t.playing()) << "stepping is for looking closely: it pauses";
  EXPECT_EQ(t.cycle(), 3990u);
  t.Step(2000);
  EXPECT_EQ(t.cycle(), 4999u);
  t.Step(-100000);
  EXPECT_EQ(t.cycle(), 0u);
  // Every cycle is reachable by single steps: no rounding skips one.
  for (size_t i = 1; i <= 1200; ++i) {
    t.Step(1);
    ASSERT_EQ(t.cycle(), i);
  }
}

TEST(ReplayTimeline, JumpsBetweenEvents) {
  ReplayTimeline t = FiveSeconds();
  EXPECT_FALSE(t.PreviousEvent());
  ASSERT_TRUE(t.NextEvent());
  EXPECT_EQ(t.cycle(), 1000u);
  EXPECT_EQ(t.CurrentEvent(), 0);
  ASSERT_TRUE(t.NextEvent());
  EXPECT_EQ(t.cycle(), 2500u);
  EXPECT_EQ(t.CurrentEvent(), 2) << "the last of the events at this cycle";
  ASSERT_TRUE(t.NextEvent());
  EXPECT_EQ(t.cycle(), 4000u);
  EXPECT_FALSE(t.NextEvent());
  EXPECT_EQ(t.cycle(), 4000u);
  ASSERT_TRUE(t.PreviousEvent());
  EXPECT_EQ(t.cycle(), 2500u);
  t.Seek(2.7);
  ASSERT_TRUE(t.PreviousEvent()) << "from between events: back to the one before";
  EXPECT_EQ(t.cycle(), 2500u);
  // Jumping keeps playing.
  t.Play();
  ASSERT_TRUE(t.NextEvent());
  EXPECT_TRUE(t.playing());
}

TEST(ReplayTimeline, EventsPastTheLastCycleLandOnIt) {
  ReplayTimeline t(10, kDt, {{25, 0.025, "fault after the last cycle"}});
  ASSERT_TRUE(t.NextEvent());
  EXPECT_EQ(t.cycle(), 9u);
}

TEST(ReplayTimeline, OneCycleRecording) {
  ReplayTimeline t(1, kDt, {});
  t.Play();
  t.Advance(1);
  EXPECT_EQ(t.cycle(), 0u);
  EXPECT_FALSE(t.playing());
}

// A GUI session that loaded a scenario of another period: 1000 cycles of 1 ms, then 100 of
// 10 ms; the timeline is 2 s long and plays each part at its own pace.
TEST(ReplayTimeline, PartsWithTheirOwnPeriods) {
  ReplayTimeline t(1100, {{0, 0.001}, {1000, 0.01}}, {});
  EXPECT_DOUBLE_EQ(t.duration(), 2.0);
  EXPECT_DOUBLE_EQ(t.last_position(), 1.99);
  t.Seek(1.5);
  EXPECT_EQ(t.cycle(), 1050u);
  EXPECT_DOUBLE_EQ(t.dt(), 0.01);
  t.Seek(0.5);
  EXPECT_EQ(t.cycle(), 500u);
  t.Play();
  t.Advance(0.75);  // 0.5 s more of the first part, then 0.25 s of the second
  EXPECT_EQ(t.cycle(), 1025u);
  t.SeekCycle(1000);
  EXPECT_DOUBLE_EQ(t.position(), 1.0);
  // A part without cycles (loaded and replaced while paused) gives way to the next.
  ReplayTimeline u(20, {{0, 0.001}, {10, 0.5}, {10, 0.002}}, {});
  EXPECT_DOUBLE_EQ(u.duration(), 0.01 + 10 * 0.002);
}

}  // namespace
}  // namespace tendril::app
