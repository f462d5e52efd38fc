#!/usr/bin/env bash
# Regenerates the gallery images docs/images/NAME.png (320 px wide) from examples/NAME.yaml, with
# the commands docs/gallery.md lists. Usage: scripts/render-gallery.sh [path/to/raymarch]
# (default: build/raymarch, the release preset's binary). Takes about half a minute on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
RAYMARCH=${1:-build/raymarch}
if [[ ! -x $RAYMARCH ]]; then
  echo "render-gallery.sh: no raymarch binary at '$RAYMARCH' (build it first, or pass its path)" >&2
  exit 1
fi
mkdir -p docs/images

# name, height at 320 px wide (the file's own aspect ratio), extra options
gallery=(
  "mandelbulb 320 --spp 4"
  "materials 180 --spp 16"
  "glow_fog 180 --spp 4"
  "path_traced 240 --spp 64"
  "studio 180 --spp 16"
  "menger 240 --spp 4"
  "spheres_and_menger 240 --spp 4"
  "sphere_menger_intersection 240 --spp 4"
  "shadows 240 --spp 4"
  "depth_of_field 200"
  "mandelbox 240 --spp 4"
  "quaternion_julia 240 --spp 4"
  "sierpinski_tetrahedron 240 --spp 4"
  "octahedral_kifs 240 --spp 4"
  "icosahedral_kifs 240 --spp 4"
  "menger_kifs 240 --spp 4"
  "amazing_box 240 --spp 4"
  "mandelbox_negative 240 --spp 4"
  "bulbbox 240 --spp 4"
  "menger_mandelbox 240 --spp 4"
  "juliabulb 240 --spp 4"
  "mandelbulb_morph 240 --spp 4"
  "quaternion_mandelbrot 240 --spp 4"
  "apollonian 240 --spp 4"
  "pseudo_kleinian 240 --spp 4"
  "primitives 180 --spp 4"
  "csg 180 --spp 4"
  "repetition 180 --spp 4"
  "coloring 160 --spp 4"
  "palette 320 --spp 4"
  "ambient_occlusion 240 --spp 4"
  "fog_and_sky 180 --spp 4"
)

for entry in "${gallery[@]}"; do
  read -r name height extra <<<"$entry"
  # shellcheck disable=SC2086  # $extra is a list of options
  cmd=("$RAYMARCH" render "examples/$name.yaml" -o "docs/images/$name.png" --width 320
       --height "$height" $extra)
  echo "${cmd[*]}"
  "${cmd[@]}"
done

# Animations: every other frame into a temporary directory, then a GIF (docs/images/NAME.gif, at
# the scene's fps, so twice the speed) and a contact sheet of 16 of those frames (NAME.png).
# Needs ffmpeg for the GIFs.
animations=(
  "mandelbulb_orbit --width 200 --spp 2"
  "menger_flyin --width 200 --spp 2"
  "dof_focus_pull --width 240 --spp 8"
)
frames=$(mktemp -d)
trap 'rm -rf "$frames"' EXIT
for entry in "${animations[@]}"; do
  read -r name extra <<<"$entry"
  # shellcheck disable=SC2086  # $extra is a list of options
  cmd=("$RAYMARCH" render "examples/$name.yaml" --frames 0-95:2 $extra -o "$frames/${name}_%04d.png"
       --video "docs/images/$name.gif" --contact-sheet "docs/images/$name.png" --progress none)
  echo "${cmd[*]}"
  "${cmd[@]}"
done

# Every example should be in the gallery.
for f in examples/*.yaml; do
  name=$(basename "$f" .yaml)
  [[ -f docs/images/$name.png ]] || echo "render-gallery.sh: warning: $f is not in the gallery" >&2
done
