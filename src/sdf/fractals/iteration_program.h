// Iteration programs: a fractal written in the scene file as a list of per-iteration steps (box
// and sphere folds, abs, plane, Menger, Sierpinski and octahedral folds, rotations, scaling,
// translation, a Mandelbulb power, a quaternion square, adding the point (Mandelbrot type) or a
// constant (Julia type)), in the manner of Mandelbulber's hybrid mode and Fragmentarium's KIFS
// scripts. The scene compiler turns the list into plain floats in the shape's parameter block
// (the parser encodes it: src/scene/parser.cpp, `fractal`), and this one estimator interprets it
// on every backend; the steps are the same for every lane, so the interpretation costs a
// predictable branch per step, not divergence.
//
// Each iteration applies, in order, every step whose iteration range holds it (`iterations:
// [first, last]`, counted from 1; `every: n`, every n-th of them; `repeat: k`, k times in a row).
// The orbit is z (3D) with a fourth component w for quaternion steps (0 at the start), and a
// running derivative dr (a scalar: every step here is conformal): folds and rotations leave it
// unchanged (they are isometries almost everywhere), `scale` multiplies it by |s|, a sphere fold
// by its factor, `mandelbulb` by n r^(n-1), `quaternion_square` by 2 |q|, and `add_c` adds |k|
// (d(z + k p)/dp). The orbit stops when |z|^2 + w^2 exceeds bailout^2. The estimate, `estimate:`,
//   linear:  |z| / |dr|               (Mandelbox-type; Hart et al.'s linear estimate for IFS)
//   log:     0.5 log|z| |z| / |dr|    (Mandelbulb and Julia sets; Hart, Sandin and Kauffman)
//   box:     d_box(z, size) / |dr|    (Menger-type: the distance to the unit cube it starts from,
//   scaled) sphere:  (|z| - size) / |dr|      (sphere-seeded IFS, Apollonian-type)
// These are the analytic estimates where the steps are conformal maps with known scale; for any
// other mix they are heuristics, as in every fractal renderer (lower render.step_factor if a
// render shows holes).
#pragma once

#include <math.h>

#include <cmath>
#include <string>

#include "sdf/fractals/bound.h"
#include "sdf/fractals/folds.h"
#include "sdf/shape.h"

namespace rm {

namespace iter {

enum StepOp : int {
  kNone = 0,
  kBoxFold = 1,          // p0: limit
  kSphereFold = 2,       // p0: min_radius^2, p1: fixed_radius^2, p2: fixed^2 / min^2
  kAbsFold = 3,          // p0..2: 1 for each axis folded
  kPlaneFold = 4,        // p0..2: unit normal, p3: offset (z reflected where dot(z, n) < offset)
  kRotate = 5,           // p0..8: the 3x3 matrix, row-major (z = M z)
  kScale = 6,            // p0: s, p1..3: (s - 1) c  (z = s z - (s - 1) c)
  kTranslate = 7,        // p0..2
  kMengerFold = 8,       // p0: s, p1..3: (s - 1) offset
  kSierpinskiFold = 9,   //
  kOctahedralFold = 10,  //
  kMandelbulb = 11,      // p0: power
  kAddC = 12,            // p0: k  (z += k p)
  kJuliaC = 13,          // p0..3: c (x, y, z, w)
  kQuaternionSquare = 14,
  kScaleAddC = 15,  // p0: s, p1: k  (z = s z + k p in one rounding; the parser fuses a `scale`
                    // about the origin followed by `add_c` into it, as the Mandelbox does)
  kSphereScaleAddC = 16,   // p0: min^2, p1: fixed^2, p2: fixed^2 / min^2, p3: s, p4: k: a
                           // sphere_fold followed by that fused step (z = z f s + k p), as the
                           // Mandelbox's iteration computes it
  kMandelbulbAddC = 17,    // p0: power, p1: k: mandelbulb then add_c, fused
  kQuaternionJuliaC = 18,  // p0..3: c: quaternion_square then julia_c, fused
  kStepOpCount = 19,
};

enum Estimate : int { kLinear = 0, kLog = 1, kBox = 2, kSphere = 3 };

constexpr int kMaxSteps = 16;
// A step: op, repeat, first, last, every, then 11 parameters.
constexpr int kStepFloats = 16;
constexpr int kStepParams = 5;  // where its parameters start
// The program: estimate, step count, whether any step uses the fourth component and whether the
// bound is a cube (both filled by prepare()), then kMaxSteps steps.
constexpr int kProgramHead = 4;
constexpr int kProgramFloats = kProgramHead + kMaxSteps * kStepFloats;

}  // namespace iter

struct IterationProgram {
  static constexpr const char* kName = "fractal";
  static constexpr ParamSpec kParams[] = {
      {"iterations", ParamType::Int, {12.0f}, 1.0f, 1000.0f, 0, "the most iterations per point"},
      {"bailout", ParamType::Float, {100.0f}, 1.0f, kNoMax, 0, "escape radius (of |z|, with w)"},
      {"size",
       ParamType::Float,
       {1.0f},
       0.0f,
       kNoMax,
       kExclusiveMin,
       "the starting shape's size for the box and sphere estimates (half width, radius)"},
      {"bound",
       ParamType::Float,
       {0.0f},
       0.0f,
       kNoMax,
       0,
       "radius of a sphere about the origin holding the whole set (0: none); far from it the "
       "distance to the sphere is used, which is much cheaper"},
      {"box_bound",
       ParamType::Float,
       {0.0f},
       0.0f,
       kNoMax,
       0,
       "instead: the half width of a cube about the origin holding the whole set (0: none)"},
  };
  // Extras: the program (encoded by the parser), then the bound (bound.h).
  static constexpr int kProgram = parsedFloats(kParams);
  static constexpr int kBound = kProgram + iter::kProgramFloats;
  static constexpr int kExtraParams = iter::kProgramFloats + kBoundParams;
  static constexpr bool kBoxBound = false;

