// From the film's linear colour to what a display shows, in one place for every output (PNG, the
// terminal preview, contact sheets, Python's arrays): exposure and white balance (linear gains,
// also applied to EXR, which stays otherwise untouched), a tone map, then the transfer function.
//   tone maps: `none` clamps at 1 (highlights clip); `aces` is the ACES filmic curve in Stephen
//     Hill's fit of the RRT and sRGB ODT (the "ACESFitted" of BakingLab, 2016), with the input
//     scaled so that 18 % grey stays 18 %: a scene exposed for clamping looks as bright, and
//     highlights roll off instead of clipping;
//   transfer: the sRGB curve of IEC 61966-2-1 (linear toe, 2.4 power), or a pure power 1 / gamma
//     where a scene gives `render.gamma`.
#pragma once

#include <math.h>
#include <stdint.h>

#include "core/lanes.h"
#include "core/vec.h"

namespace rm {

enum class ToneMap : int32_t { None = 0, Aces = 1 };

struct Display {
  float exposure = 1.0f;
  float balance[3] = {1.0f, 1.0f, 1.0f};  // white balance gains (linear RGB)
  ToneMap toneMap = ToneMap::None;
  float gamma = 2.2f;  // 0: the sRGB transfer function

  // Scene-linear colour as the camera records it (what EXR files hold).
  RM_HD Vec3f linear(const Vec3f& c) const {
    return Vec3f(c.x * exposure * balance[0], c.y * exposure * balance[1],
                 c.z * exposure * balance[2]);
  }
  // Display-linear colour in [0, 1].
  RM_HD Vec3f toneMapped(const Vec3f& c) const {
    const Vec3f l = linear(c);
    if (toneMap == ToneMap::Aces) return aces(l);
    return Vec3f(clamp01(l.x), clamp01(l.y), clamp01(l.z));
  }
  // The encoded value in [0, 1] of a display-linear one.
  RM_HD float encode(float v) const {
    if (gamma == 0.0f) return v <= 0.0031308f ? 12.92f * v : 1.055f * powf(v, 1.0f / 2.4f) - 0.055f;
    return gamma == 1.0f ? v : powf(v, 1.0f / gamma);
  }
  RM_HD Vec3f encoded(const Vec3f& c) const {
    const Vec3f t = toneMapped(c);
    return Vec3f(encode(t.x), encode(t.y), encode(t.z));
  }

  RM_HD static float clamp01(float v) { return v < 0.0f ? 0.0f : (v > 1.0f ? 1.0f : v); }
  // Hill's fit: sRGB -> the RRT's input space (with the RRT's saturation), the curve, -> sRGB.
  RM_HD static float acesCurve(float v) {
    const float a = v * (v + 0.0245786f) - 0.000090537f;
    const float b = v * (0.983729f * v + 0.4329510f) + 0.238081f;
    return a / b;
  }
  // The input scale that keeps 0.18 at 0.18 (acesCurve(0.18 k) = 0.18; solved in the tests).
  static constexpr float kAcesGrey = 1.46193f;
  RM_HD static Vec3f aces(const Vec3f& c) {
    const float r = c.x * kAcesGrey, g = c.y * kAcesGrey, b = c.z * kAcesGrey;
    const float i0 = 0.59719f * r + 0.35458f * g + 0.04823f * b;
    const float i1 = 0.07600f * r + 0.90834f * g + 0.01566f * b;
    const float i2 = 0.02840f * r + 0.13383f * g + 0.83777f * b;
    const float o0 = acesCurve(i0), o1 = acesCurve(i1), o2 = acesCurve(i2);
    return Vec3f(clamp01(1.60475f * o0 - 0.53108f * o1 - 0.07367f * o2),
                 clamp01(-0.10208f * o0 + 1.10813f * o1 - 0.00605f * o2),
                 clamp01(-0.00327f * o0 - 0.07276f * o1 + 1.07602f * o2));
  }
};

// White balance for a light of colour temperature `kelvin` (1667 to 25000 K): the gains that
// make a grey surface lit by it grey (green kept at 1), from the Planckian locus in Kim et al.'s
// cubic approximation (2002) to CIE xy, then XYZ and linear sRGB (D65). 6504 K gives about 1.
Vec3f whiteBalanceGains(float kelvin);
// The linear sRGB colour (green 1) of the Planckian radiator at `kelvin`, as above.
Vec3f planckianRgb(float kelvin);

}  // namespace rm
