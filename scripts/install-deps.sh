#!/usr/bin/env bash
# Installs every Debian 12 package hairfab needs to build, test and benchmark.
# Idempotent: packages already present are skipped, and apt-get runs only
# when something is missing. Works as root on a fresh machine (sudo otherwise).
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libtbb-dev
  libopencv-dev
  # multi-view stereo (mvs/): the guided filter (ximgproc) and Boykov-Kolmogorov max-flow
  libopencv-contrib-dev libmaxflow-dev
  lib3mf-dev libzip-dev zlib1g-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  # geometry and the printable pipeline (DESIGN.md dependencies)
  libcgal-dev libgmp-dev libmpfr-dev libembree-dev libnanoflann-dev
  libopen3d-dev libfmt-dev libopenvdb-dev libboost-iostreams-dev
  # real clients the tests check printable meshes and synthetic captures with
  admesh prusa-slicer colmap
  # the capture test compares COLMAP's re-export with ours in a few lines of Python;
  # the COLMAP SfM test writes its feature masks with PIL
  python3 python3-pil
  # the hairfab Python module (python/), its pytest suite and its example
  python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest python3-matplotlib
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO=sudo
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