  // The same estimate with a cube bound (box_bound), for boundedDistance.
  struct BoxBounded {
    static constexpr bool kBoxBound = true;
    template <bool kInfo, class F>
    RM_HD static F estimate(const Vec3<F>& p, const float* prm, SurfaceInfo<F>& info) {
      return IterationProgram::estimate<kInfo>(p, prm, info);
    }
  };

  static void prepare(float* prm, uint32_t features) {
    float* prog = prm + kProgram;
    prog[3] = prm[4] > 0.0f ? 1.0f : 0.0f;  // a cube bound
    if (prog[3] != 0.0f)
      setBound<true>(prm + kBound, prm[4], features);
    else
      setBound<false>(prm + kBound, prm[3] > 0.0f ? prm[3] : -1.0f, features);
    bool w = false;
    for (int k = 0; k < static_cast<int>(prog[1]); ++k) {
      const float* st = prog + iter::kProgramHead + k * iter::kStepFloats;
      const int op = static_cast<int>(st[0]);
      w = w || op == iter::kQuaternionSquare || op == iter::kQuaternionJuliaC ||
          (op == iter::kJuliaC && st[iter::kStepParams + 3] != 0.0f);
    }
    prog[2] = w ? 1.0f : 0.0f;
  }
  static float boundingRadius(const float* prm) {
    return prm[kProgram + 3] != 0.0f ? boundRadius<true>(prm + kBound)
                                     : boundRadius<false>(prm + kBound);
  }

  template <bool kInfo, class F>
  RM_HD static F distance(const Vec3<F>& p, const float* prm, SurfaceInfo<F>& info) {
    if (prm[kProgram + 3] != 0.0f)
      return boundedDistance<BoxBounded, kInfo>(p, prm, prm + kBound, info);
    return boundedDistance<IterationProgram, kInfo>(p, prm, prm + kBound, info);
  }

  // One step on the orbit (z, w) and its derivative dr, for the point p.
  // The Mandelbulb's power map z^n in spherical coordinates (the trig form, any real n), and
  // r^(n-1) for the derivative.
  template <class F>
  RM_HD RM_INLINE static Vec3<F> powerMap(const Vec3<F>& z, float n, F& rn1) {
    const F r = max(length(z), F(1e-30f));
    const F theta = acos(clamp(z.z / r, F(-1.0f), F(1.0f))) * F(n);
    const F phi = atan2(z.y, z.x) * F(n);
    rn1 = pow(r, F(n - 1.0f));
    const F rn = rn1 * r;
    const F st = sin(theta);
    return Vec3<F>(rn * st * cos(phi), rn * st * sin(phi), rn * cos(theta));
  }

