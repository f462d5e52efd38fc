# The Menger sponge as a kaleidoscopic IFS with a rotation of 14 degrees about z before every
# fold (Knighty, "Kaleidoscopic IFS", fractalforums.com, 2010): the sponge's holes twisted into
# each other. The formula `menger_kifs` from the library.
render:
  width: 640
  height: 480
  spp: 4
  step_factor: 0.9
camera:
  position: [2.4, -3.3, 2.2]
  target: [0, 0, -0.1]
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
  ambient_occlusion: {strength: 1.2, distance: 0.1}
materials:
  body:
    color: [0.9, 0.86, 0.78]
    color2: [0.25, 0.3, 0.45]
    coloring: orbit_trap
    color_scale: 0.5
    color_offset: 0.0
    specular: 0.3
    shininess: 32
object:
  fractal: {formula: menger_kifs}
  material: body
