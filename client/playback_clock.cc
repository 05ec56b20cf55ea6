// Playback clock: advancing, clamping to the streamed prefix, looping,
// scrubbing.
#include "client/playback_clock.h"

#include <algorithm>
#include <cmath>

namespace motiongraph::client {

void PlaybackClock::Reset(double frame_rate_hz) {
  rate_ = frame_rate_hz > 0.0 && std::isfinite(frame_rate_hz) ? frame_rate_hz
                                                              : 120.0;
  frames_ = 0;
  complete_ = false;
  time_ = 0.0;
  playing_ = true;
  buffering_ = false;
}

void PlaybackClock::SetAvailable(int frames, bool complete) {
  frames_ = std::max(frames, 0);
  complete_ = complete;
  time_ = ClampTime(time_);
}

double PlaybackClock::available_duration_s() const {
  return frames_ > 1 ? (frames_ - 1) / rate_ : 0.0;
}

double PlaybackClock::ClampTime(double t) const {
  if (!std::isfinite(t)) return 0.0;
  return std::clamp(t, 0.0, available_duration_s());
}

void PlaybackClock::Advance(double dt_s) {
  buffering_ = false;
  if (!playing_ || !(dt_s > 0.0) || !std::isfinite(dt_s) || frames_ == 0) {
    // Nothing to show yet while streaming counts as buffering.
    buffering_ = playing_ && frames_ == 0 && !complete_;
    return;
  }
  const double end = available_duration_s();
  double t = time_ + dt_s * speed_;
  if (t > end) {
    if (!complete_) {
      t = end;  // Hold at the newest frame; frames still to come.
      buffering_ = true;
    } else if (loop_ && end > 0.0) {
      t = std::fmod(t, end);
    } else {
      t = end;
      playing_ = false;
    }
  } else if (t < 0.0) {
    if (loop_ && complete_ && end > 0.0) {
      t = end - std::fmod(-t, end);
    } else {
      t = 0.0;
      playing_ = false;
    }
  }
  time_ = ClampTime(t);
}

void PlaybackClock::Scrub(double time_s) {
  time_ = ClampTime(time_s);
  buffering_ = false;
}

void PlaybackClock::StepFrames(int frames) {
  playing_ = false;
  // Snap to a whole frame first so repeated steps land on frames exactly.
  const double frame = std::round(time_ * rate_) + frames;
  time_ = ClampTime(frame / rate_);
}

void PlaybackClock::TogglePlay() {
  if (playing_) {
    playing_ = false;
    return;
  }
  const double end = available_duration_s();
  if (complete_ && speed_ > 0.0 && time_ >= end) time_ = 0.0;
  if (complete_ && speed_ < 0.0 && time_ <= 0.0) time_ = end;
  playing_ = true;
}

void PlaybackClock::SetSpeed(double speed) {
  if (!std::isfinite(speed)) return;
  speed_ = std::clamp(speed, kMinSpeed, kMaxSpeed);
}

FrameBlend PlaybackClock::Blend() const {
  FrameBlend blend;
  if (frames_ <= 1) return blend;
  const double f = time_ * rate_;
  blend.frame0 = std::clamp(static_cast<int>(std::floor(f)), 0, frames_ - 1);
  blend.frame1 = std::min(blend.frame0 + 1, frames_ - 1);
  blend.alpha =
      blend.frame1 == blend.frame0
          ? 0.0f
          : static_cast<float>(std::clamp(f - blend.frame0, 0.0, 1.0));
  // Floating-point rounding at exact frame times.
  if (blend.alpha >= 1.0f) {
    blend.frame0 = blend.frame1;
    blend.alpha = 0.0f;
  }
  return blend;
}

}  // namespace motiongraph::client