  // kW: the orbit has a fourth component (a quaternion step); without, w stays 0 and is skipped.
  template <bool kW, class F>
  RM_HD RM_INLINE static void step(int op, const float* s, Vec3<F>& z, F& w, F& dr,
                                   const Vec3<F>& p) {
    switch (op) {
      case iter::kBoxFold: {
        const F l(s[0]);
        z = Vec3<F>(fms(clamp(z.x, -l, l), F(2.0f), z.x), fms(clamp(z.y, -l, l), F(2.0f), z.y),
                    fms(clamp(z.z, -l, l), F(2.0f), z.z));
        break;
      }
      case iter::kSphereFold: {
        const F r2 = kW ? fma(w, w, dot(z, z)) : dot(z, z);
        const F f = select(r2 < F(s[0]), F(s[2]),
                           select(r2 < F(s[1]), F(s[1]) / max(r2, F(1e-30f)), F(1.0f)));
        z = z * f;
        if (kW) w = w * f;
        dr = dr * f;
        break;
      }
      case iter::kAbsFold:
        if (s[0] != 0.0f) z.x = abs(z.x);
        if (s[1] != 0.0f) z.y = abs(z.y);
        if (s[2] != 0.0f) z.z = abs(z.z);
        break;
      case iter::kPlaneFold: {
        const Vec3<F> n{F(s[0]), F(s[1]), F(s[2])};
        const F t = min(dot(z, n) - F(s[3]), F(0.0f));
        z = z - n * (t * F(2.0f));
        break;
      }
      case iter::kRotate:
        z = Vec3<F>(fma(F(s[0]), z.x, fma(F(s[1]), z.y, F(s[2]) * z.z)),
                    fma(F(s[3]), z.x, fma(F(s[4]), z.y, F(s[5]) * z.z)),
                    fma(F(s[6]), z.x, fma(F(s[7]), z.y, F(s[8]) * z.z)));
        break;
      case iter::kScale:
        z = Vec3<F>(fms(z.x, F(s[0]), F(s[1])), fms(z.y, F(s[0]), F(s[2])),
                    fms(z.z, F(s[0]), F(s[3])));
        if (kW) w = w * F(s[0]);
        dr = dr * F(::fabsf(s[0]));
        break;
      case iter::kTranslate:
        z = z + Vec3<F>(F(s[0]), F(s[1]), F(s[2]));
        break;
      case iter::kMengerFold: {
        F x = abs(z.x), y = abs(z.y), c = abs(z.z);
        fold::sortDescending(x, y, c);
        x = fms(x, F(s[0]), F(s[1]));
        y = fms(y, F(s[0]), F(s[2]));
        c = fms(c, F(s[0]), F(s[3]));
        c = select(c < F(-0.5f * s[3]), c + F(s[3]), c);
        z = Vec3<F>(x, y, c);
        dr = dr * F(::fabsf(s[0]));
        break;
      }
      case iter::kSierpinskiFold:  // across x + y = 0, x + z = 0, y + z = 0
        fold::reflectPair(z.x, z.y, 1.0f);
        fold::reflectPair(z.x, z.z, 1.0f);
        fold::reflectPair(z.y, z.z, 1.0f);
        break;
      case iter::kOctahedralFold:  // across x = y, x = -y, x = z, x = -z
        fold::reflectPair(z.x, z.y, -1.0f);
        fold::reflectPair(z.x, z.y, 1.0f);
        fold::reflectPair(z.x, z.z, -1.0f);
        fold::reflectPair(z.x, z.z, 1.0f);
        break;
      case iter::kMandelbulb: {
        F rn1;
        z = powerMap(z, s[0], rn1);
        dr = rn1 * dr * F(s[0]);
        break;
      }
      case iter::kMandelbulbAddC: {
        F rn1;
        const Vec3<F> m = powerMap(z, s[0], rn1);
        dr = fma(rn1 * dr, F(s[0]), F(::fabsf(s[1])));
        z = fma(p, F(s[1]), m);
        break;
      }
      case iter::kQuaternionJuliaC: {
        const F a = z.x, b = z.y, c = z.z, d = w;
        const F q = sqrt(fma(a, a, fma(b, b, fma(c, c, d * d))));
        dr = dr * q * F(2.0f);
        const F two_a = a * F(2.0f);
        z = Vec3<F>(fnma(b, b, fnma(c, c, fnma(d, d, a * a))) + F(s[0]), fma(two_a, b, F(s[1])),
                    fma(two_a, c, F(s[2])));
        w = fma(two_a, d, F(s[3]));
        break;
      }
      case iter::kAddC:
        z = fma(p, F(s[0]), z);
        dr = dr + F(::fabsf(s[0]));
        break;
      case iter::kScaleAddC:
        z = fma(z, F(s[0]), p * F(s[1]));
        if (kW) w = w * F(s[0]);
        dr = fma(dr, F(::fabsf(s[0])), F(::fabsf(s[1])));
        break;
      case iter::kSphereScaleAddC: {
        const F r2 = kW ? fma(w, w, dot(z, z)) : dot(z, z);
        const F f = select(r2 < F(s[0]), F(s[2]),
                           select(r2 < F(s[1]), F(s[1]) / max(r2, F(1e-30f)), F(1.0f)));
        z = fma(z, f * F(s[3]), p * F(s[4]));
        if (kW) w = w * (f * F(s[3]));
        dr = fma(dr * f, F(::fabsf(s[3])), F(::fabsf(s[4])));
        break;
      }
      case iter::kJuliaC:
        z = z + Vec3<F>(F(s[0]), F(s[1]), F(s[2]));
        if (kW) w = w + F(s[3]);
        break;
      case iter::kQuaternionSquare: {
        const F a = z.x, b = z.y, c = z.z, d = w;
        const F q = sqrt(fma(a, a, fma(b, b, fma(c, c, d * d))));  // kW is set for this step
        dr = dr * q * F(2.0f);
        const F two_a = a * F(2.0f);
        z = Vec3<F>(fnma(b, b, fnma(c, c, fnma(d, d, a * a))), two_a * b, two_a * c);
        w = two_a * d;
        break;
      }
      default:
        break;
    }
  }

