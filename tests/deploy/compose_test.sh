#!/usr/bin/env bash
# Brings up deploy/compose.yaml (two motiongraph-server replicas behind nginx) with
# podman-compose and checks that both replicas serve:
#
#  - through the proxy: the Python example client synthesises a circle; replica_counts.py
#    makes N GetServerStats calls and M random walks on one channel and counts per server_id
#    (both replicas must answer stats calls and serve walks);
#  - client-side round robin straight to the two published replica ports, the same counts;
#  - failover: SIGTERM to one replica drains it (exit 0); every call through the proxy then
#    succeeds on the other.
#
#   compose_test.sh --compose FILE --source DIR --work DIR [--stubs DIR]
#
# Needs the images from deploy/container/build-image.sh --proxy (ctest's deploy_image_build)
# and podman-compose. The project is named mgtest<pid>; it is taken down at exit.
set -euo pipefail

compose="" source="" work="" stubs=""
while [ $# -gt 0 ]; do
  case "$1" in
    --compose) compose="$2"; shift ;;
    --source) source="$2"; shift ;;
    --work) work="$2"; shift ;;
    --stubs) stubs="$2"; shift ;;
    *) echo "compose_test: unknown option '$1'" >&2; exit 2 ;;
  esac
  shift
done
[ -n "$compose" ] && [ -n "$source" ] && [ -n "$work" ] || { sed -n '2,15p' "$0" >&2; exit 2; }
command -v podman-compose >/dev/null || {
  echo "compose_test: podman-compose missing: run deploy/install-deps.sh" >&2; exit 2; }
if [ -n "$stubs" ] && [ -d "$stubs" ]; then export MOTIONGRAPH_PYTHON_STUBS="$stubs"; fi
client=(/usr/bin/python3 "$source/client/python/motiongraph_client.py" --timeout 30)
counts=(/usr/bin/python3 "$source/tests/deploy/replica_counts.py" --timeout 30)
rm -rf "$work" && mkdir -p "$work"

free_port() {
  /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}
export MOTIONGRAPH_BIND=127.0.0.1
MOTIONGRAPH_PORT="$(free_port)" MOTIONGRAPH_PORT_A="$(free_port)" MOTIONGRAPH_PORT_B="$(free_port)"
export MOTIONGRAPH_PORT MOTIONGRAPH_PORT_A MOTIONGRAPH_PORT_B
project="mgtest$$"
pc=(podman-compose -p "$project" -f "$compose")

down() {
  "${pc[@]}" down >"$work/down.log" 2>&1 || true
  # Whatever podman-compose left of this project (containers carry its label).
  podman ps -aq --filter "label=io.podman.compose.project=$project" | xargs -r podman rm -f >/dev/null 2>&1 || true
  podman network rm -f "${project}_default" >/dev/null 2>&1 || true
}
trap down EXIT

failures=0
check() {
  local what="$1"; shift
  if "$@"; then echo "  ok   $what"; else echo "  FAIL $what"; failures=$((failures + 1)); fi
}
container() {  # container SERVICE: the name podman-compose gave it
  podman ps -a --filter "label=io.podman.compose.project=$project" \
    --filter "label=com.docker.compose.service=$1" --format '{{.Names}}' | head -1
}
wait_healthy() {  # wait_healthy SERVICE SECONDS
  local c deadline=$((SECONDS + $2))
  c="$(container "$1")"
  while [ $SECONDS -lt $deadline ]; do
    if podman healthcheck run "$c" >/dev/null 2>&1; then return 0; fi
    sleep 0.5
  done
  podman logs "$c" 2>&1 | tail -20
  return 1
}
wait_proxy() {  # the proxy answers health (from one replica or the other)
  local deadline=$((SECONDS + $1))
  while [ $SECONDS -lt $deadline ]; do
    if "${client[@]}" --server "127.0.0.1:$MOTIONGRAPH_PORT" health >/dev/null 2>&1; then return 0; fi
    sleep 0.5
  done
  return 1
}

echo "== up: proxy on $MOTIONGRAPH_PORT, replicas on $MOTIONGRAPH_PORT_A and $MOTIONGRAPH_PORT_B"
if ! "${pc[@]}" up -d >"$work/up.log" 2>&1; then
  cat "$work/up.log"; exit 1
fi
check "server-a healthy" wait_healthy server-a 90
check "server-b healthy" wait_healthy server-b 90
check "proxy answers health" wait_proxy 30

echo "== through the proxy (nginx grpc_pass, per-call round robin)"
check "circle synthesis through the proxy" \
  "${client[@]}" --server "127.0.0.1:$MOTIONGRAPH_PORT" circle --radius 1.41 --out "$work/circle.bvh"
check "both replicas answer and serve walks" \
  "${counts[@]}" --target "127.0.0.1:$MOTIONGRAPH_PORT" --calls 20 --walks 6 --expect-replicas 2

echo "== client-side round robin to the replicas' own ports"
check "both replicas answer and serve walks" \
  "${counts[@]}" --target "ipv4:127.0.0.1:$MOTIONGRAPH_PORT_A,127.0.0.1:$MOTIONGRAPH_PORT_B" \
  --lb round_robin --calls 20 --walks 6 --expect-replicas 2

echo "== failover: server-a drains, the proxy keeps serving from server-b"
a="$(container server-a)"
# podman stop sends the stop signal (SIGTERM) and, unlike a bare kill, keeps the restart
# policy (unless-stopped) from bringing the replica back.
podman stop -t 30 "$a" >/dev/null 2>&1
code="$(podman inspect -f '{{.State.ExitCode}}' "$a")"
check "server-a exits 0 after SIGTERM (got $code)" test "$code" = 0
check "server-a logged its drain" grep -q "draining: health NOT_SERVING" <<<"$(podman logs "$a" 2>&1)"
start=$SECONDS
out="$("${counts[@]}" --target "127.0.0.1:$MOTIONGRAPH_PORT" --calls 20 --walks 6 --expect-replicas 1 || true)"
echo "$out" | sed 's/^/    /'
check "every call succeeded on server-b alone" grep -q '"stats_calls": {"server-b:[0-9]*": 20}' <<<"$out"
check "failover cost under 15 s for 32 calls ($((SECONDS - start)) s)" test $((SECONDS - start)) -lt 15

if [ "$failures" -gt 0 ]; then
  echo "compose_test: $failures check(s) failed"
  exit 1
fi
echo "compose_test: all checks passed"
