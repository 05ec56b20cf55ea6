#!/usr/bin/env bash
# Builds the motiongraph-server image (and optionally the nginx proxy image) with podman, on a
# machine with no container registry:
#
#   1. as root, makes sure /etc/containers/containers.conf has the two settings podman needs on
#      this kind of machine (configure-podman.py: idempotent, keeps everything else);
#   2. makes the base image localhost/debian-base:bookworm with debootstrap if it is missing
#      (make-base-image.sh);
#   3. podman build of deploy/container/Containerfile with the repository as context.
#
# Usage: deploy/container/build-image.sh [options]
#   --mocap DIR|download|none  graphs baked from DIR (default $MOTIONGRAPH_DATA, else
#                              ../shared/mocap beside the repository), fetched from CMU during
#                              the build, or none (mount graphs/mocap at run time)
#   --graphs "SPEC..."         graphs to bake (NAME=SUBDIR:GLOB@FPS; default walk-run); with your
#                              own mocap, e.g. --mocap ~/mocap --graphs "mine=bvh:*@30"
#   --bake-flags "FLAGS"       more `motiongraph build` flags for the baked graphs, e.g.
#                              "--bvh-scale 0.0254 --up-axis z --labels auto" (units, up axis,
#                              --amc-fps; --threshold and --labels replace the server's auto and
#                              subject-16 labels; the rate comes from each SPEC's @FPS)
#   --tag NAME                 image name (default localhost/motiongraph-server:dev)
#   --proxy                    also build the proxy image (deploy/nginx)
#   --proxy-only               build only the proxy image
#   --proxy-tag NAME           its name (default localhost/motiongraph-proxy:dev)
#   --no-cache                 rebuild every layer (a cold build; the base image is kept)
#   --jobs N                   compile jobs inside the build (default: all cores)
#   --iidfile FILE             write the server image's ID to FILE
# Prints the build time and the image size at the end.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
tag="localhost/motiongraph-server:dev"
proxy_tag="localhost/motiongraph-proxy:dev"
base="${MOTIONGRAPH_BASE_IMAGE:-localhost/debian-base:bookworm}"
mocap="${MOTIONGRAPH_DATA:-$(cd "$repo/.." && pwd)/shared/mocap}"
graphs="" bake_flags=""
server=1 proxy=0
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --mocap) mocap="$2"; shift ;;
    --graphs) graphs="$2"; shift ;;
    --bake-flags) bake_flags="$2"; shift ;;
    --tag) tag="$2"; shift ;;
    --proxy) proxy=1 ;;
    --proxy-only) proxy=1 server=0 ;;
    --proxy-tag) proxy_tag="$2"; shift ;;
    --no-cache) extra+=(--no-cache) ;;
    --jobs) extra+=(--build-arg "JOBS=$2"); shift ;;
    --iidfile) extra+=(--iidfile "$2"); shift ;;
    -h|--help) sed -n '2,28p' "$0"; exit 0 ;;
    *) echo "build-image.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
  shift
done

command -v podman >/dev/null || {
  echo "build-image: podman missing: run deploy/install-deps.sh" >&2; exit 2; }
if [ "$(id -u)" = 0 ]; then
  /usr/bin/python3 "$here/configure-podman.py"
elif ! /usr/bin/python3 "$here/configure-podman.py" --check >/dev/null; then
  echo "build-image: warning: /etc/containers/containers.conf lacks the ulimit/runc settings;" \
       "run 'sudo deploy/container/configure-podman.py' if podman fails" >&2
fi
MOTIONGRAPH_BASE_IMAGE="$base" "$here/make-base-image.sh"

start=$SECONDS
if [ "$server" = 1 ]; then
  case "$mocap" in
    download|none) mode="$mocap"; context="$here/no-mocap" ;;
    *)
      mode=context; context="$mocap"
      # The default graph needs CMU subject 16; graphs of your own need only their folders
      # (bake-graphs.sh names a missing one).
      if [ -z "$graphs" ] && [ ! -f "$context/16/16.asf" ]; then
        echo "build-image: no mocap at '$context' (expected 16/16.asf there for the default" \
             "walk-run graph)." >&2
        echo "  Use --mocap DIR, --mocap download (deploy/fetch-cmu-mocap.sh in the build)," >&2
        echo "  --graphs for your own mocap in DIR, or --mocap none (mount graphs or mocap at" >&2
        echo "  run time)." >&2
        exit 2
      fi
      if [ ! -d "$context" ] || [ -z "$(ls -A "$context")" ]; then
        echo "build-image: --mocap '$context' is not a directory with mocap in it." >&2
        exit 2
      fi ;;
  esac
  args=(--format docker --layers -f "$here/Containerfile"
        --ignorefile "$here/Containerfile.dockerignore"
        --build-context "mocap=$context" --build-arg "MOCAP=$mode"
        --build-arg "BASE_IMAGE=$base" -t "$tag")
  # Which source the image holds (the build copies the working tree as it is): the commit,
  # with "-dirty" when the tree had uncommitted edits. `podman inspect` shows it.
  revision="$(git -C "$repo" rev-parse HEAD 2>/dev/null || echo unknown)"
  if [ "$revision" != unknown ] && [ -n "$(git -C "$repo" status --porcelain 2>/dev/null)" ]; then
    revision="$revision-dirty"
  fi
  args+=(--label "org.opencontainers.image.revision=$revision")
  [ -z "$graphs" ] || args+=(--build-arg "GRAPHS=$graphs")
  [ -z "$bake_flags" ] || args+=(--build-arg "BAKE_BUILD_FLAGS=$bake_flags")
  echo "build-image: building $tag from $revision (graphs: $mode${context:+ from $context})"
  podman build "${args[@]}" "${extra[@]}" "$repo"
fi
if [ "$proxy" = 1 ]; then
  no_cache=()
  for a in "${extra[@]}"; do [ "$a" != --no-cache ] || no_cache=(--no-cache); done
  echo "build-image: building $proxy_tag"
  podman build --format docker --layers --build-arg "BASE_IMAGE=$base" "${no_cache[@]}" \
    -t "$proxy_tag" "$repo/deploy/nginx"
fi
elapsed=$((SECONDS - start))
echo "build-image: done in ${elapsed} s"
[ "$server" = 0 ] || podman image ls --format '{{.Repository}}:{{.Tag}} {{.Size}}' "$tag"
[ "$proxy" = 0 ] || podman image ls --format '{{.Repository}}:{{.Tag}} {{.Size}}' "$proxy_tag"
