#!/usr/bin/env bash
# Developer entry point: the README's two commands.
#
#   deploy/dev.sh serve   install dependencies, build, run the gRPC server (127.0.0.1:50051)
#   deploy/dev.sh test    install dependencies, build everything, run the whole test suite
#   deploy/dev.sh build   install dependencies and build only
#
# Environment: MOTIONGRAPH_DATA (mocap directory, default ../shared/mocap beside the source),
# MOTIONGRAPH_BUILD_DIR (default build/ in the source tree), JOBS (parallel build jobs).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${MOTIONGRAPH_BUILD_DIR:-$here/build}"
jobs="${JOBS:-$(nproc)}"
export MOTIONGRAPH_DATA="${MOTIONGRAPH_DATA:-$(cd "$here/.." && pwd)/shared/mocap}"

configure_and_build() {
  "$here/deploy/install-deps.sh"
  cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DMOTIONGRAPH_DATA="$MOTIONGRAPH_DATA" "$@"
  cmake --build "$build" -j "$jobs"
}

cmd="${1:-}"
shift || true
case "$cmd" in
  serve)
    configure_and_build
    # The gRPC server with its defaults: 127.0.0.1:50051, the walk-run graph built from
    # $MOTIONGRAPH_DATA on first start and cached (~/.cache/motiongraph). Extra arguments go to
    # the server (motiongraph-server --help). Ctrl-C drains and exits 0.
    exec "$build/server/motiongraph-server" "$@"
    ;;
  test)
    configure_and_build
    cd "$build"
    ctest --output-on-failure -j "$jobs" "$@"
    ;;
  build)
    configure_and_build "$@"
    ;;
  *)
    sed -n '2,10p' "$0"
    exit 2
    ;;
esac
