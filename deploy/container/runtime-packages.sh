#!/usr/bin/env bash
# Prints, one per line, the Debian packages that provide the shared libraries the given
# executables load (ldd), so the image's runtime stage installs exactly those and no -dev
# package. Fails if a library is not found or belongs to no package.
#
#   deploy/container/runtime-packages.sh BIN...
set -euo pipefail

[ $# -gt 0 ] || { echo "usage: runtime-packages.sh BIN..." >&2; exit 2; }
if ldd "$@" | grep 'not found' >&2; then exit 1; fi
mapfile -t libs < <(ldd "$@" | awk '$2 == "=>" && $3 ~ /^\// { print $3 }' | sort -u)

# With merged /usr, ldd may name /lib/... where dpkg recorded /usr/lib/... (or the reverse):
# ask about every spelling in one dpkg-query call (one call per path is slow).
candidates=()
for lib in "${libs[@]}"; do
  real="$(readlink -f "$lib")"
  for c in "$lib" "/usr$lib" "${lib#/usr}" "$real" "/usr$real" "${real#/usr}"; do
    candidates+=("$c")
  done
done
owners="$(dpkg-query -S "${candidates[@]}" 2>/dev/null || true)"

for lib in "${libs[@]}"; do
  real="$(readlink -f "$lib")"
  pkg=""
  for c in "$lib" "/usr$lib" "${lib#/usr}" "$real" "/usr$real" "${real#/usr}"; do
    # Lines look like "libgrpc29:amd64: /usr/lib/x86_64-linux-gnu/libgrpc.so.29".
    pkg="$(awk -v p="$c" '{ path = $NF; $NF = ""; if (path == p) { print $1; exit } }' \
           <<<"$owners")"
    [ -z "$pkg" ] || break
  done
  [ -n "$pkg" ] || { echo "runtime-packages: no package owns $lib" >&2; exit 1; }
  pkg="${pkg%:}"
  echo "${pkg%%:*}"
done | sort -u
