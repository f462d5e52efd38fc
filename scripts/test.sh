#!/usr/bin/env bash
# Builds raymarch and runs the whole test suite (unit, conformance, reference-image, CLI and MPI
# tests). Where nvcc is installed the build compiles the CUDA renderer too (its tests skip without
# a GPU). Then the Python package: pip builds it into a virtual environment (build/venv) and
# ctest's python test runs pytest on python/tests against it (docs/python.md).
set -euo pipefail
cd "$(dirname "$0")/.."
# The headless browser of the explorer's tests (its test is skipped, saying so, where this cannot
# install it: no root and no sudo).
if [ "$(id -u)" = 0 ] || command -v sudo >/dev/null; then
  bash scripts/install-deps.sh --tests
fi
# The CUDA renderer is compiled wherever nvcc is (its tests skip without a GPU), also on a machine
# without a GPU, whose quick-start build leaves it out.
# Without a GPU it is compiled to PTX alone (compute_80): the whole CUDA source still goes through
# nvcc and is linked, but ptxas, which takes minutes a GPU architecture, has nothing to do.
CUDA=(-DRAYMARCH_CUDA=AUTO)
if command -v nvcc >/dev/null || [ -x /usr/local/cuda/bin/nvcc ] || [ -n "${CUDACXX:-}" ]; then
  CUDA=(-DRAYMARCH_CUDA=ON)
  if [ -e /dev/nvidia0 ]; then CUDA+=(-DRAYMARCH_CUDA_ARCHITECTURES=); else CUDA+=(-DRAYMARCH_CUDA_ARCHITECTURES=80-virtual); fi
fi
cmake --preset release "${CUDA[@]}" >/dev/null
cmake --build --preset release
ctest --preset release -j2 -LE python

PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
[ -x build/venv/bin/python ] || "$PY" -m venv build/venv
build/venv/bin/pip install -q --disable-pip-version-check nanobind scikit-build-core numpy pytest \
  pillow matplotlib trimesh
# (The package's CUDA renderer is left out here: the CLI build above compiles it already.)
build/venv/bin/pip install -q --disable-pip-version-check --no-build-isolation \
  --config-settings=cmake.define.RAYMARCH_CUDA=OFF .
ctest --preset release -L python

# The instruction-count guard: the program built with AVX2 code (valgrind cannot run AVX-512)
# renders four examples under callgrind; more than 3 % above bench/icount-baseline.json fails
# (docs/PERFORMANCE.md, "The instruction-count guard").
cmake --preset icount >/dev/null
cmake --build --preset icount
python3 bench/icount.py
