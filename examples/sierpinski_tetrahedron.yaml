# The Sierpinski tetrahedron, defined in this file as an iteration program (no built-in formula):
# the kaleidoscopic IFS of Mikael Hvidtfeldt Christensen ("Kaleidoscopic (escape time) IFS",
# Syntopia, 2011) and Knighty: fold across the three planes x + y = 0, x + z = 0, y + z = 0,
# then scale by 2 about the vertex (1, 1, 1). The linear estimate |z| / 2^n. See
# docs/scene-format.md, "fractal".
render:
  width: 640
  height: 480
  spp: 4
camera:
  position: [3.3, -4.3, 1.9]
  target: [0, 0, 0.25]
  fov: 38
lights:
  - type: directional
    direction: [0.5, -0.3, 1]
    color: [1, 0.95, 0.88]
    intensity: 1.1
    shadows: soft
  - type: directional
    direction: [-0.7, -0.5, 0.2]
    color: [0.45, 0.55, 0.8]
    intensity: 0.35
    shadows: none
environment:
  ambient: [0.16, 0.17, 0.2]
  ambient_occlusion: {strength: 1, distance: 0.12}
materials:
  gold: {color: [0.9, 0.62, 0.3], specular: 0.5, shininess: 48}
  floor: {color: [0.3, 0.3, 0.32], specular: 0}
objects:
  - fractal:
      iterations: 14
      bailout: 1000
      bound: 1.8               # the tetrahedron's vertices are at distance sqrt(3)
      steps:
        - sierpinski_fold: {}
        - scale: {factor: 2, center: [1, 1, 1]}
    rotate: {axis: [1, -1, 0], angle: 54.7356}    # the vertex (1, 1, 1) up, its opposite face down
    material: gold
  - plane: {normal: [0, 0, 1], offset: -0.5774}  # that face: 1 / sqrt(3) below the centre
    material: floor
