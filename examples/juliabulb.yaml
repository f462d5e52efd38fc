# The Juliabulb: the Julia set of the power-8 Mandelbulb (Daniel White and Paul Nylander, 2009),
# z <- z^8 + c for the fixed c = (0.45, 0.5, -0.35). The formula `juliabulb` from the library;
# ivory to violet orbit-trap colours.
render:
  width: 640
  height: 480
  spp: 4
  step_factor: 0.9
camera:
  position: [1.9, -2.7, 1.5]
  target: [0, 0, 0]
  fov: 38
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
  ambient_occlusion: {strength: 1.2, distance: 0.08}
materials:
  body:
    color: [0.95, 0.88, 0.75]
    color2: [0.35, 0.08, 0.45]
    coloring: orbit_trap
    color_scale: 1.4
    color_offset: -0.6
    specular: 0.5
    shininess: 48
object:
  fractal: {formula: juliabulb}
  material: body
