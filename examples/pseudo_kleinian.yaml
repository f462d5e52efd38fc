# Knighty's pseudo-Kleinian fractal ("Pseudo Kleinian", fractalforums.com, 2011; Fragmentarium's
# PseudoKleinian.frag): a box fold with limits (0.924, 0.908, 0.924) and a sphere inversion, 10
# times, and his thin-slab estimate. Endless: the camera is inside the cave, with fog. The
# formula `pseudo_kleinian` from the library.
render:
  width: 640
  height: 480
  spp: 4
  step_factor: 0.9
camera:
  position: [0.1, 0.3, 0.2]
  target: [1.0, 0.8, 0.1]
  fov: 70
lights:
  - type: directional
    direction: [-0.4, -0.6, 0.8]
    color: [1.0, 0.92, 0.8]
    intensity: 1.15
    shadows: none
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
  ambient: [0.3, 0.3, 0.34]
  ambient_occlusion: {strength: 1.2, distance: 0.05}
  fog: {density: 0.05, color: [0.3, 0.3, 0.34]}
materials:
  body:
    color: [0.85, 0.88, 1.0]
    color2: [0.55, 0.2, 0.55]
    coloring: orbit_trap
    color_scale: 1.5
    color_offset: -0.4
    specular: 0.4
    shininess: 40
object:
  fractal: {formula: pseudo_kleinian}
  material: body
