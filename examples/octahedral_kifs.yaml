# The octahedral kaleidoscopic IFS (Mikael Hvidtfeldt Christensen, "Kaleidoscopic (escape time)
# IFS", Syntopia, 2011): abs and octahedral folds, then scale 2 about the vertex (1, 0, 0), 14
# iterations: a Sierpinski octahedron. The formula `octahedral_kifs` from the library (see
# docs/scene-format.md, "Named formulas"), on a floor.
render:
  width: 640
  height: 480
  spp: 4
  step_factor: 0.9
camera:
  position: [2.3, -3.0, 1.7]
  target: [0, 0, 0.05]
  fov: 36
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
  ambient_occlusion: {strength: 1.2, distance: 0.12}
materials:
  body:
    color: [0.92, 0.6, 0.32]
    color2: [0.45, 0.12, 0.05]
    coloring: orbit_trap
    color_scale: 1.2
    color_offset: -0.3
    specular: 0.5
    shininess: 48
  floor: {color: [0.3, 0.3, 0.32], specular: 0}
objects:
  - fractal: {formula: octahedral_kifs}
    rotate: [0, 0, 20]
    material: body
  - plane: {normal: [0, 0, 1], offset: -1.0}
    material: floor
