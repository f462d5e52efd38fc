# Physically based materials and reflections: a chrome Mandelbulb (metallic, slightly rough, so its
# reflections are glossy) on a polished dark floor, beside a gold sphere (metallic, rough), a red
# glossy plastic sphere (dielectric: a Fresnel-weighted highlight and reflection, strongest at
# grazing angles) and a phong mirror sphere. Two bounces of reflection (render.bounces), so the
# floor shows the spheres' reflections too; soft shadows from a warm sun and AO in the contacts.
render:
  width: 800
  height: 450
  spp: 16
  bounces: 2
camera:
  position: [0.4, -5.6, 1.7]
  target: [0.0, 0.2, 0.55]
  fov: 40
lights:
  - type: directional
    direction: [-0.6, -0.45, 0.65]
    color: [1.0, 0.9, 0.78]
    intensity: 1.3
    shadows: soft
    softness: 20
environment:
  zenith: [0.2, 0.34, 0.7]
  horizon: [0.75, 0.8, 0.88]
  ground: [0.25, 0.23, 0.21]
  ambient: [0.2, 0.22, 0.28]
  ambient_occlusion: {strength: 1.0, distance: 0.3}
materials:
  floor: {model: pbr, color: [0.09, 0.09, 0.1], roughness: 0.25}
  chrome: {model: pbr, color: [0.95, 0.93, 0.88], metallic: 1, roughness: 0.15}
  gold: {model: pbr, color: [1.0, 0.72, 0.3], metallic: 1, roughness: 0.45}
  plastic: {model: pbr, color: [0.7, 0.05, 0.04], roughness: 0.2}
  mirror: {color: [0.9, 0.9, 0.9], specular: 0.8, shininess: 200, reflection: 0.85}
objects:
  - plane: {normal: [0, 0, 1], offset: 0}
    material: floor
  - mandelbulb: {power: 8, iterations: 10}
    scale: 0.62
    translate: [0, 0.5, 0.66]
    material: chrome
  - sphere: {radius: 0.42}
    translate: [-1.55, -0.2, 0.42]
    material: gold
  - sphere: {radius: 0.36}
    translate: [1.45, -0.45, 0.36]
    material: plastic
  - sphere: {radius: 0.3}
    translate: [0.55, -1.3, 0.3]
    material: mirror
