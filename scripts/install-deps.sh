#!/usr/bin/env bash
# Installs everything raymarch needs to build and test, from Debian 12 packages; with --tests,
# also the headless browser the explorer's tests drive (scripts/test.sh asks for it), which the
# quick start does not need.
set -euo pipefail
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO=sudo; fi
packages=(
  build-essential cmake ninja-build pkg-config
  ccache            # rebuilds reuse what was compiled before
  libyaml-cpp-dev   # scene files
  libcli11-dev      # command line
  libpng-dev        # PNG output
  libopenexr-dev    # OpenEXR output and environment maps
  libgtest-dev      # tests
  libbenchmark-dev  # kernel benchmarks
  libxsimd-dev      # SIMD packets
  python3-matplotlib  # bench/plot-scaling.py
  valgrind          # the tests' instruction-count check (bench/icount.py)
  ffmpeg            # --video (the program runs without it; the video tests need it)
  libopenmpi-dev openmpi-bin  # cluster rendering under mpirun (optional at build time)
  python3-dev python3-venv python3-pip  # the Python package (pip install .; docs/python.md)
  libcpp-httplib-dev  # the explorer's web server (raymarch explore)
  nlohmann-json3-dev  # the explorer's requests and answers (JSON)
  libturbojpeg0-dev   # the explorer's frames (JPEG)
  lib3mf-dev          # 3MF meshes (raymarch mesh -o model.3mf)
  libfreetype-dev fonts-dejavu-core  # the text shape: a font's outlines, and its default font
)
if [ "${1:-}" = "--tests" ]; then
  packages+=(chromium chromium-driver python3-selenium)  # the explorer's tests in a browser
fi
missing=()
for p in "${packages[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi
