#!/usr/bin/env bash
# Side-by-side speed comparison against Mandelbulber 2 on the headline scene: bench/headline.yaml
# (raymarch) and bench/headline.fract (the same scene matched in Mandelbulber 2.20).
#
# Renders both alternately, N times each (default 3), on all cores, prints every time and the
# median ratio (Mandelbulber time / raymarch time), and saves both images in bench/out/.
#
#   bench/compare-mandelbulber.sh [-n N] [--images] [--out DIR]
#
#   -n N       repeats (default 3); run i renders Mandelbulber first when i is odd, raymarch first
#              when i is even, so that neither always runs on a "warmer" or quieter machine
#   --images   also write the 400-pixel images committed in docs/images/ (peer-mandelbulber.png,
#              peer-raymarch.png, peer-difference.png); needs ImageMagick
#   --out DIR  where the images, logs and results go (default bench/out, git-ignored)
#
# Environment: RAYMARCH (default build/raymarch, the README's release build:
#   cmake --preset release && cmake --build --preset release --target raymarch),
#   RAYMARCH_COMMIT (the commit it was built from, for the report; default this checkout's HEAD),
#   MANDELBULBER (default mandelbulber2), THREADS (default nproc).
#
# Times. "render" is each program's own measurement of its render: raymarch's render_seconds
# (--stats-json: tracing and shading, after the scene is parsed, before the PNG is written) and
# Mandelbulber's "total time" (printed when its render job finishes, before the PNG is saved; it
# has 0.1 s resolution). "wall" is the whole process, start to exit (Mandelbulber's includes
# starting Qt, loading its settings and textures and saving the PNG). "cpu" is user + system
# seconds of the process: on a machine shared with other work it varies less than the clock times.
# The headline ratio is the median, over the runs, of Mandelbulber render / raymarch render (each
# run's two renders are adjacent in time, so they see similar load); the ratios of the medians and
# of wall and CPU time are printed too.
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."

repeats=3
images=0
out=bench/out
while [ $# -gt 0 ]; do
  case "$1" in
    -n|--repeats) repeats="$2"; shift 2 ;;
    --images) images=1; shift ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) echo "unknown argument: $1 (try --help)" >&2; exit 2 ;;
  esac
done
case "$repeats" in ''|*[!0-9]*|0) echo "-n needs a positive integer" >&2; exit 2 ;; esac

raymarch=${RAYMARCH:-build/raymarch}
mandelbulber=${MANDELBULBER:-mandelbulber2}
threads=${THREADS:-$(nproc)}
scene=bench/headline.yaml
fract=bench/headline.fract

if [ ! -x "$raymarch" ]; then
  echo "no raymarch binary at $raymarch; build it with" >&2
  echo "  cmake --preset release && cmake --build --preset release --target raymarch" >&2
  exit 1
fi
command -v "$mandelbulber" > /dev/null || { echo "no $mandelbulber on PATH" >&2; exit 1; }

mkdir -p "$out"
# Mandelbulber 2.20 ignores the comment after each setting's semicolon; later versions read text
# there as a parameter script, so render a copy without the comments.
sed 's/;.*$/;/' "$fract" > "$out/headline-stripped.fract"

mb_version=$("$mandelbulber" --version 2>/dev/null | grep -m1 -o 'Mandelbulber [0-9.]*' || true)
rm_version=$("$raymarch" --version 2>/dev/null | head -1 || true)
# The commit the raymarch binary was built from: RAYMARCH_COMMIT, else this checkout's HEAD (and
# whether src/ has uncommitted changes, which a build of the working tree includes).
commit=${RAYMARCH_COMMIT:-}
if [ -z "$commit" ]; then
  commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
  if [ -n "$(git status --porcelain --untracked-files=no -- src 2>/dev/null)" ]; then
    commit="$commit + uncommitted changes in src/"
  fi
fi
cpu=$(lscpu 2>/dev/null | sed -n 's/^Model name: *//p' | head -1)

echo "machine:      ${cpu:-unknown CPU}, $(nproc) cores; $threads threads for each renderer"
echo "date:         $(date -u '+%Y-%m-%d %H:%M UTC')"
echo "raymarch:     $raymarch ($rm_version, commit $commit)"
echo "mandelbulber: $mandelbulber (${mb_version:-unknown version})"
echo "scene:        $scene vs $fract, 1024 x 1024, $repeats runs each"
echo

# Seconds from Mandelbulber's last "total time: ..." ("12.3s", or with "m"/"h" parts).
mb_render_seconds() {
  grep -a -o 'total time: [0-9hms. ]*' "$1" | tail -1 | sed 's/total time: //' |
    awk '{ t = 0; for (i = 1; i <= NF; i++) { v = $i + 0;
           if ($i ~ /h$/) t += 3600 * v; else if ($i ~ /m$/) t += 60 * v; else t += v }
           printf "%.2f\n", t }'
}

run_mandelbulber() {  # run index
  local log="$out/mandelbulber-$1.log" tf="$out/mandelbulber-$1.time"
  rm -f "$out/mandelbulber.png"
  local TIMEFORMAT='%R %U %S'
  { time QT_QPA_PLATFORM=offscreen "$mandelbulber" -n -C -o "$out/mandelbulber" -f png \
      -O "limit_CPU_cores=$threads" "$out/headline-stripped.fract" > "$log" 2>&1; } 2> "$tf"
  [ -s "$out/mandelbulber.png" ] || { echo "Mandelbulber wrote no image; see $log" >&2; exit 1; }
  mb_render[$1]=$(mb_render_seconds "$log")
  read -r w u s < "$tf"
  mb_wall[$1]=$w
  mb_cpu[$1]=$(awk -v u="$u" -v s="$s" 'BEGIN { printf "%.2f", u + s }')
}

run_raymarch() {  # run index
  local log="$out/raymarch-$1.log" tf="$out/raymarch-$1.time" js="$out/raymarch-$1.json"
  local TIMEFORMAT='%R %U %S'
  { time "$raymarch" render "$scene" -o "$out/raymarch.png" -q --threads "$threads" \
      --stats-json "$js" > "$log" 2>&1; } 2> "$tf"
  rm_render[$1]=$(sed -n 's/.*"render_seconds": *\([0-9.eE+-]*\).*/\1/p' "$js" |
                  awk '{ printf "%.3f", $1 }')
  read -r w u s < "$tf"
  rm_wall[$1]=$w
  rm_cpu[$1]=$(awk -v u="$u" -v s="$s" 'BEGIN { printf "%.2f", u + s }')
}

median() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END {
  if (NR % 2) printf "%.3f", v[(NR + 1) / 2]; else printf "%.3f", (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", a / b }'; }

declare -a mb_render mb_wall mb_cpu rm_render rm_wall rm_cpu load first r_render r_wall r_cpu
printf '%-4s %-12s %-5s | %-31s | %-31s | %s\n' "run" "first" "load" \
  "Mandelbulber render/wall/cpu s" "raymarch render/wall/cpu s" "ratio render (wall, cpu)"
for ((i = 1; i <= repeats; i++)); do
  load[$i]=$(cut -d' ' -f1 /proc/loadavg 2>/dev/null || echo '?')
  if ((i % 2)); then first[$i]=Mandelbulber; run_mandelbulber "$i"; run_raymarch "$i"
  else first[$i]=raymarch; run_raymarch "$i"; run_mandelbulber "$i"; fi
  r_render[$i]=$(ratio "${mb_render[$i]}" "${rm_render[$i]}")
  r_wall[$i]=$(ratio "${mb_wall[$i]}" "${rm_wall[$i]}")
  r_cpu[$i]=$(ratio "${mb_cpu[$i]}" "${rm_cpu[$i]}")
  printf '%-4s %-12s %-5s | %8s %8s %8s        | %8s %8s %8s        | %s (%s, %s)\n' \
    "$i" "${first[$i]}" "${load[$i]}" "${mb_render[$i]}" "${mb_wall[$i]}" "${mb_cpu[$i]}" \
    "${rm_render[$i]}" "${rm_wall[$i]}" "${rm_cpu[$i]}" "${r_render[$i]}" "${r_wall[$i]}" "${r_cpu[$i]}"
done

m_mb=$(median "${mb_render[@]}"); m_rm=$(median "${rm_render[@]}")
m_mbw=$(median "${mb_wall[@]}"); m_rmw=$(median "${rm_wall[@]}")
m_mbc=$(median "${mb_cpu[@]}"); m_rmc=$(median "${rm_cpu[@]}")
echo
echo "median Mandelbulber: render $m_mb s, wall $m_mbw s, cpu $m_mbc s"
echo "median raymarch:     render $m_rm s, wall $m_rmw s, cpu $m_rmc s"
echo "median ratio Mandelbulber / raymarch, render time: $(median "${r_render[@]}")" \
     "(ratio of the medians: $(ratio "$m_mb" "$m_rm"))"
echo "median ratio, wall time: $(median "${r_wall[@]}");" \
     "cpu time: $(median "${r_cpu[@]}")"

{
  echo "| run | first | load | Mandelbulber render s | wall s | cpu s | raymarch render s | wall s | cpu s | ratio (render) | ratio (wall) | ratio (cpu) |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
  for ((i = 1; i <= repeats; i++)); do
    echo "| $i | ${first[$i]} | ${load[$i]} | ${mb_render[$i]} | ${mb_wall[$i]} | ${mb_cpu[$i]} | ${rm_render[$i]} | ${rm_wall[$i]} | ${rm_cpu[$i]} | ${r_render[$i]} | ${r_wall[$i]} | ${r_cpu[$i]} |"
  done
  echo "| median | | | $m_mb | $m_mbw | $m_mbc | $m_rm | $m_rmw | $m_rmc | $(median "${r_render[@]}") | $(median "${r_wall[@]}") | $(median "${r_cpu[@]}") |"
} > "$out/results.md"
echo
echo "images: $out/mandelbulber.png, $out/raymarch.png; table: $out/results.md"

# Image comparison (ImageMagick): small copies, side by side, absolute difference, and how many
# pixels are sky in one image and fractal in the other (the sky is blue-grey, the fractal grey).
if command -v convert > /dev/null && command -v compare > /dev/null; then
  convert "$out/mandelbulber.png" -resize 400x400 -strip "$out/peer-mandelbulber.png"
  convert "$out/raymarch.png" -resize 400x400 -strip "$out/peer-raymarch.png"
  convert "$out/peer-mandelbulber.png" "$out/peer-raymarch.png" +append -strip "$out/peer-side-by-side.png"
  convert "$out/mandelbulber.png" "$out/raymarch.png" -compose difference -composite \
    -colorspace gray -auto-level -resize 400x400 -strip "$out/peer-difference.png"
  sky_mask() {  # white where the pixel is saturated (the sky, HSL saturation 0.5), black on grey
    convert "$1" -colorspace HSL -channel G -separate +channel -threshold 25% "$2"
  }
  sky_mask "$out/mandelbulber.png" "$out/sky-mandelbulber.png"
  sky_mask "$out/raymarch.png" "$out/sky-raymarch.png"
  differ=$(compare -metric AE "$out/sky-mandelbulber.png" "$out/sky-raymarch.png" null: 2>&1 || true)
  cover_mb=$(convert "$out/sky-mandelbulber.png" -format '%[fx:100*(1-mean)]' info:)
  cover_rm=$(convert "$out/sky-raymarch.png" -format '%[fx:100*(1-mean)]' info:)
  mae=$(compare -metric MAE "$out/mandelbulber.png" "$out/raymarch.png" null: 2>&1 | sed 's/.*(\(.*\))/\1/' || true)
  printf 'fractal covers %.1f%% of the frame (Mandelbulber) and %.1f%% (raymarch); sky/fractal differ in %s pixels of %s; mean absolute difference %s (0..1)\n' \
    "$cover_mb" "$cover_rm" "$differ" "$((1024 * 1024))" "$mae"
  if ((images)); then
    cp "$out"/peer-{mandelbulber,raymarch,difference}.png docs/images/
    echo "wrote docs/images/peer-{mandelbulber,raymarch,difference}.png"
  fi
elif ((images)); then
  echo "--images needs ImageMagick (convert, compare)" >&2
  exit 1
fi
