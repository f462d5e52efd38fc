# The Amazing Box (Tom Lowe's Mandelbox, 2010) with a rotation of 8 degrees about z in every
# iteration, as Mandelbulber 2 offers it: the box's cubic symmetry broken into spiralling
# towers. The formula `amazing_box` from the library; rust and stone orbit-trap colours.
render:
  width: 640
  height: 480
  spp: 4
  step_factor: 0.8
camera:
  position: [15.5, -20.5, 13.5]
  target: [0, 0, -0.3]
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
  ambient_occlusion: {strength: 1.2, distance: 0.6}
materials:
  body:
    color: [0.88, 0.8, 0.64]
    color2: [0.5, 0.16, 0.06]
    coloring: orbit_trap
    color_scale: 0.22
    color_offset: -0.2
    specular: 0.25
    shininess: 24
object:
  fractal: {formula: amazing_box}
  material: body
