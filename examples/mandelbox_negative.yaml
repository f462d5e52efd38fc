# The Mandelbox at scale -2 (Tom Lowe, 2010): a cube whose faces break into rings, bars and cages
# near its edges and corners. The formula `mandelbox_negative` from the library.
render:
  width: 640
  height: 480
  spp: 4
  step_factor: 0.9
camera:
  position: [5.4, -6.9, 4.9]
  target: [0, 0, -0.1]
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
  ambient_occlusion: {strength: 1.2, distance: 0.3}
materials:
  body:
    color: [0.7, 0.78, 0.9]
    color2: [0.75, 0.35, 0.1]
    coloring: orbit_trap
    color_scale: 0.35
    color_offset: -0.1
    specular: 0.4
    shininess: 40
object:
  fractal: {formula: mandelbox_negative}
  material: body
