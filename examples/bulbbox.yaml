# A hybrid of Mandelbulber 2's kind: the Mandelbox (Tom Lowe) with a power-2 Mandelbulb step
# (White and Nylander) in its first iteration, which bends the box's towers into petals. The
# formula `bulbbox` from the library.
render:
  width: 640
  height: 480
  spp: 4
  step_factor: 0.8
camera:
  position: [15, -20, 13]
  target: [0, 0, 0]
  fov: 42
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
  ambient_occlusion: {strength: 1.2, distance: 0.5}
materials:
  body:
    color: [0.75, 0.8, 0.55]
    color2: [0.35, 0.2, 0.08]
    coloring: orbit_trap
    color_scale: 0.25
    color_offset: -0.2
    specular: 0.3
    shininess: 32
object:
  fractal: {formula: bulbbox}
  material: body
