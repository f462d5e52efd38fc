# The quaternion Mandelbrot set (Alan Norton, 1982), z <- z^2 + p: the Mandelbrot set spun about
# its real axis, its bulbs turned into rings. Hart, Sandin and Kauffman's estimate. The formula
# `quaternion_mandelbrot` from the library, seen cut open by a plane through its axis.
render:
  width: 640
  height: 480
  spp: 4
  step_factor: 0.9
camera:
  position: [0.6, -2.6, 1.4]
  target: [-0.55, 0, 0]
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
  ambient_occlusion: {strength: 1.2, distance: 0.08}
materials:
  body:
    color: [0.92, 0.9, 0.85]
    color2: [0.1, 0.2, 0.5]
    coloring: orbit_trap
    color_scale: 1.2
    color_offset: -0.5
    specular: 0.6
    shininess: 64
object:
  fractal: {formula: quaternion_mandelbrot}
  material: body
