// Engine -> proto conversions.
#include "server/proto_convert.h"

#include <algorithm>
#include <cmath>

namespace motiongraph::server {

void SkeletonToProto(const Skeleton& s, motiongraph::v1::Skeleton* out) {
  out->set_name(s.name());
  out->mutable_joints()->Reserve(s.num_joints());
  for (int j = 0; j < s.num_joints(); ++j) {
    motiongraph::v1::Joint* joint = out->add_joints();
    joint->set_name(s.names()[j]);
    joint->set_parent(s.parents()[j]);
    const glm::vec3 o = s.offsets()[j];
    joint->mutable_offset_m()->set_x(o.x);
    joint->mutable_offset_m()->set_y(o.y);
    joint->mutable_offset_m()->set_z(o.z);
    joint->set_end_site(s.is_end_site()[j] != 0);
  }
}

void StreamHeaderToProto(absl::string_view request_id, const LoadedGraph& g,
                         motiongraph::v1::StreamHeader* out) {
  out->set_request_id(std::string(request_id));
  out->set_graph(g.name);
  out->set_frame_rate_hz(g.graph.frame_rate_hz());
  SkeletonToProto(g.graph.skeleton(), out->mutable_skeleton());
  out->set_num_joints(g.graph.num_joints());
  for (const ContactPoint& p : g.contacts.points())
    out->add_contact_joints(p.joint);
}

void GraphSummaryToProto(const LoadedGraph& lg,
                         motiongraph::v1::GraphSummary* out) {
  const MotionGraph& g = lg.graph;
  out->set_name(lg.name);
  out->set_skeleton_name(g.skeleton().name());
  out->set_frame_rate_hz(g.frame_rate_hz());
  out->set_database_frames(g.num_database_frames());
  out->set_nodes(static_cast<int>(g.nodes().size()));
  out->set_edges(static_cast<int>(g.edges().size()));
  out->set_transitions(static_cast<int>(g.transitions().size()));
  // The kinds a request may ask for (not the unlabelled clips' empty label,
  // which the graph lists even when every clip has a label).
  for (const std::string& label : CarriedLabels(g)) out->add_labels(label);
  out->set_frames_kept_fraction(g.FractionOfFramesKept());
  out->set_window_s(g.window_frames() / g.frame_rate_hz());
  out->set_build_info(g.build_info());
  out->set_joints(g.num_joints());
  out->set_clips(static_cast<int>(g.clips().size()));
  for (const KindReach& k : lg.kind_reach) {
    motiongraph::v1::GraphSummary::KindReach* r = out->add_kind_reach();
    r->set_from(k.from);
    r->set_to(k.to);
    r->set_reachable(k.reachable);
  }
  int bridges = 0;
  for (const GraphTransition& t : g.transitions()) bridges += t.bridge;
  out->set_bridges(bridges);
}

void MetricsToProto(const SynthesisMetrics& m, motiongraph::v1::Metrics* out) {
  out->set_total_path_error_m2(m.total_path_error_m2);
  out->set_mean_path_error_per_frame_m2(m.mean_path_error_m2);
  out->set_rms_deviation_m(m.rms_deviation_m);
  out->set_max_deviation_m(m.max_deviation_m);
  out->set_avg_footslide_per_transition_frame_m(
      m.avg_footslide_per_transition_frame_m);
  out->set_mean_slide_per_contact_m(m.mean_slide_per_contact_m);
  out->set_skate_ratio(m.skate_ratio);
  out->set_transitions_used(m.transitions_used);
  out->set_transition_frames(m.transition_frames);
  out->set_duration_s(m.duration_s);
  out->set_search_cpu_s(m.cpu_s);
  out->set_search_cpu_s_per_motion_s(m.cpu_s_per_motion_s);
  out->set_first_chunk_cpu_s(m.first_chunk_cpu_s);
  out->set_first_chunk_wall_s(m.first_chunk_wall_s);
  out->set_expansions(m.expansions);
  out->set_rms_cross_track_m(m.rms_cross_track_m);
  out->set_max_cross_track_m(m.max_cross_track_m);
  out->set_max_path_miss_m(m.max_path_miss_m);
  out->set_follow_tolerance_m(m.follow_tolerance_m);
  out->set_label_mismatch_frames(m.label_mismatch_frames);
  out->set_planted_drift_m_s(m.planted_drift_m_s);
  out->set_max_planted_speed_m_s(m.max_planted_speed_m_s);
  out->set_contact_frames(m.contact_joint_frames);
  out->set_cleanup(m.cleanup);
  out->set_ik_max_error_m(m.ik_max_ankle_error_m);
  out->set_root_adjusted_frames(m.root_adjusted_frames);
  out->set_max_root_shift_m(m.max_root_shift_m);
  out->set_speed_limited_leg_frames(m.speed_limited_leg_frames);
  out->set_max_speed_limited_lag_m(m.max_speed_limited_lag_m);
  out->set_cleanup_cpu_ms_per_motion_s(m.cleanup_cpu_ms_per_motion_s);
  out->set_cleanup_delay_s(m.cleanup_delay_s);
  out->set_max_rotation_speed_ratio(m.max_rotation_speed_ratio);
  out->set_max_rotation_speed_over_source_max(
      m.max_rotation_speed_over_source_max);
  out->set_max_transition_jump_rad_s(m.max_transition_jump_rad_s);
  out->set_source_jump_p99_rad_s(m.source_jump_p99_rad_s);
  out->set_transition_blend(m.transition_blend == "inertialized"
                                ? motiongraph::v1::TRANSITION_BLEND_INERTIALIZED
                                : motiongraph::v1::TRANSITION_BLEND_LINEAR);
}

void SummaryToProto(const SynthesisMetrics& m,
                    motiongraph::v1::StreamSummary* out) {
  MetricsToProto(m, out->mutable_metrics());
  out->set_halted(m.halted);
  out->set_guard_fired(m.guard_fired);
  out->set_motion_cap(m.motion_cap);
  out->set_overshoot(m.overshoot);
  out->set_end_distance_m(m.end_distance_m);
  out->set_frames(m.frames);
  // Outcome and motiongraph.v1.Outcome share their values.
  out->set_outcome(static_cast<motiongraph::v1::Outcome>(m.outcome));
}

void ThinnedPathToProto(
    const Path& path,
    google::protobuf::RepeatedPtrField<motiongraph::v1::FloorPoint>* out) {
  const std::vector<glm::dvec2> points =
      ThinnedPathPoints(path, kHeaderPathSpacingM);
  out->Reserve(static_cast<int>(points.size()));
  for (const glm::dvec2& q : points) {
    motiongraph::v1::FloorPoint* p = out->Add();
    p->set_x_m(q.x);
    p->set_z_m(q.y);
  }
}

}  // namespace motiongraph::server
