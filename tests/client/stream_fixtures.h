// Builders of Synthesize stream messages for the client tests: a tiny
// three-joint skeleton and chunks whose frames encode their own index (root x =
// frame index), so a test can tell which frames were assembled where.
#ifndef MOTIONGRAPH_TESTS_CLIENT_STREAM_FIXTURES_H_
#define MOTIONGRAPH_TESTS_CLIENT_STREAM_FIXTURES_H_

#include <string>

#include "motiongraph/v1/motiongraph.pb.h"

namespace motiongraph::client::testing {

inline constexpr int kJoints = 3;  // root -> spine -> head (an end site).

inline v1::SynthesizeResponse Header(double frame_rate_hz = 30.0) {
  v1::SynthesizeResponse m;
  v1::StreamHeader* h = m.mutable_header();
  h->set_request_id("test-1");
  h->set_graph("g");
  h->set_frame_rate_hz(frame_rate_hz);
  h->set_num_joints(kJoints);
  h->set_path_length_m(10.0);
  const char* names[kJoints] = {"root", "spine", "head"};
  for (int j = 0; j < kJoints; ++j) {
    v1::Joint* joint = h->mutable_skeleton()->add_joints();
    joint->set_name(names[j]);
    joint->set_parent(j - 1);
    joint->mutable_offset_m()->set_y(j == 0 ? 0.0f : 0.4f);
    joint->set_end_site(j == kJoints - 1);
  }
  for (int i = 0; i < 3; ++i) {
    v1::FloorPoint* p = h->add_resampled_path();
    p->set_x_m(i);
    p->set_z_m(0.0);
  }
  return m;
}

// Frames [first, first + count); frame f has root (f * root_step_m, 0.9, 0)
// and identity rotations.
inline v1::SynthesizeResponse Chunk(int first, int count, bool final = false,
                                    double progress = 0.0,
                                    float root_step_m = 1.0f) {
  v1::SynthesizeResponse m;
  v1::FrameChunk* c = m.mutable_chunk();
  c->set_first_frame(first);
  c->set_final(final);
  c->set_progress(progress);
  c->set_arc_length_m(first + count);
  for (int f = first; f < first + count; ++f) {
    v1::Frame* frame = c->add_frames();
    frame->add_root_position_m(static_cast<float>(f) * root_step_m);
    frame->add_root_position_m(0.9f);
    frame->add_root_position_m(0.0f);
    for (int j = 0; j < kJoints; ++j) {
      frame->add_local_rotations_wxyz(1.0f);
      frame->add_local_rotations_wxyz(0.0f);
      frame->add_local_rotations_wxyz(0.0f);
      frame->add_local_rotations_wxyz(0.0f);
    }
  }
  return m;
}

inline v1::SynthesizeResponse Summary(int frames) {
  v1::SynthesizeResponse m;
  m.mutable_summary()->set_frames(frames);
  m.mutable_summary()->set_halted(true);
  m.mutable_summary()->mutable_metrics()->set_rms_deviation_m(0.05);
  return m;
}

}  // namespace motiongraph::client::testing

#endif  // MOTIONGRAPH_TESTS_CLIENT_STREAM_FIXTURES_H_
