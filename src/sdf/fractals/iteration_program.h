// Iteration programs: a fractal written in the scene file as a list of per-iteration steps (box
// and sphere folds, abs, plane, Menger, Sierpinski and octahedral folds, rotations, scaling,
// translation, a Mandelbulb power, a quaternion square, adding the point (Mandelbrot type) or a
// constant (Julia type)), in the manner of Mandelbulber's hybrid mode and Fragmentarium's KIFS
// scripts. The scene compiler turns the list into plain floats in the shape's parameter block
// (the parser encodes it: src/scene/parser_fractal.cpp, `fractal`), and this one estimator
// interprets it on every backend; the steps are the same for every lane, so the interpretation
// costs a predictable branch per step, not divergence.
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
#include <type_traits>

#include "sdf/fractals/bound.h"
#include "sdf/fractals/folds.h"
#include "sdf/fractals/mandelbulber/steps.h"
#include "sdf/shape.h"

namespace rm {

namespace iter {

enum StepOp : int {
  kNone = 0,
  kBoxFold = 1,          // p0..2: limit per axis
  kSphereFold = 2,       // p0: min_radius^2, p1: fixed_radius^2, p2: fixed^2 / min^2
  kAbsFold = 3,          // p0..2: 1 for each axis folded
  kPlaneFold = 4,        // p0..2: unit normal, p3: offset (z reflected where dot(z, n) < offset)
  kRotate = 5,           // p0..8: the 3x3 matrix, row-major (z = M z)
  kScale = 6,            // p0: s, p1..3: (s - 1) c  (z = s z - (s - 1) c)
  kTranslate = 7,        // p0..2
  kMengerFold = 8,       // p0: s, p1..3: (s - 1) offset, p4: -(s - 1) offset.z / 2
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
  kInvert = 19,            // p0: radius^2 (z = z r^2 / |z|^2, the sphere inversion)
  kModFold = 20,           // p0..2: period per axis (0: none), p3..5: 1 / period
  kAddCPlain = 21,         // p0..2: k per axis (z += k p; dr unchanged: the formula step before
                           // added its 1, as Mandelbulber's formulas do)
  kStepOpCount = 22,
};

enum Estimate : int {
  kLinear = 0,
  kLog = 1,
  kBox = 2,
  kSphere = 3,
  kKleinian = 4,
  kPlane = 5,
  kMaxAxis = 6,      // max |z_i| / dr (Mandelbulber's "max axis")
  kJosKleinian = 7,  // min(z.y, a) / max(dr, b), z.y first folded to min(z.y, v - z.y) if v > 0
  kEstimateCount = 8,
};

// The orbit's components: 3 (z), 4 (z, w: a quaternion step), or 4 with the derivative carried
// squared (quaternion programs whose steps all scale it: no square root an iteration).
enum OrbitKind : int { k3 = 0, k4 = 1, k4Squared = 2 };

// A step kind as a type, for the loops with their steps fixed at compile time.
template <int kOp>
using Op = std::integral_constant<int, kOp>;

constexpr int kMaxSteps = 24;
// A step's entry: op, repeat, first, last, every, run, and where its parameters start in the
// program's pool of parameters; one spare.
constexpr int kEntryFloats = 8;
constexpr int kEntryParams = 6;  // the offset of its parameters in the pool
// The program: estimate, step count, whether any step uses the fourth component and whether the
// bound is a cube (both filled by prepare()), whether the estimate is by the gradient of |z|
// (Mandelbulber's delta DE), the Jos-Kleinian estimate's three constants; then kMaxSteps
// entries, then the pool.
constexpr int kProgramHead = 8;
constexpr int kPoolFloats = 512;
constexpr int kEntries = kProgramHead;
constexpr int kPool = kProgramHead + kMaxSteps * kEntryFloats;
constexpr int kProgramFloats = kPool + kPoolFloats;
// Op codes from this one on are the formula steps of sdf/fractals/mandelbulber/steps.h.
constexpr int kFormulaOps = mbf::kFirstOp;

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
      {"factor",
       ParamType::Float,
       {1.0f},
       0.0f,
       1.0f,
       kExclusiveMin,
       "the estimate times this (below 1 for formulas whose estimate overshoots)"},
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
    bool w = false, adds = false, formula = false;
    for (int k = 0; k < static_cast<int>(prog[1]); ++k) {
      const float* st = prog + iter::kEntries + k * iter::kEntryFloats;
      const float* sp = prog + iter::kPool + static_cast<int>(st[iter::kEntryParams]);
      const int op = static_cast<int>(st[0]);
      w = w || op == iter::kQuaternionSquare || op == iter::kQuaternionJuliaC ||
          (op == iter::kJuliaC && sp[3] != 0.0f) ||
          (op >= iter::kFormulaOps && mbf::usesW(op - iter::kFormulaOps));
      adds = adds || op == iter::kAddC || op == iter::kScaleAddC || op == iter::kSphereScaleAddC ||
             op == iter::kMandelbulbAddC || op == iter::kAddCPlain;
      formula = formula || op >= iter::kFormulaOps;
    }
    // The derivative squared only for programs whose steps all multiply it (no formula step:
    // those add to it).
    prog[2] = static_cast<float>(!w ? iter::k3 : (adds || formula) ? iter::k4 : iter::k4Squared);
  }
  static float boundingRadius(const float* prm) {
    return prm[kProgram + 3] != 0.0f ? boundRadius<true>(prm + kBound)
                                     : boundRadius<false>(prm + kBound);
  }

