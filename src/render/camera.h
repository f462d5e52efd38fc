// Pinhole and thin-lens camera: primary rays for points on the image plane and lens samples, one
// per lane.
#pragma once

#include "render/compiled_scene.h"

namespace rm {

template <class F>
struct RayOf {
  Vec3<F> origin, direction;
};
using Ray = RayOf<float>;

// Angle subtended by one pixel at unit distance (for pixel-footprint epsilons).
RM_HD inline float pixelAngle(const CompiledScene& scene) {
  return 2.0f * scene.camera.tanHalfFov / static_cast<float>(scene.settings.height);
}

// (x, y): image position in pixels, origin top left; (lu, lv): uniform lens sample in [0, 1)^2;
// shutter: the sample's time in [0, 1) between the shutter's opening and closing (used when the
// scene has motion blur: the camera's position and axes move linearly between the two cameras).
template <class F>
RM_HD inline RayOf<F> cameraRay(const CompiledScene& scene, F x, F y, F lu, F lv,
                                F shutter = F(0.0f)) {
  const Camera& c = scene.camera;
  Vec3<F> position = Vec3<F>::from(c.position), forward = Vec3<F>::from(c.forward),
          right = Vec3<F>::from(c.right), up = Vec3<F>::from(c.up);
  if (scene.motionBlur) {
    const Camera& e = scene.shutterClose;
    position = position + (Vec3<F>::from(e.position) - position) * shutter;
    forward = normalize(forward + (Vec3<F>::from(e.forward) - forward) * shutter);
    right = normalize(right + (Vec3<F>::from(e.right) - right) * shutter);
    up = normalize(up + (Vec3<F>::from(e.up) - up) * shutter);
  }
  const float w = static_cast<float>(scene.settings.width);
  const float h = static_cast<float>(scene.settings.height);
  // Screen coordinates in [-1, 1] (y up), scaled by the field of view and the aspect ratio.
  const F sx = fma(x, F(2.0f / w), F(-1.0f)) * F(c.tanHalfFov * (w / h));
  const F sy = fma(y, F(-2.0f / h), F(1.0f)) * F(c.tanHalfFov);
  RayOf<F> r;
  r.origin = position;
  r.direction = normalize(forward + right * sx + up * sy);
  if (c.aperture > 0.0f) {
    // Uniform disk sample; the ray passes through the same point of the focus plane.
    const F radius = F(c.aperture) * sqrt(lu);
    const F angle = F(6.28318531f) * lv;
    const Vec3<F> offset = right * (radius * cos(angle)) + up * (radius * sin(angle));
    const Vec3<F> focus = r.origin + r.direction * (F(c.focusDistance) / dot(r.direction, forward));
    r.origin = r.origin + offset;
    r.direction = normalize(focus - r.origin);
  }
  return r;
}

}  // namespace rm
