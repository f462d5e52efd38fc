// Image-based lighting: the environment map's radiance along a direction (bilinear, from its
// equirectangular texels) and its irradiance at a normal (nine spherical-harmonic coefficients,
// Ramamoorthi and Hanrahan, "An Efficient Representation for Irradiance Environment Maps", 2001).
// The map's layout: rows from the zenith (+z, top) to the nadir; the image's centre column looks
// along +y, its left half toward -x (as seen from inside the sphere, looking at the centre, +z up),
// turned by Environment::mapRotation about +z.
#pragma once

#include <cmath>

#include "render/compiled_scene.h"

namespace rm {

constexpr float kPi = 3.14159265358979f;

// The real spherical harmonics of bands 0-2 at the unit vector (x, y, z).
template <class F>
RM_HD inline void shBasis(F x, F y, F z, F (&out)[9]) {
  out[0] = F(0.282095f);
  out[1] = y * F(0.488603f);
  out[2] = z * F(0.488603f);
  out[3] = x * F(0.488603f);
  out[4] = x * y * F(1.092548f);
  out[5] = y * z * F(1.092548f);
  out[6] = (z * z * F(3.0f) - F(1.0f)) * F(0.315392f);
  out[7] = x * z * F(1.092548f);
  out[8] = (x * x - y * y) * F(0.546274f);
}

// The direction of the map's texel centre (or any point) at (u, v) in [0, 1]^2, and back.
inline void mapDirection(double u, double v, double rotation, double& x, double& y, double& z) {
  const double theta = v * 3.14159265358979323846;
  const double phi = (0.5 - u) * 2.0 * 3.14159265358979323846 + 1.57079632679489661923 + rotation;
  x = std::sin(theta) * std::cos(phi);
  y = std::sin(theta) * std::sin(phi);
  z = std::cos(theta);
}

// Host: the 9 x 3 coefficients of irradiance / pi of an equirectangular map (unrotated).
inline void projectIrradiance(const float* rgb, int w, int h, float (&out)[9][3]) {
  double acc[9][3] = {};
  const double dTheta = 3.14159265358979323846 / h, dPhi = 2.0 * 3.14159265358979323846 / w;
  for (int j = 0; j < h; ++j) {
    const double v = (j + 0.5) / h;
    const double solid = std::sin(v * 3.14159265358979323846) * dTheta * dPhi;
    for (int i = 0; i < w; ++i) {
      double x, y, z;
      mapDirection((i + 0.5) / w, v, 0.0, x, y, z);
      double basis[9];
      shBasis<double>(x, y, z, basis);
      const float* c = rgb + (static_cast<size_t>(j) * w + i) * 3;
      for (int k = 0; k < 9; ++k)
        for (int ch = 0; ch < 3; ++ch) acc[k][ch] += c[ch] * basis[k] * solid;
    }
  }
  // The clamped cosine's band factors (pi, 2 pi / 3, pi / 4), over pi.
  const double band[9] = {1.0, 2.0 / 3, 2.0 / 3, 2.0 / 3, 0.25, 0.25, 0.25, 0.25, 0.25};
  for (int k = 0; k < 9; ++k)
    for (int ch = 0; ch < 3; ++ch) out[k][ch] = static_cast<float>(acc[k][ch] * band[k]);
}

// The direction d in the map's own frame (undoing its rotation about z).
template <class F>
RM_HD inline Vec3<F> mapFrame(const Environment& e, const Vec3<F>& d) {
  const F c(e.mapRotationCos), s(e.mapRotationSin);
  return Vec3<F>(d.x * c + d.y * s, d.y * c - d.x * s, d.z);
}

// The map's irradiance / pi at the unit normal n (what a white diffuse surface there reflects),
// times the map's intensity.
template <class F>
RM_HD inline Vec3<F> mapIrradiance(const Environment& e, const Vec3<F>& n) {
  const Vec3<F> m = mapFrame(e, n);
  F b[9];
  shBasis(m.x, m.y, m.z, b);
  Vec3<F> out(F(0.0f));
  for (int k = 0; k < 9; ++k)
    out = out +
          Vec3<F>(F(e.mapIrradiance[k][0]), F(e.mapIrradiance[k][1]), F(e.mapIrradiance[k][2])) *
              b[k];
  const F zero(0.0f);
  return Vec3<F>(max(out.x, zero), max(out.y, zero), max(out.z, zero)) * F(e.mapIntensity);
}

// The map's radiance along the unit direction d: bilinear between the four nearest texels
// (wrapping around in azimuth), times its intensity.
template <class F>
RM_HD inline Vec3<F> mapRadiance(const Environment& e, const Vec3<F>& d) {
  const Vec3<F> m = mapFrame(e, d);
  const float w = static_cast<float>(e.mapWidth), h = static_cast<float>(e.mapHeight);
  const F theta = acos(clamp(m.z, F(-1.0f), F(1.0f)));
  // A direction that is not finite (from a normal of NaN estimates) reads texel 0 and returns
  // its non-finite sum, which the film counts and draws black.
  const MaskOf<F> ok = isFinite(m.x) & isFinite(m.y) & isFinite(m.z);
  const F phi = select(ok, atan2(m.y, m.x), F(0.0f));
  // u = 0.5 - (phi - pi / 2) / (2 pi), in [0, 1) after wrapping.
  F u = F(0.75f) - phi * F(1.0f / (2.0f * kPi));
  u = u - floor(u);
  const F x = u * F(w) - F(0.5f), y = theta * F(h / kPi) - F(0.5f);
  const F x0 = floor(x), y0 = floor(y);
  const F fx = x - x0, fy = y - y0;
  // Columns wrap; rows clamp to the first and last.
  const F xa = select(x0 < F(0.0f), x0 + F(w), x0);
  const F xb = select(xa + F(1.0f) >= F(w), xa + F(1.0f) - F(w), xa + F(1.0f));
  const F ya = clamp(y0, F(0.0f), F(h - 1.0f)), yb = clamp(y0 + F(1.0f), F(0.0f), F(h - 1.0f));
  const int stride = 3 * e.mapWidth;
  Vec3<F> out;
  F* channel[3] = {&out.x, &out.y, &out.z};
  for (int c = 0; c < 3; ++c) {
    const float* base = e.mapTexels + c;
    const F a = gather(base, ya, xa * F(3.0f), stride), b = gather(base, ya, xb * F(3.0f), stride);
    const F cc = gather(base, yb, xa * F(3.0f), stride),
            dd = gather(base, yb, xb * F(3.0f), stride);
    *channel[c] = mix(mix(a, b, fx), mix(cc, dd, fx), fy);
  }
  return select(ok, out * F(e.mapIntensity), Vec3<F>(m.x + m.y + m.z));
}

}  // namespace rm
