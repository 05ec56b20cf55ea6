#!/usr/bin/env bash
# Makes the local base image every motiongraph Containerfile starts FROM, without a registry:
# `debootstrap --variant=minbase bookworm` into a temporary directory, then `podman import`.
# Idempotent: an existing image is kept (pass --force to rebuild it).
#
#   deploy/container/make-base-image.sh [--force] [--image NAME]
#
# The image has bookworm, bookworm-updates and bookworm-security in
# /etc/apt/sources.list.d/debian.sources (like this machine), no recommends by default, no
# manuals/documentation/translations (dpkg path-exclude; copyright files stay) and no apt lists
# or caches. Needs root (debootstrap) and the packages debootstrap and podman.
#
# Environment: DEBIAN_MIRROR (default http://deb.debian.org/debian),
#              DEBIAN_SECURITY_MIRROR (default http://deb.debian.org/debian-security).
set -euo pipefail

image="${MOTIONGRAPH_BASE_IMAGE:-localhost/debian-base:bookworm}"
force=0
while [ $# -gt 0 ]; do
  case "$1" in
    --force) force=1 ;;
    --image) image="$2"; shift ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "make-base-image.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
  shift
done
mirror="${DEBIAN_MIRROR:-http://deb.debian.org/debian}"
security="${DEBIAN_SECURITY_MIRROR:-http://deb.debian.org/debian-security}"

if [ "$force" = 0 ] && podman image exists "$image"; then
  echo "make-base-image: $image already exists"
  exit 0
fi
if [ "$(id -u)" != 0 ]; then
  echo "make-base-image: debootstrap needs root (or make $image elsewhere and podman load it)" >&2
  exit 2
fi
for tool in debootstrap podman; do
  command -v "$tool" >/dev/null || {
    echo "make-base-image: $tool missing: run deploy/install-deps.sh" >&2; exit 2; }
done

root="$(mktemp -d /var/tmp/motiongraph-base.XXXXXX)"
trap 'rm -rf "$root"' EXIT
echo "make-base-image: debootstrap --variant=minbase bookworm into $root (from $mirror)"
start=$SECONDS
debootstrap --variant=minbase bookworm "$root" "$mirror" >"$root.log" 2>&1 || {
  tail -20 "$root.log" >&2; rm -f "$root.log"; exit 1; }
rm -f "$root.log"

rm -f "$root/etc/apt/sources.list"
cat >"$root/etc/apt/sources.list.d/debian.sources" <<EOF
Types: deb
URIs: $mirror
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: $security
Suites: bookworm-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
cat >"$root/etc/apt/apt.conf.d/90motiongraph" <<'EOF'
APT::Install-Recommends "false";
APT::Install-Suggests "false";
EOF
# Images need no manuals, documentation (copyright files stay) or translations.
cat >"$root/etc/dpkg/dpkg.cfg.d/90motiongraph-excludes" <<'EOF'
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/info/*
path-exclude /usr/share/locale/*
path-include /usr/share/locale/locale.alias
EOF
find "$root/usr/share/doc" -mindepth 1 -not -name copyright -not -type d -delete
rm -rf "$root"/usr/share/man/* "$root"/usr/share/info/*
rm -rf "$root"/var/lib/apt/lists/* "$root"/var/cache/apt/archives/*.deb \
  "$root"/var/cache/apt/*.bin "$root"/var/log/apt/* "$root"/tmp/*
# The build host's identity does not belong in an image.
: >"$root/etc/hostname"
: >"$root/etc/resolv.conf"

tar --numeric-owner -C "$root" -c . |
  podman import -q --change 'CMD ["/bin/bash"]' --change 'ENV LANG=C.UTF-8' - "$image" >/dev/null
echo "make-base-image: made $image in $((SECONDS - start)) s"
