#!/usr/bin/env bash
# Regenerates the README screenshots with the client's headless mode:
#   client/screenshots/make_screenshots.sh [BUILD_DIR]     (default: build)
# Starts a motiongraph-server on a free loopback port (graphs from $MOTIONGRAPH_DATA, default
# ../shared/mocap), renders three frames under xvfb-run and stops the server.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
data=${MOTIONGRAPH_DATA:-$root/../shared/mocap}
client="$build/client/motiongraph-client"
server="$build/server/motiongraph-server"
tmp=$(mktemp -d)
trap 'kill "$server_pid" 2>/dev/null || true; wait "$server_pid" 2>/dev/null || true; rm -rf "$tmp"' EXIT

"$server" --listen 127.0.0.1:0 --port-file "$tmp/port" --data "$data" --cache-dir "$tmp/cache" \
  2> "$tmp/server.log" &
server_pid=$!
for _ in $(seq 600); do [ -s "$tmp/port" ] && break; sleep 0.1; done
address="127.0.0.1:$(cat "$tmp/port")"

shot() {  # NAME ARGS...
  local name=$1
  shift
  # Exit code 3 (server unreachable) is the point of the offline shot.
  xvfb-run -a -s "-screen 0 1280x800x24" "$client" --size 1120x700 --ui-scale 1 --msaa 4 \
    --screenshot "$here/$name.png" "$@" || [ $? -eq 3 ]
  echo "$name.png: $(stat -c %s "$here/$name.png") bytes"
}

# A drawn path (a file saved from the editor) with the character mid-walk.
shot walk --server "$address" --path "$here/s_curve.json" --frames 420 --wait-summary \
  --hide-metrics --follow --camera-distance 7 --camera-pitch 0.5 --camera-yaw 2.4
# Close up: the amber rings under the planted ankle and toe.
shot contacts --server "$address" --path "$here/s_curve.json" --frames 430 --wait-summary \
  --hide-metrics --follow --camera-distance 3.5 --camera-pitch 0.55 --camera-yaw 2.4
# The parameter and metrics panels after a figure-eight.
shot panels --server "$address" --preset figure-eight --frames 600 --wait-summary \
  --follow --camera-distance 14 --camera-pitch 0.7 --camera-yaw 0.9
# Walk here, run there: a path file whose segments ask for walk and then run, coloured by kind.
shot kinds --server "$address" --path "$here/walk_run.json" --frames 580 --wait-summary \
  --hide-metrics --camera-distance 20 --camera-pitch 0.95 --camera-yaw 3.3
# Drive mode: W, then A (left), then Shift+A (run left), the arrow and the trail on the floor;
# captured at 7.33 s of motion or just after (--frames counts a drive's frames in motion time).
shot drive --server "$address" --drive "w:3,a:3,shift+a:3" --frames 440 --camera-distance 16 \
  --camera-pitch 0.9
# No server: the error is drawn and the client keeps working.
shot offline --server 127.0.0.1:9 --preset circle --hide-metrics
