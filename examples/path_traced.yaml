# Global illumination by path tracing (render.integrator: path): a Menger sponge in a room of two
# coloured walls and a white floor, lit by a low sun through the open side and by the sky. Every
# hit continues its path (diffuse, or along its reflection), so light bounces off the walls into
# the sponge's tunnels and the walls' colours bleed onto the floor and the sponge: no ambient term
# or occlusion estimate stands in for it. Rendered in rounds of samples that add up; an
# interrupted render (Ctrl-C) writes the image of the samples done.
render:
  width: 640
  height: 480
  spp: 64
  integrator: path
  bounces: 3
camera:
  position: [2.6, -3.4, 1.6]
  target: [0, 0, 0.75]
  fov: 42
lights:
  - type: directional
    direction: [0.9, -0.35, 0.55]
    color: [1.0, 0.88, 0.72]
    intensity: 1.6
    shadows: hard
environment:
  zenith: [0.25, 0.42, 0.85]
  horizon: [0.7, 0.78, 0.9]
  ground: [0.3, 0.28, 0.25]
materials:
  white: {color: [0.8, 0.8, 0.78], specular: 0.1, shininess: 20}
  red: {color: [0.62, 0.08, 0.05], specular: 0}
  green: {color: [0.08, 0.4, 0.1], specular: 0}
  sponge: {color: [0.72, 0.66, 0.56], specular: 0.2, shininess: 30}
objects:
  - plane: {normal: [0, 0, 1], offset: 0}
    material: white
  - box: {size: [0.05, 2.5, 2]}
    translate: [-1.6, 0, 2]
    material: red
  - box: {size: [2.5, 0.05, 2]}
    translate: [0, 1.6, 2]
    material: green
  - menger: {iterations: 4}
    scale: 0.75
    translate: [0, 0, 0.75]
    material: sponge
