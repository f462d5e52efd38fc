#!/usr/bin/env bash
# Side-by-side timing of several render commands on one scene: runs each in turn, N rounds, and
# prints the median and the least render_seconds of each. bench/ab.sh for two commands with their
# ratio; this one when a comparison has more sides (builds x options), all under the same load.
#
#   bench/abn.sh N SCENE "LABEL|BINARY|OPTIONS" ...
#
# e.g. bench/abn.sh 9 bench/headline.yaml "old|old/raymarch|" "new|build/raymarch|" \
#        "oldpasses|old/raymarch|--passes" "newpasses|build/raymarch|--passes"
# SCENE may carry options too ("examples/materials.yaml --width 400 --spp 4").
set -uo pipefail
if (($# < 3)); then
  echo "usage: bench/abn.sh N SCENE \"LABEL|BINARY|OPTIONS\" ..." >&2
  exit 2
fi
n=$1 scene=$2
shift 2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
declare -A times
for ((i = 0; i < n; ++i)); do
  for spec in "$@"; do
    IFS='|' read -r label binary options <<<"$spec"
    rm -f "$out/s.json"
    # shellcheck disable=SC2086  # the scene and the options are word lists
    if ! $binary render $scene $options -q -o "$out/image.exr" --stats-json "$out/s.json" \
      >/dev/null 2>&1; then
      echo "bench/abn.sh: '$label' failed: $binary render $scene $options" >&2
      exit 1
    fi
    times[$label]+="$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['render_seconds'])" "$out/s.json") "
  done
done
for spec in "$@"; do
  IFS='|' read -r label _ _ <<<"$spec"
  python3 -c "
import statistics, sys
v = [float(x) for x in sys.argv[2].split()]
print(f'{sys.argv[1]:<16} median {statistics.median(v):.4f} s  least {min(v):.4f} s  ({len(v)} runs)')
" "$label" "${times[$label]}"
done
