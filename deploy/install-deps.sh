#!/usr/bin/env bash
# Installs every build, test and run-time dependency of motiongraph from Debian 12 (bookworm)
# packages. Idempotent: packages already present are skipped, so a second run does nothing.
#
#   deploy/install-deps.sh            # everything (server, client, tests, fuzzing)
#   deploy/install-deps.sh --server   # only what a server build needs (container build stage)
set -euo pipefail

server_only=0
for arg in "$@"; do
  case "$arg" in
    --server) server_only=1 ;;
    -h|--help) sed -n '2,7p' "$0"; exit 0 ;;
    *) echo "install-deps.sh: unknown option '$arg'" >&2; exit 2 ;;
  esac
done

# Build tools and the product's libraries.
packages=(
  build-essential cmake ninja-build pkg-config git ca-certificates
  libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler grpc-proto
  libabsl-dev libglm-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-grpcio python3-protobuf
)
if [ "$server_only" = 0 ]; then
  packages+=(
    # Desktop client: GLFW window, Dear ImGui (with its GLFW/OpenGL3 backends), GL loader, PNG.
    libglfw3-dev libimgui-dev libepoxy-dev libstb-dev libgl1-mesa-dri libegl1 libgl1
    # Headless GUI tests.
    xvfb xauth
    # libFuzzer targets (MOTIONGRAPH_FUZZ=ON).
    clang-14 libclang-rt-14-dev
    # Manifest checks.
    yamllint
  )
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

echo "install-deps: installing ${#missing[@]} package(s): ${missing[*]}"
sudo=""
if [ "$(id -u)" != 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
