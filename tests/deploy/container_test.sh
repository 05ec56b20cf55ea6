#!/usr/bin/env bash
# Runs the motiongraph-server image with podman and checks what deploy/container promises:
#
#  baked      the image's own graphs: non-root, tini as PID 1, HEALTHCHECK reaches SERVING,
#             the Python example client lists graphs and synthesises a circle into a BVH,
#             SIGTERM drains (log lines) and the container exits 0
#  mocap      no graphs, mocap mounted read-only at /data/mocap and a host cache directory:
#             the server builds walk-run at start, caches it, serves, drains
#  graphs     a host directory of NAME.mgraph mounted over /srv/motiongraph/graphs with
#             --build=none: exactly those graphs are served
#
#   container_test.sh --image NAME --source DIR --mocap DIR --work DIR [--stubs DIR]
#
# Needs root podman configured by deploy/container/configure-podman.py and an image built by
# deploy/container/build-image.sh (ctest's deploy_image_build does both). Containers are named
# mgtest-<pid>-*; the ones this script started are removed at exit.
set -euo pipefail

image="" source="" mocap="" work="" stubs=""
while [ $# -gt 0 ]; do
  case "$1" in
    --image) image="$2"; shift ;;
    --source) source="$2"; shift ;;
    --mocap) mocap="$2"; shift ;;
    --work) work="$2"; shift ;;
    --stubs) stubs="$2"; shift ;;
    *) echo "container_test: unknown option '$1'" >&2; exit 2 ;;
  esac
  shift
done
[ -n "$image" ] && [ -n "$source" ] && [ -n "$mocap" ] && [ -n "$work" ] || {
  sed -n '2,16p' "$0" >&2; exit 2; }
if [ -n "$stubs" ] && [ -d "$stubs" ]; then export MOTIONGRAPH_PYTHON_STUBS="$stubs"; fi
client=(/usr/bin/python3 "$source/client/python/motiongraph_client.py" --timeout 60)

prefix="mgtest-$$"
started=()
cleanup() {
  for c in "${started[@]}"; do podman rm -f -t 0 "$c" >/dev/null 2>&1 || true; done
}
trap cleanup EXIT
rm -rf "$work" && mkdir -p "$work"

failures=0
check() {  # check DESCRIPTION COMMAND...: runs it, reports, counts failures
  local what="$1"; shift
  if "$@"; then echo "  ok   $what"; else echo "  FAIL $what"; failures=$((failures + 1)); fi
}

# start NAME ARGS...: podman run -d with a random host port; prints nothing, sets $port.
start() {
  local name="$prefix-$1"; shift
  started+=("$name")
  # --health-interval=disable: no systemd timer on this machine; `podman healthcheck run`
  # below runs the image's HEALTHCHECK command on demand.
  if ! podman run -d --name "$name" --health-interval=disable -p 127.0.0.1::50051 "$@" \
      >/dev/null 2>"$work/$name.err"; then
    cat "$work/$name.err" >&2
    return 1
  fi
  port="$(podman port "$name" 50051/tcp | head -1 | sed 's/.*://')"
}

# wait_serving NAME SECONDS: polls the image's HEALTHCHECK until it passes.
wait_serving() {
  local name="$prefix-$1" deadline=$((SECONDS + $2))
  while [ $SECONDS -lt $deadline ]; do
    if podman healthcheck run "$name" >/dev/null 2>&1; then return 0; fi
    if [ "$(podman inspect -f '{{.State.Running}}' "$name")" != true ]; then
      echo "  container $name stopped:"; podman logs "$name" 2>&1 | tail -20; return 1
    fi
    sleep 0.5
  done
  echo "  $name not SERVING after $2 s:"; podman logs "$name" 2>&1 | tail -20
  return 1
}