  // The estimate is interpret(), defined below, out of the class: compiled once for the CPU's
  // lane types (in iteration_program.cpp), not in every file that evaluates a scene. (It takes
  // copies of the point and the surface info; the instruction counts were the same without.)
  template <bool kInfo, class F>
  RM_HD RM_INLINE static F distance(const Vec3<F>& p, const float* prm, SurfaceInfo<F>& info) {
    const Vec3<F> q = p;
    SurfaceInfo<F> si;
    const F d = interpret<kInfo>(q, prm, si);
    if (kInfo) info = si;
    return d;
  }
  template <bool kInfo, class F>
  RM_HD static F interpret(const Vec3<F>& p, const float* prm, SurfaceInfo<F>& info);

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
  // kD2: dr holds the derivative squared (only steps that scale it, no add_c): each factor
  // enters squared, and the quaternion square's 2 |q| as 4 |q|^2, with no square root.
  template <bool kW, bool kD2, class F>
  RM_HD RM_INLINE static void scaleDr(F& dr, const F& f) {
    dr = kD2 ? dr * (f * f) : dr * f;
  }
  template <bool kW, bool kD2, class F>
  RM_HD RM_INLINE static void step(int op, const float* s, Vec3<F>& z, F& w, F& dr,
                                   const Vec3<F>& p, int i) {
    switch (op) {
      case iter::kBoxFold: {
        const F lx(s[0]), ly(s[1]), lz(s[2]);
        z = Vec3<F>(fms(clamp(z.x, -lx, lx), F(2.0f), z.x), fms(clamp(z.y, -ly, ly), F(2.0f), z.y),
                    fms(clamp(z.z, -lz, lz), F(2.0f), z.z));
        break;
      }
      case iter::kInvert: {
        const F f = F(s[0]) / max(kW ? fma(w, w, dot(z, z)) : dot(z, z), F(1e-30f));
        z = z * f;
        if (kW) w = w * f;
        scaleDr<kW, kD2>(dr, f);
        break;
      }
      case iter::kModFold:  // z - period round(z / period): into [-period / 2, period / 2]
        if (s[0] != 0.0f) z.x = fnma(floor(fma(z.x, F(s[3]), F(0.5f))), F(s[0]), z.x);
        if (s[1] != 0.0f) z.y = fnma(floor(fma(z.y, F(s[4]), F(0.5f))), F(s[1]), z.y);
        if (s[2] != 0.0f) z.z = fnma(floor(fma(z.z, F(s[5]), F(0.5f))), F(s[2]), z.z);
        break;
      case iter::kSphereFold: {
        const F r2 = kW ? fma(w, w, dot(z, z)) : dot(z, z);
        const F f = select(r2 < F(s[0]), F(s[2]),
                           select(r2 < F(s[1]), F(s[1]) / max(r2, F(1e-30f)), F(1.0f)));
        z = z * f;
        if (kW) w = w * f;
        scaleDr<kW, kD2>(dr, f);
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
        scaleDr<kW, kD2>(dr, F(::fabsf(s[0])));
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
        c = select(c < F(s[4]), c + F(s[3]), c);
        z = Vec3<F>(x, y, c);
        scaleDr<kW, kD2>(dr, F(::fabsf(s[0])));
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
        scaleDr<kW, kD2>(dr, rn1 * F(s[0]));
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
        const F q2 = fma(a, a, fma(b, b, fma(c, c, d * d)));
        dr = kD2 ? dr * q2 * F(4.0f) : dr * sqrt(q2) * F(2.0f);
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
      case iter::kAddCPlain:  // z += k p, the derivative left as the formula step before set it
        z = Vec3<F>(fma(p.x, F(s[0]), z.x), fma(p.y, F(s[1]), z.y), fma(p.z, F(s[2]), z.z));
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
        const F a = z.x, b = z.y, c = z.z, d = w;  // kW is set for this step
        const F q2 = fma(a, a, fma(b, b, fma(c, c, d * d)));
        dr = kD2 ? dr * q2 * F(4.0f) : dr * sqrt(q2) * F(2.0f);
        const F two_a = a * F(2.0f);
        z = Vec3<F>(fnma(b, b, fnma(c, c, fnma(d, d, a * a))), two_a * b, two_a * c);
        w = two_a * d;
        break;
      }
      default:
        if (op >= iter::kFormulaOps) mbf::apply<kW>(op - iter::kFormulaOps, s, z, w, dr, p, i - 1);
        break;
    }
  }

