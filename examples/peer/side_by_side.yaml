# The Mandelbox side by side with Mandelbulber 2.20: this scene and examples/peer/side_by_side.fract
# are the same fractal seen by the same camera, for docs/gallery.md ("Side by side with
# Mandelbulber 2", docs/images/side-mandelbulber.png: Mandelbulber left, raymarch right).
# It lives in examples/peer/, not examples/, so that the reference-image tests (which read the
# *.yaml files of examples/ only, not its subfolders) leave it alone. Render, from the repository root:
#
#   ./build/raymarch render examples/peer/side_by_side.yaml -o side-raymarch.png --threads 2
#   QT_QPA_PLATFORM=offscreen mandelbulber2 -n -o side-mb -f png -O limit_CPU_cores=2 \
#       examples/peer/side_by_side.fract      # writes side-mb.png
#
# Matched setting by setting (the .fract says how, line by line): the formula (Mandelbulber's
# "Mandelbox", formula 8: scale 2, folding limit 1 (fold value 2), min radius 0.5, fixed radius 1,
# 16 iterations, bailout 100, its analytic linear estimate |z| / dr), the surface threshold (pixel
# epsilon 1 = detail_level 1), the step (step_factor 0.9 = DE_factor 0.9), the camera (position,
# target, z up, vertical fov 40 = Mandelbulber fov 2 tan(20 deg) = 0.72794), 640 x 480 with 4
# samples per pixel (Mandelbulber: 2 x 2 anti-aliasing), and the key light (direction, colour,
# soft shadows of angular radius atan(1/16) = shadows_cone_angle 3.576). The rest is each
# renderer's own look, set by eye to be alike: this file is our usual look (examples/mandelbox.yaml:
# the ACES tone map, orbit-trap colouring, ambient occlusion, a cool fill light), the .fract uses
# Mandelbulber's fold colouring through a similar gradient, its fast ambient occlusion, and no fill
# light (its auxiliary lights are point lights).
render:
  width: 640
  height: 480
  spp: 4                      # = Mandelbulber's antialiasing_size 2 (2 x 2 samples)
  step_factor: 0.9            # = DE_factor 0.9
camera:
  position: [14.5, -19.5, 10.2]
  target: [0.0, 0.0, -1.0]
  up: [0, 0, 1]
  fov: 40                     # vertical; = Mandelbulber fov 0.72794 (2 tan(20 degrees))
lights:
  - type: directional         # = main_light_alpha -29.745, main_light_beta 44.778, world-fixed
    direction: [-0.4, -0.7, 0.8]
    color: [1.0, 0.9, 0.75]
    intensity: 1.2
    shadows: soft
    softness: 16
  - type: directional         # a cool fill: Mandelbulber's file has none
    direction: [0.8, 0.3, 0.1]
    color: [0.4, 0.55, 0.85]
    intensity: 0.15
    shadows: none
environment:
  zenith: [0.05, 0.07, 0.12]
  horizon: [0.24, 0.26, 0.32]
  ground: [0.07, 0.07, 0.09]
  ambient: [0.13, 0.14, 0.18]
  ambient_occlusion: {strength: 1.3, distance: 0.6, samples: 5}
materials:
  box:
    color: [0.88, 0.8, 0.64]
    color2: [0.5, 0.16, 0.06]
    coloring: orbit_trap
    color_scale: 0.22
    color_offset: -0.2
    specular: 0.25
object:
  mandelbox: {scale: 2, iterations: 16, min_radius: 0.5, fixed_radius: 1, folding_limit: 1, bailout: 100}
  material: box
