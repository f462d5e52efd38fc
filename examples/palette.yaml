# A palette: the power-8 Mandelbulb coloured by its orbit trap through five colours that repeat
# (palette_repeat), ink, deep teal, sea green, gold and coral red, then ink again, blended in linear
# light: gold on the outer skin of the bulbs, sea green and teal on the folds between them, coral
# and ink deep in the crevices, as Mandelbulber colours its fractals.
render:
  width: 800
  height: 800
  spp: 2
camera:
  position: [1.2, -2.4, 0.8]
  target: [0, 0, 0]
  fov: 53.13
lights:
  - type: directional
    direction: [0.9, 0.1, 0.7]
    color: [1.0, 0.95, 0.88]
    intensity: 1.25
    shadows: soft
    softness: 24
  - type: directional
    direction: [-0.6, -0.7, 0.1]
    color: [0.45, 0.55, 0.85]
    intensity: 0.25
    shadows: none
environment:
  zenith: [0.01, 0.015, 0.03]
  horizon: [0.05, 0.06, 0.08]
  ground: [0.01, 0.01, 0.015]
  ambient: [0.14, 0.15, 0.18]
  ambient_occlusion: {strength: 0.9, distance: 0.08}
materials:
  reef:
    coloring: orbit_trap
    palette:
      - [0.006, 0.008, 0.03]   # ink
      - [0.0, 0.16, 0.22]      # deep teal
      - [0.05, 0.5, 0.42]      # sea green
      - [0.95, 0.66, 0.12]     # gold
      - [0.75, 0.1, 0.06]      # coral red
    palette_repeat: true
    color_scale: 2.5
    color_offset: -2.05
    specular: 0.35
    shininess: 48
object:
  mandelbulb: {power: 8, iterations: 22, bailout: 2.5}
  material: reef
