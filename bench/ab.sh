#!/usr/bin/env bash
# Side-by-side timing of two render commands on this machine: runs A and B alternately N times
# (default 5) and prints the median render_seconds of each and their ratio B / A. The machine is
# shared and noisy; alternating puts both under the same load.
#
#   bench/ab.sh [-n N] -a "A-COMMAND" -b "B-COMMAND"
#
# Each command is a raymarch render command line without -o and --stats-json (the script adds
# them), e.g.
#   bench/ab.sh -a "build/raymarch render examples/materials.yaml" \
#               -b "build/raymarch render examples/materials.yaml --passes"
#   bench/ab.sh -a "old/raymarch render bench/headline.yaml" -b "build/raymarch render bench/headline.yaml"
set -euo pipefail
n=5 a="" b=""
while getopts "n:a:b:" opt; do
  case $opt in
    n) n=$OPTARG ;;
    a) a=$OPTARG ;;
    b) b=$OPTARG ;;
    *) exit 2 ;;
  esac
done
if [[ -z $a || -z $b ]]; then
  echo "usage: bench/ab.sh [-n N] -a \"A-COMMAND\" -b \"B-COMMAND\"" >&2
  exit 2
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
seconds() {  # command, image name
  $1 -q -o "$out/$2.exr" --stats-json "$out/$2.json" >/dev/null 2>&1
  python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['render_seconds'])" "$out/$2.json"
}
ta=() tb=()
for ((i = 0; i < n; ++i)); do
  ta+=("$(seconds "$a" a)")
  tb+=("$(seconds "$b" b)")
done
python3 - "${ta[*]}" "${tb[*]}" <<'PY'
import statistics, sys
a = [float(x) for x in sys.argv[1].split()]
b = [float(x) for x in sys.argv[2].split()]
ma, mb = statistics.median(a), statistics.median(b)
print(f"A median {ma:.3f} s  B median {mb:.3f} s  B/A {mb / ma:.3f}  ({len(a)} alternated runs each)")
PY
