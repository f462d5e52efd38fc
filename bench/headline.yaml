# The headline benchmark scene, rendered side by side with Mandelbulber 2.20 by
# bench/compare-mandelbulber.sh; bench/headline.fract is the same scene in Mandelbulber's settings.
# Results: docs/PERFORMANCE.md, "Against Mandelbulber 2" (drafted as docs/performance-peer.md).
# The power-8 Mandelbulb with the seed's estimator (22 iterations, bailout 2.5), 1024 x 1024, one
# sample per pixel, one directional light with hard shadows, nothing else. What is matched, and how:
#
# Fractal: our mandelbulb (acos, (sin th cos ph, sin th sin ph, cos th)) is Mandelbulber's
#   "Mandelbulb" formula (asin + beta_angle_offset, (cos th cos ph, cos th sin ph, sin th)) with
#   beta_angle_offset 11.25 degrees (pi/16): 8 (asin x + pi/16) = 4 pi + pi/2 - 8 acos x, so the maps
#   are identical. power 8 = power 8, iterations 22 = N 22, bailout 2.5 = bailout 2,5 (with
#   Mandelbulber's use_default_bailout off), estimator 0.5 log(r) r / dr = Mandelbulber's analytic
#   logarithmic DE (the formula's preferred one).
# Marching: epsilon 1 in pixel mode (stop at DE < t * 2 tan(fov/2) / height) = detail_level 1
#   (stop at DE < t * fov / image_height with fov 1 = 2 tan(fov/2)); step_factor 1 = DE_factor 1;
#   max_distance 50 = view_distance_max 50; max_steps 10000 = Mandelbulber's fixed limit of 10000
#   steps per ray.
# Camera: position, target and up as below = camera, target, camera_top (and camera_rotation
#   26.565 -16.6015 0); fov 53.13010235 degrees vertical = 2 atan(0.5) = Mandelbulber 2.20's fov 1
#   (three-point perspective); square image, so no aspect difference.
# Light: direction [0.80671, 0.14224, 0.57358] (towards the light) = main_light_alpha 100,
#   main_light_beta 35, position not relative to the camera; hard shadows = shadows_cone_angle 0 and
#   penetrating_lights off. No ambient light (Mandelbulber has none without ambient occlusion), no
#   ambient occlusion, no fog, no glow, no reflections, no depth of field, no specular highlight.
# Sky: one flat blue-grey, like Mandelbulber's background with its three colours set equal (not
#   grey, so that sky and grey surface pixels can be told apart when the images are compared).
render:
  width: 1024
  height: 1024
  spp: 1                      # no anti-aliasing: one ray through each pixel centre
  epsilon_mode: pixel
  epsilon: 1                  # = detail_level 1
  step_factor: 1              # = DE_factor 1
  max_distance: 50            # = view_distance_max 50
  max_steps: 10000            # = Mandelbulber's 10000 steps per ray
  gamma: 1                    # Mandelbulber (gamma 1) writes the linear colour: so do we, to compare
  tone_map: none              # (and no tone curve)
camera:
  position: [1.2, -2.4, 0.8]
  target: [0, 0, 0]
  up: [0, 0, 1]
  fov: 53.13010235            # = fov 1 in Mandelbulber 2.20
lights:
  - type: directional
    direction: [0.80671, 0.14224, 0.57358]   # = main_light_alpha 100, main_light_beta 35
    color: [1, 1, 1]
    intensity: 1
    shadows: hard
environment:                  # one flat sky colour = background_color_1..3 1999 1999 4ccc
  zenith: [0.1, 0.1, 0.3]
  horizon: [0.1, 0.1, 0.3]
  ground: [0.1, 0.1, 0.3]
  ambient: [0, 0, 0]          # Mandelbulber has no ambient light without ambient occlusion
materials:                    # = mat1_surface_color c350 c350 c350, mat1_specular 0
  grey: {color: [0.763, 0.763, 0.763], specular: 0}
object:
  mandelbulb: {power: 8, iterations: 22, bailout: 2.5}
  material: grey
