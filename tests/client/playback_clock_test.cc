// PlaybackClock: advancing over a growing motion, buffering, looping,
// scrubbing, blending.
#include "client/playback_clock.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace motiongraph::client {
namespace {

constexpr double kRate = 30.0;

TEST(PlaybackClockTest, DefaultClockIsIdle) {
  PlaybackClock clock;
  clock.Advance(1.0);
  EXPECT_FALSE(clock.playing());
  EXPECT_FALSE(clock.buffering());
  EXPECT_EQ(clock.time_s(), 0.0);
  EXPECT_EQ(clock.Blend().frame0, 0);
}

TEST(PlaybackClockTest, PlaysAsSoonAsTheFirstFramesArrive) {
  PlaybackClock clock;
  clock.Reset(kRate);
  EXPECT_TRUE(clock.playing());
  clock.Advance(0.1);
  EXPECT_TRUE(clock.buffering()) << "nothing to show yet";
  clock.SetAvailable(31, false);  // One second of motion.
  clock.Advance(0.5);
  EXPECT_NEAR(clock.time_s(), 0.5, 1e-12);
  EXPECT_FALSE(clock.buffering());
  EXPECT_EQ(clock.current_frame(), 15);
}

TEST(PlaybackClockTest, HoldsAtTheNewestFrameWhileStreaming) {
  PlaybackClock clock;
  clock.Reset(kRate);
  clock.SetAvailable(31, false);
  clock.Advance(2.0);
  EXPECT_NEAR(clock.time_s(), 1.0, 1e-12);
  EXPECT_TRUE(clock.buffering());
  EXPECT_TRUE(clock.playing()) << "resumes by itself";
  clock.SetAvailable(61, false);
  clock.Advance(0.5);
  EXPECT_NEAR(clock.time_s(), 1.5, 1e-12);
  EXPECT_FALSE(clock.buffering());
}

TEST(PlaybackClockTest, StopsAtTheEndOfACompleteMotion) {
  PlaybackClock clock;
  clock.Reset(kRate);
  clock.SetAvailable(31, true);
  clock.Advance(5.0);
  EXPECT_NEAR(clock.time_s(), 1.0, 1e-12);
  EXPECT_FALSE(clock.playing());
  EXPECT_FALSE(clock.buffering());
  // Play at the end restarts.
  clock.TogglePlay();
  EXPECT_TRUE(clock.playing());
  EXPECT_EQ(clock.time_s(), 0.0);
}

TEST(PlaybackClockTest, LoopsWhenAsked) {
  PlaybackClock clock;
  clock.Reset(kRate);
  clock.SetLoop(true);
  clock.SetAvailable(31, true);
  clock.Advance(1.25);
  EXPECT_NEAR(clock.time_s(), 0.25, 1e-9);
  EXPECT_TRUE(clock.playing());
  // Reverse playback wraps the other way.
  clock.SetSpeed(-1.0);
  clock.Advance(0.5);
  EXPECT_NEAR(clock.time_s(), 0.75, 1e-9);
}

TEST(PlaybackClockTest, SpeedScalesAndIsClamped) {
  PlaybackClock clock;
  clock.Reset(kRate);
  clock.SetAvailable(301, true);
  clock.SetSpeed(2.0);
  clock.Advance(1.0);
  EXPECT_NEAR(clock.time_s(), 2.0, 1e-12);
  clock.SetSpeed(100.0);
  EXPECT_EQ(clock.speed(), PlaybackClock::kMaxSpeed);
  clock.SetSpeed(std::nan(""));
  EXPECT_EQ(clock.speed(), PlaybackClock::kMaxSpeed);
}

TEST(PlaybackClockTest, PausedOrBadStepsDoNotAdvance) {
  PlaybackClock clock;
  clock.Reset(kRate);
  clock.SetAvailable(100, true);
  clock.Pause();
  clock.Advance(1.0);
  EXPECT_EQ(clock.time_s(), 0.0);
  clock.Play();
  clock.Advance(-1.0);
  clock.Advance(std::numeric_limits<double>::infinity());
  clock.Advance(std::nan(""));
  EXPECT_EQ(clock.time_s(), 0.0);
}

TEST(PlaybackClockTest, ScrubAndStepClampToWhatArrived) {
  PlaybackClock clock;
  clock.Reset(kRate);
  clock.SetAvailable(31, false);
  clock.Scrub(10.0);
  EXPECT_NEAR(clock.time_s(), 1.0, 1e-12);
  clock.Scrub(-3.0);
  EXPECT_EQ(clock.time_s(), 0.0);
  clock.StepFrames(3);
  EXPECT_FALSE(clock.playing());
  EXPECT_EQ(clock.current_frame(), 3);
  clock.StepFrames(-10);
  EXPECT_EQ(clock.current_frame(), 0);
  clock.StepFrames(100);
  EXPECT_EQ(clock.current_frame(), 30);
}

TEST(PlaybackClockTest, BlendInterpolatesBetweenNeighbours) {
  PlaybackClock clock;
  clock.Reset(kRate);
  clock.SetAvailable(10, true);
  clock.Scrub(2.5 / kRate);
  const FrameBlend b = clock.Blend();
  EXPECT_EQ(b.frame0, 2);
  EXPECT_EQ(b.frame1, 3);
  EXPECT_NEAR(b.alpha, 0.5f, 1e-5f);
  clock.Scrub(100.0);
  const FrameBlend end = clock.Blend();
  EXPECT_EQ(end.frame0, 9);
  EXPECT_EQ(end.frame1, 9);
  EXPECT_EQ(end.alpha, 0.0f);
}

TEST(PlaybackClockTest, ShrinkingAvailabilityPullsTheTimeBack) {
  PlaybackClock clock;
  clock.Reset(kRate);
  clock.SetAvailable(61, false);
  clock.Scrub(2.0);
  clock.SetAvailable(31, true);  // e.g. a new stream replaced the motion.
  EXPECT_NEAR(clock.time_s(), 1.0, 1e-12);
}

}  // namespace
}  // namespace motiongraph::client