  // Step kOp, known at compile time: a formula step inlined (step() calls their dispatcher).
  template <bool kW, bool kD2, int kOp, class F>
  RM_HD RM_INLINE static void fixedStep(const float* s, Vec3<F>& z, F& w, F& dr, const Vec3<F>& p,
                                        int i) {
    if constexpr (kOp >= iter::kFormulaOps)
      mbf::StepAt<kOp - iter::kFormulaOps>::template apply<kW>(s, z, w, dr, p, i - 1);
    else
      step<kW, kD2>(kOp, s, z, w, dr, p, i);
  }

  template <bool kInfo, class F>
  RM_HD static F estimate(const Vec3<F>& p, const float* prm, SurfaceInfo<F>& info) {
    const int orbit = static_cast<int>(prm[kProgram + 2]);
    if (prm[kProgram + 4] != 0.0f)  // by the gradient of |z|: no derivative to carry
      return orbit == iter::k3 ? gradient<kInfo, false>(p, prm, info)
                               : gradient<kInfo, true>(p, prm, info);
    // bailout at its largest (1e9): no escape test, every point runs every iteration.
    if (prm[1] >= kNoMax) {
      if (orbit == iter::k3) return iterate<kInfo, false, false, false>(p, prm, info);
      if (orbit == iter::k4) return iterate<kInfo, true, false, false>(p, prm, info);
      return iterate<kInfo, true, true, false>(p, prm, info);
    }
    if (orbit == iter::k3) return iterate<kInfo, false, false, true>(p, prm, info);
    if (orbit == iter::k4) return iterate<kInfo, true, false, true>(p, prm, info);
    return iterate<kInfo, true, true, true>(p, prm, info);
  }

