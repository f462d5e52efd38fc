# Glow and height fog: an icosahedral KIFS at dusk, floating over a sea of low fog. The fog is
# thick below z = 0 and thins with height (environment.fog.falloff), covers the horizon, and
# scatters the low sun toward the camera (fog.sun); the fractal's edges and crevices glow
# (environment.glow: light gathered along each ray by its marching steps, blue far from the
# surface, amber where the ray passed close to it).
render:
  width: 800
  height: 450
  spp: 4
  max_distance: 300
camera:
  position: [2.2, -6.0, 2.3]
  target: [0.0, 0.0, 1.3]
  fov: 45
lights:
  - type: directional
    direction: [-0.55, 0.8, 0.22]
    color: [1.0, 0.62, 0.35]
    intensity: 1.4
    shadows: soft
    softness: 16
environment:
  zenith: [0.02, 0.03, 0.1]
  horizon: [0.45, 0.25, 0.2]
  ground: [0.1, 0.07, 0.07]
  ambient: [0.08, 0.08, 0.14]
  ambient_occlusion: {strength: 0.8, distance: 0.2}
  fog: {density: 0.6, color: [0.16, 0.14, 0.2], falloff: 2.2, height: 0.0, sun: 0.5}
  glow: {intensity: 1.2, color: [0.2, 0.4, 1.0], core_color: [1.0, 0.7, 0.35], steps: 40, radius: 0.004}
materials:
  stone: {color: [0.62, 0.6, 0.58], specular: 0.25}
object:
  fractal: {formula: icosahedral_kifs}
  scale: 1.2
  translate: [0, 0, 1.3]
  material: stone
