# A Mandelbulb whose power changes along the orbit (a hybrid in Mandelbulber 2's sense): power 2
# for the first two iterations, then 8. The formula `mandelbulb_morph` from the library.
render:
  width: 640
  height: 480
  spp: 4
  step_factor: 0.9
camera:
  position: [2.4, -3.2, 1.5]
  target: [-0.1, 0, 0]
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
  ambient_occlusion: {strength: 1.2, distance: 0.1}
materials:
  body:
    color: [0.95, 0.6, 0.45]
    color2: [0.2, 0.1, 0.35]
    coloring: orbit_trap
    color_scale: 1.0
    color_offset: -0.3
    specular: 0.5
    shininess: 48
object:
  fractal: {formula: mandelbulb_morph}
  material: body
