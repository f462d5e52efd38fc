#!/usr/bin/env bash
# Builds the debug preset (AddressSanitizer + UndefinedBehaviorSanitizer, -O0) and runs the whole
# test suite under it; any sanitizer report fails the run. CI runs this after scripts/test.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
# Leaks inside third-party libraries (each named, with why, in the file).
export LSAN_OPTIONS=suppressions=$PWD/tests/lsan.supp
cmake --preset debug -DRAYMARCH_BENCH=OFF >/dev/null
cmake --build --preset debug
ctest --preset debug -j2
# A short fuzz run of mutated example scenes under the same build (fixed seed: the same 500 files
# each time; bench/fuzz-scenes.py --count 6000 --seed N for a longer one).
python3 bench/fuzz-scenes.py --raymarch build-debug/raymarch --count 500 --seed 1
# And of Mandelbulber settings files (the importer): tests/mandelbulber's, mutated (add
# --fract-dir /usr/share/mandelbulber2/examples and a larger --count for the long run).
python3 bench/fuzz-scenes.py --raymarch build-debug/raymarch --fract --count 200 --seed 1 \
  --timeout 30
# The same for the inputs beside the scene file (--set values and key paths, animation sections
# and --frames specs, environment-map files, the Python API's arguments); bench/fuzz-inputs.py
# --count 20000 for the long run (docs/fuzzing.md).
python3 bench/fuzz-inputs.py --raymarch build-debug/raymarch --python build/venv/bin/python \
  --count 300 --seed 1 --timeout 60  # (-O0 with sanitizers: an alias bomb's refusal takes seconds)
# The explorer's server against hostile requests, for a short slice (bench/fuzz-explorer.py runs
# longer ones: docs/fuzzing.md).
python3 bench/fuzz-explorer.py --raymarch build-debug/raymarch --seconds 30 --seed 1
