#!/usr/bin/env bash
# The single list of system dependencies: installs every Debian 12 package brhpo needs to
# build, test and run. Idempotent and non-interactive; uses sudo when not root.
# Optional benchmark comparators (never needed to build or test) with --comparators; clang and
# its sanitizer and libFuzzer runtimes (the sanitizer/fuzz build of .ci/run and scripts/fuzz.sh)
# with --sanitizers.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git clang-format
  libbullet-dev libbullet-extras-dev      # physics (float and double builds)
  liburdfdom-dev libtinyxml2-dev          # URDF parsing (+ our own reading of <capsule>)
  libassimp-dev                           # meshes (OBJ, STL, DAE)
  libosmesa6-dev libopencv-dev ffmpeg     # headless rendering, video and image files
  libeigen3-dev                           # our neural networks
  libgtest-dev libgmock-dev
  libcli11-dev nlohmann-json3-dev libyaml-cpp-dev
)
for flag in "$@"; do
  case "$flag" in
    --comparators) packages+=(libmujoco-dev libqhull-dev libtorch-dev libopenblas0-openmp) ;;
    --sanitizers) packages+=(clang-14 libclang-rt-14-dev llvm-14) ;;
    *) echo "install-deps: unknown flag '$flag' (--comparators, --sanitizers)" >&2; exit 2 ;;
  esac
done

sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo > /dev/null || { echo "install-deps: not root and no sudo" >&2; exit 1; }
  sudo_cmd=(sudo)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2> /dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