  // The orbit loop: body(z, w, dr, i) applies iteration i's steps; without an escape test every
  // lane runs every iteration, with one each lane keeps its orbit from where it escaped. With
  // cap, a lane runs at most *cap iterations (the gradient's neighbours run as many as the point).
  template <bool kInfo, bool kW, bool kEscape, class F, class Body>
  RM_HD RM_INLINE static void run(int iterations, const F& bailout2, Vec3<F>& z, F& w, F& dr,
                                  fold::Escape<kInfo, F>& orbit, const F* cap, const Body& body) {
    for (int i = 1; i <= iterations; ++i) {
      if constexpr (kEscape) {
        if (cap != nullptr) {
          orbit.active = orbit.active & (F(static_cast<float>(i)) <= *cap);
          if (none(orbit.active)) break;
        }
      }
      Vec3<F> zn = z;
      F wn = w, drn = dr;
      body(zn, wn, drn, i);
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
  }

  // The orbit of p: z, w and dr after the program's iterations.
  template <bool kInfo, bool kW, bool kD2, bool kEscape, class F>
  RM_HD static void orbitOf(const Vec3<F>& p, const float* prm, Vec3<F>& z, F& w, F& dr,
                            fold::Escape<kInfo, F>& orbit, const F* cap) {
    const int iterations = static_cast<int>(prm[0]);
    const F bailout2(prm[1] * prm[1]);
    const float* prog = prm + kProgram;
    const int steps = static_cast<int>(prog[1]);
    // The steps decoded once, not once an iteration.
    int op[iter::kMaxSteps], repeat[iter::kMaxSteps], first[iter::kMaxSteps], last[iter::kMaxSteps],
        every[iter::kMaxSteps], span[iter::kMaxSteps];
    const float* sp[iter::kMaxSteps];
    for (int k = 0; k < steps; ++k) {
      const float* st = prog + iter::kEntries + k * iter::kEntryFloats;
      op[k] = static_cast<int>(st[0]);
      repeat[k] = static_cast<int>(st[1]);
      first[k] = static_cast<int>(st[2]);
      last[k] = static_cast<int>(st[3]);
      every[k] = static_cast<int>(st[4]);
      span[k] = static_cast<int>(st[5]);
      sp[k] = prog + iter::kPool + static_cast<int>(st[iter::kEntryParams]);
    }
    z = p;
    w = F(0.0f);
    dr = F(1.0f);
    // Programs of one step, or two, that run every iteration once (the built-ins' forms, and most
    // single-formula fractals) run a loop with those steps fixed at compile time: no dispatch.
    bool uniform = steps <= 2;
    for (int k = 0; k < steps; ++k)
      uniform = uniform && repeat[k] == 1 && first[k] == 1 && last[k] >= iterations &&
                every[k] == 1 && span[k] >= 1;
    const float* sp0 = steps > 0 ? sp[0] : prog;
    const float* sp1 = steps > 1 ? sp[1] : prog;
    const auto fixed = [&](auto a, auto b) {
      run<kInfo, kW, kEscape>(iterations, bailout2, z, w, dr, orbit, cap,
                              [&](Vec3<F>& zn, F& wn, F& drn, int i) {
                                fixedStep<kW, kD2, decltype(a)::value>(sp0, zn, wn, drn, p, i);
                                if (decltype(b)::value != iter::kNone)
                                  fixedStep<kW, kD2, decltype(b)::value>(sp1, zn, wn, drn, p, i);
                              });
    };
    bool done = false;
    if (uniform) {
      using iter::Op;
      const int a = steps > 0 ? op[0] : int(iter::kNone), b = steps == 2 ? op[1] : int(iter::kNone);
      if constexpr (!kW && !kEscape) {
        if (a == iter::kMengerFold && b == iter::kNone)
          fixed(Op<iter::kMengerFold>(), Op<iter::kNone>()), done = true;
      }
      if constexpr (!kW && kEscape) {
        if (a == iter::kMandelbulbAddC && b == iter::kNone)
          fixed(Op<iter::kMandelbulbAddC>(), Op<iter::kNone>()), done = true;
        else if (a == iter::kBoxFold && b == iter::kSphereScaleAddC)
          fixed(Op<iter::kBoxFold>(), Op<iter::kSphereScaleAddC>()), done = true;
        else if (a >= iter::kFormulaOps && (b == iter::kAddCPlain || b == iter::kNone))
          // A formula step alone or followed by its constant: most imported single formulas.
          done = mbf::withStep(a - iter::kFormulaOps, [&](auto k) {
            if (b == iter::kNone)
              fixed(Op<iter::kFormulaOps + decltype(k)::value>(), Op<iter::kNone>());
            else
              fixed(Op<iter::kFormulaOps + decltype(k)::value>(), Op<iter::kAddCPlain>());
          });
      }
      if constexpr (kW && kD2 && kEscape) {
        if (a == iter::kQuaternionJuliaC && b == iter::kNone)
          fixed(Op<iter::kQuaternionJuliaC>(), Op<iter::kNone>()), done = true;
      }
    }
    if (!done)
      run<kInfo, kW, kEscape>(
          iterations, bailout2, z, w, dr, orbit, cap, [&](Vec3<F>& zn, F& wn, F& drn, int i) {
            for (int k = 0; k < steps; ++k) {
              if (i < first[k] || i > last[k] || (i - first[k]) % every[k] >= span[k]) continue;
              for (int r = 0; r < repeat[k]; ++r) step<kW, kD2>(op[k], sp[k], zn, wn, drn, p, i);
            }
          });
  }

  template <bool kInfo, bool kW, bool kD2, bool kEscape, class F>
  RM_HD static F iterate(const Vec3<F>& p, const float* prm, SurfaceInfo<F>& info) {
    Vec3<F> z;
    F w, dr;
    fold::Escape<kInfo, F> orbit;
    orbitOf<kInfo, kW, kD2, kEscape>(p, prm, z, w, dr, orbit, static_cast<const F*>(nullptr));
    orbit.report(info);
    const F adr = kD2 ? sqrt(max(dr, F(1e-30f))) : max(abs(dr), F(1e-30f));
    return fromOrbit<kW>(z, w, adr, prm) * F(prm[5]);
  }

  // The estimate from the orbit's end and the derivative's magnitude g.
  template <bool kW, class F>
  RM_HD static F fromOrbit(Vec3<F> z, const F& w, const F& g, const float* prm) {
    const float* prog = prm + kProgram;
    switch (static_cast<int>(prog[0])) {
      case iter::kLog: {
        const F r = sqrt(kW ? fma(w, w, dot(z, z)) : dot(z, z));
        return F(0.5f) * log(max(r, F(1e-30f))) * r / g;
      }
      case iter::kBox: {
        const Vec3<F> q = abs(z) - Vec3<F>(prm[2]);
        return (length(max(q, F(0.0f))) + min(maxComponent(q), F(0.0f))) / g;
      }
      case iter::kSphere:
        return (length(z) - F(prm[2])) / g;
      case iter::kKleinian: {  // Knighty's: a thin slab about the plane z = 0, size thick
        const F rxy = sqrt(fma(z.x, z.x, z.y * z.y));
        return max(rxy - F(prm[2]), abs(rxy * z.z) / max(length(z), F(1e-30f))) / g;
      }
      case iter::kPlane:  // the distance to the plane z = 0
        return abs(z.z) / g;
      case iter::kMaxAxis:
        return maxComponent(abs(z)) / g;
      case iter::kJosKleinian: {
        if (prog[5] > 0.0f) z.y = min(z.y, F(prog[5]) - z.y);
        return min(z.y, F(prog[6])) / max(g, F(prog[7]));
      }
      default:
        return length(z) / g;
    }
  }

  // Mandelbulber's delta DE: the gradient of |z| after the iterations, by forward differences
  // (the neighbours run as many iterations as the point), and r / (2 |grad r|) or, for the log
  // estimate, r log r / (2 |grad r|).
  template <bool kInfo, bool kW, class F>
  RM_HD static F gradient(const Vec3<F>& p, const float* prm, SurfaceInfo<F>& info) {
    Vec3<F> z;
    F w, dr;
    fold::Escape<true, F> orbit;
    orbitOf<true, kW, false, true>(p, prm, z, w, dr, orbit, static_cast<const F*>(nullptr));
    if (kInfo) orbit.report(info);
    const auto radius = [](const Vec3<F>& a, const F& b) {
      return sqrt(kW ? fma(b, b, dot(a, a)) : dot(a, a));
    };
    const F r = radius(z, w);
    const F h = F(1e-4f) * max(length(p), F(1.0f));
    F g2(0.0f);
    for (int a = 0; a < 3; ++a) {
      const Vec3<F> q(a == 0 ? p.x + h : p.x, a == 1 ? p.y + h : p.y, a == 2 ? p.z + h : p.z);
      Vec3<F> zq;
      F wq, drq;
      fold::Escape<true, F> o;
      orbitOf<true, kW, false, true>(q, prm, zq, wq, drq, o, &orbit.count);
      const F d = (radius(zq, wq) - r) / h;
      g2 = fma(d, d, g2);
    }
    const F g = max(sqrt(g2), F(1e-30f)) * F(2.0f);
    const int mode = static_cast<int>(prm[kProgram]);
    const F base = mode == iter::kLog ? log(max(r, F(1e-30f))) * r
                   : (mode == iter::kKleinian || mode == iter::kJosKleinian)
                       ? fromOrbit<kW>(z, w, F(0.5f), prm)
                       : r;
    return base / g * F(prm[5]);
  }
};

template <bool kInfo, class F>
RM_HD F IterationProgram::interpret(const Vec3<F>& p, const float* prm, SurfaceInfo<F>& info) {
  if (prm[kProgram + 3] != 0.0f)
    return boundedDistance<BoxBounded, kInfo>(p, prm, prm + kBound, info);
  return boundedDistance<IterationProgram, kInfo>(p, prm, prm + kBound, info);
}

// The interpreter is large (every step, for every orbit form, and a loop of its own for each
// common formula): the CPU's renderers, the tests and the tools call one copy of it for the
// scalar and the two-packet lanes, explicitly instantiated in iteration_program.cpp. CUDA
// compiles its own.
#if !defined(__CUDACC__)
struct TwinPack;
extern template float IterationProgram::interpret<false, float>(const Vec3<float>&, const float*,
                                                                SurfaceInfo<float>&);
extern template float IterationProgram::interpret<true, float>(const Vec3<float>&, const float*,
                                                               SurfaceInfo<float>&);
extern template TwinPack IterationProgram::interpret<false, TwinPack>(const Vec3<TwinPack>&,
                                                                      const float*,
                                                                      SurfaceInfo<TwinPack>&);
extern template TwinPack IterationProgram::interpret<true, TwinPack>(const Vec3<TwinPack>&,
                                                                     const float*,
                                                                     SurfaceInfo<TwinPack>&);
#endif

}  // namespace rm
