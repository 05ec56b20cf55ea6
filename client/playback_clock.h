// The playback clock: which moment of the received motion is on screen.
// GL-free, unit-tested. A default-constructed clock has no motion and nothing
// coming (paused, complete).
//
// Time is in seconds of motion from frame 0 (frame f is at f / frame_rate). The
// motion grows while it streams: `available_frames` frames have arrived (a
// contiguous prefix) and `complete` says whether more will come. Playing past
// the available end while streaming holds the last available moment
// ("buffering") and resumes by itself as frames arrive; at the end of a
// complete motion the clock loops or stops. Speed scales motion time per wall
// second and may be negative (reverse); Scrub() and the step functions clamp to
// the available range.
#ifndef MOTIONGRAPH_CLIENT_PLAYBACK_CLOCK_H_
#define MOTIONGRAPH_CLIENT_PLAYBACK_CLOCK_H_

namespace motiongraph::client {

// Two neighbouring frames and the blend between them: pose = mix(frame0,
// frame1, alpha).
struct FrameBlend {
  int frame0 = 0;
  int frame1 = 0;
  float alpha = 0.0f;  // [0, 1)
};

class PlaybackClock {
 public:
  static constexpr double kMinSpeed = -4.0;
  static constexpr double kMaxSpeed = 4.0;

  // A new motion: time 0, playing, nothing available yet.
  void Reset(double frame_rate_hz);
  // Frames received so far (a contiguous prefix) and whether the stream has
  // ended.
  void SetAvailable(int frames, bool complete);

  // Advances by `dt_s` wall seconds (ignored when paused, negative or not
  // finite).
  void Advance(double dt_s);
  void Scrub(double time_s);
  void StepFrames(int frames);  // Pauses, then moves by whole frames.
  void Play() { playing_ = true; }
  void Pause() { playing_ = false; }
  // Toggling play at the end of a complete, non-looping motion restarts it.
  void TogglePlay();
  void SetSpeed(double speed);
  void SetLoop(bool loop) { loop_ = loop; }

  double time_s() const { return time_; }
  double speed() const { return speed_; }
  bool playing() const { return playing_; }
  bool loop() const { return loop_; }
  bool complete() const { return complete_; }
  // Playing but held at the available end while more frames are expected.
  bool buffering() const { return buffering_; }
  double frame_rate_hz() const { return rate_; }
  int available_frames() const { return frames_; }
  // Time of the last available frame (0 when there is none).
  double available_duration_s() const;
  // The frame on screen (rounded down) and its blend with the next; frames are
  // clamped to the available range, so with one frame both are 0.
  FrameBlend Blend() const;
  int current_frame() const { return Blend().frame0; }

 private:
  double ClampTime(double t) const;
  double rate_ = 120.0;
  int frames_ = 0;
  bool complete_ = true;  // Before any Reset() nothing is coming.
  double time_ = 0.0;
  double speed_ = 1.0;
  bool playing_ = false;
  bool loop_ = false;
  bool buffering_ = false;
};

}  // namespace motiongraph::client

#endif  // MOTIONGRAPH_CLIENT_PLAYBACK_CLOCK_H_
