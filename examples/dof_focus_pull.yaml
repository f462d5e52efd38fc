# An animation: a depth-of-field focus pull along the row of Mandelbulbs, from the nearest bulb to
# the farthest and back, while the camera drifts sideways (a linear track on its position) and the
# aperture opens a little in the middle (a Catmull-Rom spline).
#   raymarch render examples/dof_focus_pull.yaml --frames all -o frames/focus_%04d.png --video focus.mp4
render:
  width: 480
  height: 300
  spp: 16
camera:
  position: [-7.5, -6.5, 1.2]
  target: [1.5, 0.0, -0.3]
  fov: 34
  aperture: 0.12
  focus_distance: 6
lights:
  - type: directional
    direction: [0.7, -0.3, 0.65]
    color: [1.0, 0.93, 0.82]
    intensity: 1.3
    shadows: soft
    softness: 12
  - type: directional
    direction: [-0.6, -0.7, 0.1]
    color: [0.45, 0.55, 0.85]
    intensity: 0.22
    shadows: none
environment:
  zenith: [0.04, 0.05, 0.09]
  horizon: [0.2, 0.2, 0.25]
  ground: [0.05, 0.05, 0.06]
  ambient: [0.14, 0.14, 0.18]
  fog: {density: 0.04, color: [0.2, 0.2, 0.25]}
materials:
  bulb:
    color: [0.3, 0.05, 0.03]
    color2: [0.95, 0.62, 0.25]
    coloring: orbit_trap
    color_scale: 3.5
    color_offset: -2.75
    specular: 0.3
    shininess: 40
  floor: {color: [0.3, 0.3, 0.32], specular: 0.0}
objects:
  - plane: {normal: [0, 0, 1], offset: -1.15}
    material: floor
  - mandelbulb: {power: 8, iterations: 10}
    rotate: [0, 0, 60]
    repeat: {period: [3.0, 0, 0], limit: [2, 0, 0]}
    material: bulb
animation:
  duration: 4
  fps: 24
  tracks:
    - key: camera.focus_distance
      interpolation: centripetal
      ease: in-out
      keys: {0s: 2.6, 2s: 14.5, 4s: 2.6}
    - key: camera.aperture
      interpolation: catmull-rom
      keys: {0s: 0.1, 2s: 0.16, 4s: 0.1}
    - key: camera.position
      keys: {0s: [-7.5, -6.5, 1.2], 4s: [-7.0, -7.0, 1.4]}
