#!/usr/bin/env bash
# Bakes motion graph files for the container image (the Containerfile's `graphs` stage), with
# the offline CLI `motiongraph build`.
#
#   bake-graphs.sh --mode context|download|none --mocap DIR --out DIR --cli PATH
#                  [--labels FILE] [SPEC...]
#
# SPEC is the server's --build syntax NAME=SUBDIR:GLOB@FPS; without SPECs, $GRAPHS
# (space-separated) is used. Each becomes OUT/NAME.mgraph, which the server loads from --graphs
# instead of building it at start; --labels labels the clips as the server does with its
# built-in labels (deploy/graphs/subject16.labels), so a baked graph equals a built one. Modes:
#   context   DIR already holds the mocap (the `mocap` build context); an empty DIR is an error
#   download  fetch CMU's files into DIR with deploy/fetch-cmu-mocap.sh (checksummed)
#   none      bake nothing; OUT stays empty (mount graphs or mocap at run time)
set -euo pipefail
set -f  # Globs in SPECs are for the mocap loader, not for this shell.

mode="" mocap="" out="" cli="" labels=""
specs=()
while [ $# -gt 0 ]; do
  case "$1" in
    --mode) mode="$2"; shift ;;
    --mocap) mocap="$2"; shift ;;
    --out) out="$2"; shift ;;
    --cli) cli="$2"; shift ;;
    --labels) labels="$2"; shift ;;
    -*) echo "bake-graphs: unknown option '$1'" >&2; exit 2 ;;
    *) specs+=("$1") ;;
  esac
  shift
done
[ -n "$mode" ] && [ -n "$mocap" ] && [ -n "$out" ] && [ -n "$cli" ] || {
  sed -n '2,16p' "$0" >&2; exit 2; }
if [ "${#specs[@]}" -eq 0 ]; then read -r -a specs <<<"${GRAPHS:-}"; fi
mkdir -p "$out"

case "$mode" in
  none)
    echo "bake-graphs: MOCAP=none: no graphs baked; mount NAME.mgraph files at" \
         "/srv/motiongraph/graphs or mocap at /data/mocap when running"
    exit 0 ;;
  download)
    if ! command -v curl >/dev/null && ! command -v wget >/dev/null; then
      apt-get update -qq && apt-get install -y -qq --no-install-recommends curl >/dev/null
    fi
    "$(dirname "$0")/../fetch-cmu-mocap.sh" "$mocap" ;;
  context) ;;
  *) echo "bake-graphs: --mode must be context, download or none (got '$mode')" >&2; exit 2 ;;
esac
[ "${#specs[@]}" -gt 0 ] || { echo "bake-graphs: no graph SPEC given" >&2; exit 2; }

for spec in "${specs[@]}"; do
  # NAME=SUBDIR:GLOB@FPS with SUBDIR: and @FPS optional, as in ParseGraphBuildSpec.
  if [[ ! "$spec" =~ ^([A-Za-z0-9._-]{1,64})=(([^:]*):)?([^@]*)(@([0-9.]+))?$ ]]; then
    echo "bake-graphs: '$spec' is not NAME=SUBDIR:GLOB@FPS" >&2; exit 2
  fi
  name="${BASH_REMATCH[1]}" subdir="${BASH_REMATCH[3]}" glob="${BASH_REMATCH[4]}"
  fps="${BASH_REMATCH[6]:-30}"
  data="$mocap${subdir:+/$subdir}"
  if [ -z "$(ls -A "$data" 2>/dev/null)" ]; then
    echo "bake-graphs: graph $name needs mocap in $data, which is empty or missing." >&2
    echo "  Pass --build-context mocap=DIR (a directory like shared/mocap), or build with" >&2
    echo "  --build-arg MOCAP=download, or MOCAP=none and mount graphs at run time." >&2
    exit 1
  fi
  # The server's build options (threshold auto, mirrored when the skeleton allows), so a baked
  # graph equals one the server builds; BAKE_BUILD_FLAGS adds the CLI's others (--bvh-scale,
  # --amc-fps).
  # --threshold and --labels in BAKE_BUILD_FLAGS replace the server's (e.g. "--labels auto" for
  # your own takes, which the built-in subject-16 labels do not name).
  read -r -a extra <<<"${BAKE_BUILD_FLAGS:-}"
  given() { [[ " ${extra[*]} " =~ \ $1[=\ ] ]]; }
  args=(build --data "$data" --fps "$fps" --out "$out/$name.mgraph" --quiet)
  given --threshold || args+=(--threshold auto)
  args+=("${extra[@]}")
  [ -z "$glob" ] || args+=(--clips "$glob")
  [ -z "$labels" ] || given --labels || args+=(--labels "$labels")
  echo "bake-graphs: $name from $data ${glob:+clips $glob }at $fps Hz"
  "$cli" "${args[@]}"
done
ls -l "$out"