  template <bool kInfo, class F>
  RM_HD static F estimate(const Vec3<F>& p, const float* prm, SurfaceInfo<F>& info) {
    // bailout at its largest (1e9): no escape test, every point runs every iteration.
    if (prm[1] >= kNoMax)
      return prm[kProgram + 2] != 0.0f ? iterate<kInfo, true, false>(p, prm, info)
                                       : iterate<kInfo, false, false>(p, prm, info);
    return prm[kProgram + 2] != 0.0f ? iterate<kInfo, true, true>(p, prm, info)
                                     : iterate<kInfo, false, true>(p, prm, info);
  }

  template <bool kInfo, bool kW, bool kEscape, class F>
  RM_HD static F iterate(const Vec3<F>& p, const float* prm, SurfaceInfo<F>& info) {
    const int iterations = static_cast<int>(prm[0]);
    const F bailout2(prm[1] * prm[1]);
    const float* prog = prm + kProgram;
    const int mode = static_cast<int>(prog[0]);
    const int steps = static_cast<int>(prog[1]);
    // The steps decoded once, not once an iteration.
    int op[iter::kMaxSteps], repeat[iter::kMaxSteps], first[iter::kMaxSteps], last[iter::kMaxSteps],
        every[iter::kMaxSteps];
    for (int k = 0; k < steps; ++k) {
      const float* st = prog + iter::kProgramHead + k * iter::kStepFloats;
      op[k] = static_cast<int>(st[0]);
      repeat[k] = static_cast<int>(st[1]);
      first[k] = static_cast<int>(st[2]);
      last[k] = static_cast<int>(st[3]);
      every[k] = static_cast<int>(st[4]);
    }
    Vec3<F> z = p;
    F w(0.0f), dr(1.0f);
    fold::Escape<kInfo, F> orbit;
    for (int i = 1; i <= iterations; ++i) {
      Vec3<F> zn = z;
      F wn = w, drn = dr;
      for (int k = 0; k < steps; ++k) {
        if (i < first[k] || i > last[k] || (every[k] > 1 && (i - first[k]) % every[k] != 0))
          continue;
        const float* sp = prog + iter::kProgramHead + k * iter::kStepFloats + iter::kStepParams;
        for (int r = 0; r < repeat[k]; ++r) step<kW>(op[k], sp, zn, wn, drn, p);
      }
      if constexpr (!kEscape) {
        z = zn, w = wn, dr = drn;
        if (kInfo) {
          orbit.trap = min(orbit.trap, kW ? fma(w, w, dot(z, z)) : dot(z, z));
          orbit.count = orbit.count + F(1.0f);
        }
        continue;
      }
      z = select(orbit.active, zn, z);
      if (kW) w = select(orbit.active, wn, w);
      dr = select(orbit.active, drn, dr);
      if (!orbit.next(kW ? fma(w, w, dot(z, z)) : dot(z, z), bailout2)) break;
    }
    orbit.report(info);
    const F adr = max(abs(dr), F(1e-30f));
    switch (mode) {
      case iter::kLog: {
        const F r = sqrt(kW ? fma(w, w, dot(z, z)) : dot(z, z));
        return F(0.5f) * log(max(r, F(1e-30f))) * r / adr;
      }
      case iter::kBox: {
        const Vec3<F> q = abs(z) - Vec3<F>(prm[2]);
        return (length(max(q, F(0.0f))) + min(maxComponent(q), F(0.0f))) / adr;
      }
      case iter::kSphere:
        return (length(z) - F(prm[2])) / adr;
      default:
        return length(z) / adr;
    }
  }
};

}  // namespace rm
