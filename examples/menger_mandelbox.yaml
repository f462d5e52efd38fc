# A hybrid of Mandelbulber 2's kind: two Menger sponge folds (scale 3), then Mandelbox iterations
# on what they leave: blocks of the sponge grown over with the box's folds. The formula
# `menger_mandelbox` from the library (its estimate scaled by 0.5: the hybrid's derivative is a
# heuristic).
render:
  width: 640
  height: 480
  spp: 4
  step_factor: 0.9
camera:
  position: [4.2, -5.6, 3.7]
  target: [0, 0, -0.2]
  fov: 40
lights:
  - type: directional
    direction: [-0.4, -0.6, 0.8]
    color: [1.0, 0.92, 0.8]
    intensity: 1.15
    shadows: soft
    softness: 16
  - type: directional
    direction: [0.7, 0.5, 0.2]
    color: [0.4, 0.55, 0.9]
    intensity: 0.3
    shadows: none
environment:
  zenith: [0.05, 0.07, 0.12]
  horizon: [0.24, 0.26, 0.32]
  ground: [0.07, 0.07, 0.09]
  ambient: [0.14, 0.15, 0.19]
  ambient_occlusion: {strength: 1.2, distance: 0.25}
materials:
  body:
    color: [0.9, 0.8, 0.62]
    color2: [0.3, 0.35, 0.55]
    coloring: orbit_trap
    color_scale: 0.4
    color_offset: -0.2
    specular: 0.3
    shininess: 32
object:
  fractal: {formula: menger_mandelbox}
  material: body
