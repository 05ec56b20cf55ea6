#!/bin/bash
# Z-up BVH from a real tool: exports subject 16's 24 walks as BVH, has Blender
# re-export them (Blender writes BVH in its own Z-up world), builds a graph
# from each set (the Blender one with --up-axis z, and once without it) and
# follows the circle, line and figure-eight on both. Needs Blender (Debian's
# `blender`); not a test: its numbers go in the README.
#
#   tests/bench/blender_zup_check.sh build/server/motiongraph [WORK_DIR]
set -euo pipefail
mg=$(realpath "$1")
work=${2:-$(mktemp -d)}
data=${MOTIONGRAPH_DATA:-$(dirname "$0")/../../../shared/mocap}
here=$(dirname "$(realpath "$0")")
command -v blender >/dev/null || { echo "blender is not installed" >&2; exit 2; }
mkdir -p "$work"
"$mg" import "$data/16" --clips '16_1[1-9],16_2[0-9],16_3[0-2],16_47,16_58' \
  --export-bvh "$work/y" --quiet >/dev/null
blender -b --factory-startup --python "$here/blender_reexport.py" -- \
  "$work/y" "$work/z" 2>&1 | grep -c '^exported' | sed 's/^/Blender re-exported: /'
"$mg" build --data "$work/y" --out "$work/y.mgraph" --quiet | grep 'frames kept'
"$mg" build --data "$work/z" --up-axis z --out "$work/z.mgraph" --quiet | grep 'frames kept'
echo "without --up-axis z:"
"$mg" build --data "$work/z" --out "$work/z-as-y.mgraph" --quiet 2>&1 |
  grep -E 'frames kept|warning' || true
for g in y z; do
  for p in "--circle 1.41" "--line 14.1" "--figure-eight 1.5"; do
    # shellcheck disable=SC2086
    out=$("$mg" synth --graph "$work/$g.mgraph" $p --out "$work/o.bvh") &&
      code=0 || code=$?
    rms=$(grep -o 'RMS deviation [0-9.]* m' <<<"$out" || echo "no RMS")
    echo "$g-up files, $p: $rms (synth exit code $code)"
  done
done
