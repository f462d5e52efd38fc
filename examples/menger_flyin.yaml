# An animation: a scale-aware fly-in to the Menger sponge. Each frame the camera moves 6 % of the
# distance estimate at its position toward a point on the sponge's face, so the apparent speed
# stays constant as ever finer tunnels come into view, and the camera never reaches the surface.
#   raymarch render examples/menger_flyin.yaml --frames all -o frames/flyin_%04d.png --video flyin.mp4
render:
  width: 480
  height: 360
  spp: 2
  epsilon: 0.5
  max_steps: 400
camera:
  position: [2.9, -3.6, 2.3]
  target: [0.41, -1.0, 0.41]
  fov: 42
lights:
  - type: directional
    direction: [-0.45, -0.8, 0.75]
    color: [1.0, 0.9, 0.76]
    intensity: 1.15
    shadows: hard
  - type: directional
    direction: [0.8, 0.1, 0.4]
    color: [0.5, 0.6, 0.85]
    intensity: 0.12
    shadows: none
environment:
  zenith: [0.2, 0.35, 0.7]
  horizon: [0.75, 0.8, 0.88]
  ambient: [0.1, 0.12, 0.17]
  ambient_occlusion: {strength: 1.2, distance: 0.15, samples: 5}
materials:
  sponge: {color: [0.75, 0.66, 0.52], specular: 0.2, shininess: 24}
  floor: {color: [0.28, 0.27, 0.26], specular: 0.0}
objects:
  - menger: {iterations: 7}
    material: sponge
  - plane: {normal: [0, 0, 1], offset: -1}
    material: floor
animation:
  frames: 96
  fps: 24
  camera:
    dolly: {speed: 0.06}   # from the camera's position toward its target
  tracks:
    - key: environment.ambient_occlusion.distance   # occlusion keeps to the scale of the view
      interpolation: linear
      keys: {0: 0.15, 95: 0.01}
