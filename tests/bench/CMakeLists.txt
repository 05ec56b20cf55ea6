# Google Benchmark programs. Run by hand (not registered with ctest): absolute times on a shared
# machine are noisy, so each program compares a fast path with a simple reference in one run.
find_package(benchmark REQUIRED)

# io_bench: parser throughput (MB/s) on real CMU mocap and forward kinematics (joints/s), with a
# naive 4x4-matrix FK as the in-run reference. Finds the data with MocapDataDirectory():
# $MOTIONGRAPH_DATA, else the MOTIONGRAPH_DATA default compiled into motiongraph_common.
add_executable(io_bench io_bench.cc)
# The FK kernel in common/ is built with motiongraph_arch; the reference gets the same flags so
# the ratio compares algorithms, not compiler options.
target_link_libraries(io_bench PRIVATE
  motiongraph_common motiongraph_warnings motiongraph_arch benchmark::benchmark)

# graph_bench: the distance map (running-sum kernel against the naive reference in one run,
# pairs/s) and whole graph builds on all 58 subject-16 clips at 120 and 30 Hz.
add_executable(graph_bench graph_bench.cc)
target_link_libraries(graph_bench PRIVATE
  motiongraph_common motiongraph_warnings motiongraph_arch benchmark::benchmark)
