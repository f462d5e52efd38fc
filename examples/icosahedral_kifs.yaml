# The icosahedral kaleidoscopic IFS (Knighty and Mikael Hvidtfeldt Christensen, "Kaleidoscopic
# IFS", fractalforums.com, 2010): folds across the planes of the icosahedron's symmetry group,
# then scale 2 about a vertex, 14 iterations. The formula `icosahedral_kifs` from the library.
render:
  width: 640
  height: 480
  spp: 4
  step_factor: 0.9
camera:
  position: [2.2, -2.9, 1.6]
  target: [0, 0, 0]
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
    color: [0.62, 0.86, 0.78]
    color2: [0.05, 0.3, 0.35]
    coloring: orbit_trap
    color_scale: 1.0
    color_offset: -0.2
    specular: 0.6
    shininess: 64
  floor: {color: [0.3, 0.3, 0.32], specular: 0}
objects:
  - fractal: {formula: icosahedral_kifs}
    rotate: [10, 0, 15]
    material: body
  - plane: {normal: [0, 0, 1], offset: -1.05}
    material: floor
