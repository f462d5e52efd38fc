# Image-based lighting: a chrome Mandelbulb, a copper sphere and a ceramic one in a photo studio,
# lit by an environment map (environment.map, examples/maps/studio.hdr: a warm key softbox, a cool
# fill, a strip light overhead and a thin rim, made by scripts/make-studio-map.py). The map's
# irradiance is the ambient light of every diffuse surface, escaping rays and reflections show
# it (the chrome mirrors the softboxes), and a soft-shadowing sun stands in for the key box so
# that the objects cast shadows.
render:
  width: 800
  height: 450
  spp: 16
  bounces: 2
camera:
  position: [0.3, -5.0, 1.45]
  target: [0, 0, 0.62]
  fov: 38
lights:
  - type: directional
    direction: [0.545, -0.65, 0.53]
    color: [1.0, 0.9, 0.75]
    intensity: 1.4
    shadows: soft
    softness: 6
environment:
  map: {file: maps/studio.hdr, intensity: 0.8, rotation: 0}
  ambient_occlusion: {strength: 1.0, distance: 0.4}
materials:
  floor: {color: [0.16, 0.155, 0.15], specular: 0.15, shininess: 16}
  chrome: {model: pbr, color: [0.95, 0.95, 0.95], metallic: 1, roughness: 0.03}
  copper: {model: pbr, color: [0.95, 0.62, 0.48], metallic: 1, roughness: 0.2}
  ceramic: {model: pbr, color: [0.86, 0.84, 0.8], roughness: 0.25}
objects:
  - plane: {normal: [0, 0, 1], offset: 0}
    material: floor
  - mandelbulb: {power: 8, iterations: 10}
    scale: 0.62
    translate: [0, 0.4, 0.66]
    material: chrome
  - sphere: {radius: 0.4}
    translate: [-1.45, -0.3, 0.4]
    material: copper
  - sphere: {radius: 0.34}
    translate: [1.35, -0.55, 0.34]
    material: ceramic
