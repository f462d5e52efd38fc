# An Apollonian-gasket-like packing of spheres (Inigo Quilez, "Apollonian", Shadertoy 4ds3zn,
# 2013, after Paul Nylander): fold into a cube of period 2, invert in a sphere, 8 times; the
# distance is that to a plane, a quarter of it (factor 0.25). Endless in every direction: the
# camera is inside, with fog. The formula `apollonian` from the library.
render:
  width: 640
  height: 480
  spp: 4
  step_factor: 0.9
camera:
  position: [0.25, -0.35, 0.1]
  target: [1.0, 0.55, 0.35]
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
    color: [1.0, 0.92, 0.8]
    color2: [0.85, 0.35, 0.12]
    coloring: orbit_trap
    color_scale: 1.5
    color_offset: -0.6
    specular: 0.3
    shininess: 32
object:
  fractal: {formula: apollonian}
  material: body
