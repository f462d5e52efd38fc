# A test animation with values that are easy to compute by hand: at frame 5, fov 45, iterations
# 6 (an integer track), the light's intensity 1.5, the camera at [0, -4, 1].
render: {width: 24, height: 24, spp: 1}
camera: {position: [0, -4, 0], target: [0, 0, 0], fov: 30}
lights:
  - {type: directional, direction: [0.5, -0.8, 1], intensity: 1}
object:
  mandelbulb: {power: 8, iterations: 4}
animation:
  frames: 11
  fps: 10
  tracks:
    - key: camera.fov
      keys: {0: 30, 10: 60}
    - key: object.mandelbulb.iterations
      keys: {0: 4, 10: 8}
    - key: lights[0].intensity
      keys: {0s: 1, 1s: 2}
    - key: camera.position
      keys: {0: [0, -4, 0], 10: [0, -4, 2]}
