#!/usr/bin/env bash
# The GPU check, for a machine with an NVIDIA GPU, in under 6 minutes on one GPU:
#   (a) the binaries: gpu-bundle/ made by scripts/gpu-bundle.sh on a build machine and carried
#       here, or else a build here (needs cmake, nvcc and the Debian dependencies);
#   (b) the CUDA conformance tests (every example against the CPU image, each launch strategy,
#       the hybrid renderer) and the GPU renderer's own tests;
#   (c) PNGs of the headline scene and the Menger example from the GPU and the CPU, compared;
#   (d) the timing table (bench/gpu_bench.cpp: CUDA events, median of 10 after a warm-up) for
#       1024x1024, 2048x2048 and 3840x2160 of bench/headline.yaml and examples/menger.yaml with each
#       launch strategy, the CPU on the same machine, and the pipelined frame sequence.
# Results go to $OUT (default gpu-check-out/): summary.txt, info.txt, nvidia-smi.txt,
# conformance.txt, gpu-bench.md, gpu-bench.csv and the PNGs. Exit status: 0 when every step
# passed, 1 otherwise (the later steps still run).
set -uo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-gpu-check-out}
mkdir -p "$OUT"
SUMMARY="$OUT/summary.txt"
: >"$SUMMARY"
status=0
log() { echo "gpu-check: $*" | tee -a "$SUMMARY"; }
step() { # name, timeout, command...: runs it, logs its status and time
  local name=$1 limit=$2
  shift 2
  local t0=$SECONDS
  timeout "$limit" "$@"
  local rc=$?
  log "$name: exit $rc in $((SECONDS - t0)) s"
  [ $rc = 0 ] || status=1
  return $rc
}

# (a) The binaries.
if [ -x gpu-bundle/bin/raymarch ] &&
  LD_LIBRARY_PATH="$PWD/gpu-bundle/lib" gpu-bundle/bin/raymarch --version >/dev/null 2>&1; then
  export LD_LIBRARY_PATH="$PWD/gpu-bundle/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
  RM=gpu-bundle/bin/raymarch TESTS=gpu-bundle/bin/raymarch_tests BENCH=gpu-bundle/bin/raymarch_gpu_bench
  log "using the carried gpu-bundle/"
else
  log "no usable gpu-bundle/: building here"
  step build 300 bash -c "cmake -S . -B build-gpu -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DRAYMARCH_CUDA=ON -DRAYMARCH_CUDA_ARCHITECTURES=native >'$OUT/build.log' 2>&1 &&
    cmake --build build-gpu --target raymarch raymarch_tests raymarch_gpu_bench >>'$OUT/build.log' 2>&1" ||
    { log "the build failed (build.log)"; exit 1; }
  RM=build-gpu/raymarch TESTS=build-gpu/tests/raymarch_tests BENCH=build-gpu/bench/raymarch_gpu_bench
fi
export RAYMARCH_SOURCE_DIR="$PWD"
nvidia-smi >"$OUT/nvidia-smi.txt" 2>&1
"$RM" info | tee "$OUT/info.txt"

# (b) Conformance.
step conformance 150 "$TESTS" \
  --gtest_filter='Renderers/RendererConformance.*cuda*:Renderers/RendererConformance.*hybrid*:GpuWorkItems.*:GpuRenderer.*:HybridRenderer.*:Backends.*' \
  >"$OUT/conformance.txt" 2>&1
grep -E "^\[  (PASSED|FAILED|SKIPPED) +\] [0-9]+ tests?|pixels bit-identical" "$OUT/conformance.txt" |
  tee -a "$SUMMARY"

# (c) Pictures from both sides, compared byte for byte.
for scene in bench/headline.yaml examples/menger.yaml; do
  name=$(basename "$scene" .yaml)
  step "render $name (cuda)" 60 "$RM" render "$scene" --backend cuda -q -o "$OUT/$name-cuda.png" \
    --stats-json "$OUT/$name-cuda.json"
  step "render $name (cpu)" 60 "$RM" render "$scene" --backend cpu -q -o "$OUT/$name-cpu.png"
  if [ ! -f "$OUT/$name-cuda.png" ]; then
    log "$name: no CUDA image"
  elif cmp -s "$OUT/$name-cuda.png" "$OUT/$name-cpu.png"; then
    log "$name: the CUDA and CPU PNGs are byte-identical"
  else
    log "$name: the CUDA and CPU PNGs differ (see conformance.txt for the per-pixel tolerance)"
  fi
done

# (d) An animation through the frame pipeline (two frames in flight on the GPU), against the CPU's
# frames; the per-frame JSON lines show in_flight and the overlap.
step "sequence (cuda)" 60 "$RM" render examples/mandelbulb_orbit.yaml --frames 0-23 --backend cuda -q \
  -o "$OUT/seq-cuda/f_%02d.png" --stats-json "$OUT/seq-cuda.jsonl"
step "sequence (cpu)" 90 "$RM" render examples/mandelbulb_orbit.yaml --frames 0-23 --backend cpu -q \
  -o "$OUT/seq-cpu/f_%02d.png"
same=0
for f in "$OUT"/seq-cpu/f_*.png; do cmp -s "$f" "$OUT/seq-cuda/$(basename "$f")" && same=$((same + 1)); done
log "sequence: $same of 24 CUDA frames byte-identical to the CPU's"

# (e) Timings.
step timing 240 "$BENCH" --backend cuda --repeat 10 --csv "$OUT/gpu-bench.csv" \
  bench/headline.yaml examples/menger.yaml >"$OUT/gpu-bench.md" 2>&1
cat "$OUT/gpu-bench.md"
log "done in $SECONDS s, status $status"
exit $status
