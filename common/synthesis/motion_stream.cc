// A walk's motion as it is made (see motion_stream.h).
#include "common/synthesis/motion_stream.h"

#include <cmath>
#include <utility>

namespace motiongraph {

MotionStream::MotionStream(const MotionGraph& graph,
                           const FootContacts& contacts, bool cleanup,
                           const FootskateOptions& footskate,
                           TransitionBlend blend,
                           std::span<const float> speed_limits_rad_s)
    : graph_(graph), contacts_(contacts), blend_(blend) {
  raw_.name = "walk";
  raw_.frame_rate_hz = graph.frame_rate_hz();
  raw_.num_joints = graph.num_joints();
  clean_.name = raw_.name;
  clean_.frame_rate_hz = raw_.frame_rate_hz;
  clean_.num_joints = raw_.num_joints;
  if (cleanup && !contacts.points().empty()) {
    cleaner_.emplace(
        graph.skeleton(),
        std::vector<ContactPoint>(contacts.points().begin(),
                                  contacts.points().end()),
        std::vector<FootLeg>(contacts.legs().begin(), contacts.legs().end()),
        graph.frame_rate_hz(), footskate,
        std::vector<float>(speed_limits_rad_s.begin(),
                           speed_limits_rad_s.end()));
  }
}

void MotionStream::Append(std::span<const PlacedEdge> edges) {
  for (const PlacedEdge& e : edges) {
    AppendPlacedEdge(graph_, e, raw_, blend_);
    const int pool_begin = graph_.edges()[e.edge].pool_begin;
    for (int i = 0; i < e.num_frames; ++i)
      masks_.push_back(contacts_.mask(pool_begin + i));
  }
  if (cleaner_) cleaner_->Update(raw_, masks_, /*end=*/false, clean_);
}

void MotionStream::Finish() {
  if (cleaner_) cleaner_->Update(raw_, masks_, /*end=*/true, clean_);
}

double MotionStream::arc_m(int frame) {
  const Clip& m = motion();
  const auto& root = m.root_positions;
  for (std::size_t f = arc_.size(); f < root.size(); ++f) {
    arc_.push_back(f == 0
                       ? 0.0
                       : arc_.back() + std::hypot(root[f].x - root[f - 1].x,
                                                  root[f].z - root[f - 1].z));
  }
  return frame >= 1 && frame < static_cast<int>(arc_.size()) ? arc_[frame]
                                                             : 0.0;
}

Clip MotionStream::ReleaseMotion() {
  return cleaner_ ? std::move(clean_) : std::move(raw_);
}

}  // namespace motiongraph
