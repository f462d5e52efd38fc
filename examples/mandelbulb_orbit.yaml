# An animation: one turn around the Mandelbulb while its power morphs from 6 to 10 and back, on a
# centripetal spline eased at both ends.
#   raymarch render examples/mandelbulb_orbit.yaml --frames all -o frames/orbit_%04d.png --video orbit.mp4
render:
  width: 480
  height: 480
  spp: 2
camera:
  position: [1.2, -2.4, 0.8]
  target: [0, 0, 0]
  fov: 53.13
lights:
  - type: directional
    direction: [0.9, 0.1, 0.7]
    color: [1.0, 0.93, 0.82]
    intensity: 1.3
    shadows: hard
  - type: directional
    direction: [-0.6, -0.7, 0.1]
    color: [0.45, 0.55, 0.85]
    intensity: 0.22
    shadows: none
environment:
  zenith: [0.04, 0.05, 0.09]
  horizon: [0.22, 0.22, 0.27]
  ground: [0.05, 0.05, 0.06]
  ambient: [0.13, 0.13, 0.17]
  ambient_occlusion: {strength: 0.9, distance: 0.08}
materials:
  bulb:
    color: [0.3, 0.05, 0.03]
    color2: [0.95, 0.62, 0.25]
    coloring: orbit_trap
    color_scale: 3.5
    color_offset: -2.75
    specular: 0.3
    shininess: 40
object:
  mandelbulb: {power: 8, iterations: 22, bailout: 2.5}
  material: bulb
animation:
  frames: 96
  fps: 24
  camera:
    orbit: {target: [0, 0, 0], turns: 1}   # radius and elevation from the camera above
  tracks:
    - key: object.mandelbulb.power
      interpolation: centripetal
      ease: in-out
      keys: {0: 6, 48: 10, 95: 6}
