# common/synthesis: paths and path files, the incremental branch-and-bound
# path search, walks to motion, metrics, and the synthesis pipeline that
# joins them (synthesis.h) with its parameters defined once.
motiongraph_common_library(motiongraph_synthesis
  footskate.cc
  graph_check.cc
  joint_speeds.cc
  horizon_search.cc
  metrics.cc
  motion_stream.cc
  outcome.cc
  path.cc
  path_condition.cc
  path_io.cc
  path_search.cc
  path_suite.cc
  search_parameters.cc
  steering.cc
  steering_database.cc
  steering_graph_planner.cc
  steering_inertializer.cc
  steering_matcher.cc
  steering_metrics.cc
  synthesis.cc
  usable_edges.cc
  walk.cc
)
target_link_libraries(motiongraph_synthesis PUBLIC motiongraph_graph)