# stop_and_check NAME: SIGTERM, exit status 0 and the drain lines in the log.
stop_and_check() {
  local name="$prefix-$1" code logs
  podman kill --signal TERM "$name" >/dev/null
  code="$(timeout 60 podman wait "$name")"
  logs="$(podman logs "$name" 2>&1)"
  check "$1: exit status after SIGTERM is 0 (got $code)" test "$code" = 0
  check "$1: log has 'received SIGTERM'" grep -q "received SIGTERM" <<<"$logs"
  check "$1: log has the drain line" grep -q "draining: health NOT_SERVING" <<<"$logs"
  check "$1: log has 'stopped'" grep -q "stopped" <<<"$logs"
}

lacks() {  # lacks TEXT STRING: true when STRING does not contain TEXT
  ! grep -q "$1" <<<"$2"
}

bvh_frames() {  # prints the frame count of a BVH file
  awk '/^Frames:/ { print $2 }' "$1"
}

echo "== baked: the image's own graphs"
check "image has a HEALTHCHECK" test -n "$(podman image inspect -f '{{.Config.Healthcheck}}' "$image" | grep mg-health-probe)"
check "image runs as 10001" test "$(podman image inspect -f '{{.Config.User}}' "$image")" = 10001:10001
start baked "$image"
check "baked: reaches SERVING" wait_serving baked 60
top="$(podman top "$prefix-baked" user pid args)"
echo "$top" | sed 's/^/    /'
check "baked: PID 1 is tini, not a shell" grep -Eq '^\S+ +1 +/usr/bin/tini -- /usr/local/bin/motiongraph-server' <<<"$top"
check "baked: every process runs as the non-root user" test -z "$(awk 'NR > 1 && $1 != "motiongraph"' <<<"$top")"
check "baked: list shows walk-run" grep -q walk-run <<<"$("${client[@]}" --server "127.0.0.1:$port" list)"
check "baked: circle synthesis succeeds" "${client[@]}" --server "127.0.0.1:$port" circle --radius 1.41 --out "$work/circle.bvh"
frames="$(bvh_frames "$work/circle.bvh" 2>/dev/null || true)"
check "baked: circle.bvh has frames (${frames:-none})" test "${frames:-0}" -gt 0
stop_and_check baked

echo "== mocap: graphs built at start from mounted mocap, cached on a host directory"
mkdir -p "$work/empty" "$work/cache"
chown 10001:10001 "$work/cache"
start mocap -v "$work/empty:/srv/motiongraph/graphs:ro" -v "$mocap:/data/mocap:ro" \
  -v "$work/cache:/var/cache/motiongraph" "$image"
check "mocap: reaches SERVING" wait_serving mocap 180
check "mocap: log says walk-run was built" grep -q "graph walk-run: built in" <<<"$(podman logs "$prefix-mocap" 2>&1)"
check "mocap: random walk succeeds" "${client[@]}" --server "127.0.0.1:$port" random --seconds 3 --out "$work/random.bvh"
stop_and_check mocap
cached="$(ls "$work"/cache/walk-run-*.mgraph 2>/dev/null | head -1 || true)"
check "mocap: the built graph is in the cache directory" test -n "$cached"

echo "== graphs: a host directory of graph files, --build=none"
mkdir -p "$work/graphs"
[ -z "$cached" ] || cp "$cached" "$work/graphs/mounted.mgraph"
start graphs -v "$work/graphs:/srv/motiongraph/graphs:ro" "$image" \
  --listen=0.0.0.0:50051 --graphs=/srv/motiongraph/graphs --cache-dir=/var/cache/motiongraph \
  --build=none
check "graphs: reaches SERVING" wait_serving graphs 60
listing="$("${client[@]}" --server "127.0.0.1:$port" list || true)"
check "graphs: serves the mounted graph" grep -q mounted <<<"$listing"
check "graphs: serves nothing else (no walk-run)" lacks walk-run "$listing"
check "graphs: circle on the mounted graph" "${client[@]}" --server "127.0.0.1:$port" circle --graph mounted --out "$work/mounted.bvh"
stop_and_check graphs

if [ "$failures" -gt 0 ]; then
  echo "container_test: $failures check(s) failed"
  exit 1
fi
echo "container_test: all checks passed"
