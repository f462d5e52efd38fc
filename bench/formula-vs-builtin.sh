#!/usr/bin/env bash
# The named formulas (iteration programs) against the built-ins they write out, in whole renders:
# examples/{mandelbox,quaternion_julia,menger}.yaml as they are and with the object replaced by
# `fractal: {formula: ...}`, rendered alternately ROUNDS times (default 9) at 640 x 480 on all
# cores; prints each pair's median render time (--stats-json) and ratios. docs/PERFORMANCE.md
# records the figures. Usage: bench/formula-vs-builtin.sh [path/to/raymarch] [rounds]
set -euo pipefail
cd "$(dirname "$0")/.."
R=${1:-build/raymarch}
ROUNDS=${2:-9}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp examples/mandelbox.yaml "$tmp/box_b.yaml"
sed 's/  mandelbox: {scale: 2, iterations: 16}/  fractal: {formula: mandelbox}/' \
  examples/mandelbox.yaml >"$tmp/box_p.yaml"
cp examples/quaternion_julia.yaml "$tmp/julia_b.yaml"
sed 's/  julia: {c: \[-0.291, -0.399, 0.339, 0.437\], iterations: 12}/  fractal: {formula: quaternion_julia}/' \
  examples/quaternion_julia.yaml >"$tmp/julia_p.yaml"
cp examples/menger.yaml "$tmp/menger_b.yaml"
sed 's/  - menger: {iterations: 4}/  - fractal: {formula: menger, iterations: 4}/' \
  examples/menger.yaml >"$tmp/menger_p.yaml"
for pair in box julia menger; do
  if cmp -s "$tmp/${pair}_b.yaml" "$tmp/${pair}_p.yaml"; then
    echo "formula-vs-builtin.sh: examples/ changed, the $pair object was not replaced" >&2
    exit 1
  fi
done
for pair in box julia menger; do
  for ((i = 0; i < ROUNDS; ++i)); do
    for v in b p; do
      "$R" render "$tmp/${pair}_$v.yaml" -o "$tmp/out.png" --width 640 --height 480 -q \
        --stats-json "$tmp/s.json"
      echo "$pair $v $(grep -o '"render_seconds": [0-9.]*' "$tmp/s.json" | cut -d' ' -f2)"
    done
  done
done >"$tmp/times"
python3 - "$tmp/times" <<'PY'
import collections, statistics as st, sys
d = collections.defaultdict(list)
for line in open(sys.argv[1]):
    p, v, t = line.split()
    d[(p, v)].append(float(t))
names = {"box": "mandelbox", "julia": "quaternion julia", "menger": "menger"}
print("| fractal | built-in (median s) | formula (median s) | ratio of medians | pairwise median |")
print("|---|---|---|---|---|")
for p in ("box", "julia", "menger"):
    b, q = d[(p, "b")], d[(p, "p")]
    pair = st.median([y / x for x, y in zip(b, q)])
    print(f"| {names[p]} | {st.median(b):.4f} | {st.median(q):.4f} | {st.median(q) / st.median(b):.2f} | {pair:.2f} |")
PY
