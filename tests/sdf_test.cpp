// Tests of the distance estimators, of the SDF program's stack machine and of sphere tracing,
// each against an independent reference written here: closed-form ray intersections, direct
// point-membership tests of the shapes, and double-precision implementations of the fractal
// formulas. No expected value below is an output of the code under test.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

// GCC 12 false positive in its own AVX-512 headers once kernels are instantiated on 512-bit
// packets (_mm512_undefined_ps self-initialises; GCC bug 105593).
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ < 13
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include "core/simd_lanes.h"
#include "render/march.h"
#include "scene/fractal_library.h"
#include "scene/scene.h"
#include "sdf/evaluate.h"

namespace {

// ---------------------------------------------------------------------------------------------
// Small double-precision geometry for the references.

struct D3 {
  double x = 0.0, y = 0.0, z = 0.0;
};
D3 operator+(D3 a, D3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
D3 operator-(D3 a, D3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
D3 operator*(D3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
D3 operator*(D3 a, D3 b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }  // per component
double dot(D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double len(D3 a) { return std::sqrt(dot(a, a)); }
D3 unit(D3 a) { return a * (1.0 / len(a)); }
double get(D3 a, int i) { return i == 0 ? a.x : i == 1 ? a.y : a.z; }

// Scene parameters are floats: round every random value to float before it is written into a
// scene, so the reference sees exactly the number the scene does.
double f32(double v) { return static_cast<double>(static_cast<float>(v)); }
D3 f32(D3 a) { return {f32(a.x), f32(a.y), f32(a.z)}; }
rm::Vec3f toF(D3 a) {
  return rm::Vec3f(static_cast<float>(a.x), static_cast<float>(a.y), static_cast<float>(a.z));
}

struct M3 {
  double m[9];
  D3 apply(D3 v) const {
    return {m[0] * v.x + m[1] * v.y + m[2] * v.z, m[3] * v.x + m[4] * v.y + m[5] * v.z,
            m[6] * v.x + m[7] * v.y + m[8] * v.z};
  }
  D3 applyTransposed(D3 v) const {
    return {m[0] * v.x + m[3] * v.y + m[6] * v.z, m[1] * v.x + m[4] * v.y + m[7] * v.z,
            m[2] * v.x + m[5] * v.y + m[8] * v.z};
  }
};
M3 mul(const M3& a, const M3& b) {
  M3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r.m[3 * i + j] += a.m[3 * i + k] * b.m[3 * k + j];
  return r;
}
// The scene format's `rotate: [x, y, z]` (degrees): about x, then y, then z, fixed axes, i.e. the
// object is turned by R = Rz Ry Rx (right-handed rotations).
M3 eulerRotation(D3 deg) {
  const double k = 3.14159265358979323846 / 180.0;
  const double cx = std::cos(deg.x * k), sx = std::sin(deg.x * k);
  const double cy = std::cos(deg.y * k), sy = std::sin(deg.y * k);
  const double cz = std::cos(deg.z * k), sz = std::sin(deg.z * k);
  const M3 rx{{1, 0, 0, 0, cx, -sx, 0, sx, cx}};
  const M3 ry{{cy, 0, sy, 0, 1, 0, -sy, 0, cy}};
  const M3 rz{{cz, -sz, 0, sz, cz, 0, 0, 0, 1}};
  return mul(rz, mul(ry, rx));
}

double uni(std::mt19937& g, double a, double b) {
  return std::uniform_real_distribution<double>(a, b)(g);
}
D3 randomUnit(std::mt19937& g) {
  std::normal_distribution<double> n(0.0, 1.0);
  for (;;) {
    const D3 v{n(g), n(g), n(g)};
    if (len(v) > 1e-6) return unit(v);
  }
}
D3 inBox(std::mt19937& g, double e) { return {uni(g, -e, e), uni(g, -e, e), uni(g, -e, e)}; }
D3 inBall(std::mt19937& g, double r) { return randomUnit(g) * (r * std::cbrt(uni(g, 0.0, 1.0))); }

// ---------------------------------------------------------------------------------------------
// Scenes.

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(static_cast<float>(v)));
  return buf;
}
std::string vec(D3 v) {
  std::string s("[");  // appended piecewise: GCC 12 warns (-Wrestrict) on "[" + std::string&&
  s += num(v.x);
  s += ", ";
  s += num(v.y);
  s += ", ";
  s += num(v.z);
  s += "]";
  return s;
}

const char* const kAbsoluteRender =
    "render: {epsilon_mode: absolute, epsilon: 1e-5, max_steps: 1000}\n";

// `features`: the Feature bits the scene is compiled with (the shapes' prepare() hooks read them).
std::unique_ptr<rm::CompiledScene> compileObject(const std::string& node,
                                                 uint32_t features = rm::kFeatureAll) {
  rm::Scene scene =
      rm::parseScene(std::string(kAbsoluteRender) + "object: " + node + "\n", "sdf_test");
  scene.settings.features = features;
  return rm::compileScene(scene);
}

// The fractals' formulas are compared with their references with the bounding spheres off (far
// from the set, the bound replaces the formula by |p| - R; tested separately below), once with
// each form of the Mandelbulb's power map.
constexpr uint32_t kNoBounds = rm::kFeatureAll & ~rm::kFeatureBounds;
constexpr uint32_t kTrigNoBounds = kNoBounds & ~rm::kFeaturePolynomialBulb;

float de(const rm::CompiledScene& f, D3 p) { return rm::distanceAt(f.program, toF(p)); }

// ---------------------------------------------------------------------------------------------
// 1. Sphere tracing against closed-form intersections.
//
// For a convex shape and a ray that enters it at t0 through a supporting plane whose normal makes
// the angle theta with the ray, an exact distance at t0 - delta is at least delta * cos(theta)
// (the shape lies behind the plane) and at most delta. The marcher stops at the first sample
// with distance < epsilon and never passes t0, so its t lies in [t0 - eps / cos(theta), t0], up to
// float rounding of the sample points (|p| < 10, so a few 1e-6). Rays with cos(theta) < 0.1 are
// not compared; a miss must pass the shape by more than 1e-3 to be counted as one.

struct Hit {
  bool hit;
  double t;
};

Hit marchRay(const rm::CompiledScene& f, D3 o, D3 d) {
  uint64_t evals = 0;
  const rm::MarchState<float> r = rm::march(f, toF(o), toF(d), true, 0.0f, evals);
  return {r.hit, static_cast<double>(r.t)};
}

constexpr double kEps = 1e-5;         // the scenes' absolute epsilon
constexpr double kFloatSlack = 5e-6;  // float rounding of sample points and distances
constexpr double kMinCos = 0.1;

struct HitStats {
  int hits = 0, misses = 0;
};

// A ray the reference says passes the shape by more than 1e-3 must miss.
void checkMiss(const rm::CompiledScene& f, D3 o, D3 d, HitStats& stats) {
  const Hit h = marchRay(f, o, d);
  ++stats.misses;
  EXPECT_FALSE(h.hit) << "ray from " << vec(o) << " along " << vec(d)
                      << " misses by > 1e-3 but reported a hit at t = " << h.t;
}

// A ray the reference says enters the shape at tRef, the entry plane's normal at cosTheta to it.
void checkHit(const rm::CompiledScene& f, D3 o, D3 d, double tRef, double cosTheta,
              HitStats& stats) {
  if (cosTheta < kMinCos) return;
  const Hit h = marchRay(f, o, d);
  ++stats.hits;
  ASSERT_TRUE(h.hit) << "ray from " << vec(o) << " along " << vec(d)
                     << " should hit at t = " << tRef;
  EXPECT_GE(h.t, tRef - (kEps + kFloatSlack) / cosTheta - kFloatSlack)
      << "ray from " << vec(o) << " along " << vec(d) << ", cos " << cosTheta;
  EXPECT_LE(h.t, tRef + kFloatSlack / cosTheta + kFloatSlack)
      << "ray from " << vec(o) << " along " << vec(d) << ", cos " << cosTheta;
}

// A random ray direction, exactly representable in float (so the reference uses the same ray).
D3 floatDirection(D3 d) { return f32(unit(d)); }

TEST(SdfRayHit, SphereMatchesQuadratic) {
  std::mt19937 rng(101);
  HitStats stats;
  for (int s = 0; s < 12; ++s) {
    const D3 c = f32(inBox(rng, 1.0));
    const double radius = f32(uni(rng, 0.3, 1.5));
    const auto frame =
        compileObject("{sphere: {radius: " + num(radius) + "}, translate: " + vec(c) + "}");
    for (int k = 0; k < 150; ++k) {
      const D3 o = f32(c + randomUnit(rng) * uni(rng, radius + 0.2, 6.0));
      const D3 target = k % 3 == 0 ? c + randomUnit(rng) * 4.0 : c + inBall(rng, radius * 1.3);
      const D3 d = floatDirection(target - o);
      // |o + t d - c|^2 = R^2.
      const D3 oc = o - c;
      const double a = dot(d, d), b = 2.0 * dot(d, oc), cc = dot(oc, oc) - radius * radius;
      const double disc = b * b - 4.0 * a * cc;
      const double tClosest = std::max(0.0, -dot(oc, d) / a);
      const double missBy = len(oc + d * tClosest) - radius;
      if (disc < 0.0 || (-b + std::sqrt(disc)) < 0.0) {
        if (missBy > 1e-3) checkMiss(*frame, o, d, stats);
        continue;
      }
      const double t = (-b - std::sqrt(disc)) / (2.0 * a);
      const D3 n = unit(o + d * t - c);
      checkHit(*frame, o, d, t, std::abs(dot(n, d)) / len(d), stats);
    }
  }
  EXPECT_GT(stats.hits, 900);
  EXPECT_GT(stats.misses, 200);
}

TEST(SdfRayHit, PlaneMatchesRayPlaneFormula) {
  std::mt19937 rng(102);
  HitStats stats;
  for (int s = 0; s < 12; ++s) {
    // A normal of any length: the estimator must normalise it.
    const D3 normal = f32(randomUnit(rng) * uni(rng, 0.5, 2.0));
    const double offset = f32(uni(rng, -1.0, 1.0));
    const auto frame =
        compileObject("{plane: {normal: " + vec(normal) + ", offset: " + num(offset) + "}}");
    const D3 n = unit(normal);
    for (int k = 0; k < 150; ++k) {
      const D3 o = f32(inBox(rng, 4.0));
      const double height = dot(o, n) - offset;
      if (height < 0.05) {
        // Inside the half-space: the first sample is already below epsilon.
        if (height < -1e-3) {
          const Hit h = marchRay(*frame, o, floatDirection(randomUnit(rng)));
          EXPECT_TRUE(h.hit);
          EXPECT_EQ(h.t, 0.0);
        }
        continue;
      }
      const D3 d = floatDirection(randomUnit(rng));
      const double dn = dot(d, n);
      const double cosTheta = std::abs(dn) / len(d);
      if (dn > 0.0) {
        // Moving away: the closest approach is the origin, `height` >= 0.05 above the plane.
        if (cosTheta >= 0.05) checkMiss(*frame, o, d, stats);
        continue;
      }
      const double t = -height / dn;
      if (t > 50.0) continue;  // beyond the default max_distance of 100 is a miss by design
      checkHit(*frame, o, d, t, cosTheta, stats);
    }
  }
  EXPECT_GT(stats.hits, 250);
  EXPECT_GT(stats.misses, 300);
}

// Slab method for the box |q_i| <= b_i in the box's frame. Returns the entry t (or -1 for a
// miss) and the entry axis.
struct Slab {
  bool hit;
  double tEnter;
  int axis;
};
Slab slab(D3 o, D3 d, D3 b) {
  double tn = -std::numeric_limits<double>::infinity(),
         tf = std::numeric_limits<double>::infinity();
  int axis = 0;
  for (int i = 0; i < 3; ++i) {
    const double oi = get(o, i), di = get(d, i), bi = get(b, i);
    if (std::abs(di) < 1e-300) {
      if (std::abs(oi) > bi) return {false, -1.0, 0};
      continue;
    }
    double t1 = (-bi - oi) / di, t2 = (bi - oi) / di;
    if (t1 > t2) std::swap(t1, t2);
    if (t1 > tn) tn = t1, axis = i;
    tf = std::min(tf, t2);
  }
  if (tn > tf || tf < 0.0) return {false, -1.0, 0};
  return {true, tn, axis};
}

void boxRays(bool rotated, uint32_t seed) {
  std::mt19937 rng(seed);
  HitStats stats;
  for (int s = 0; s < 12; ++s) {
    const D3 b = f32(D3{uni(rng, 0.2, 1.5), uni(rng, 0.2, 1.5), uni(rng, 0.2, 1.5)});
    const D3 c = f32(inBox(rng, 1.0));
    const D3 angles = rotated ? f32(inBox(rng, 180.0)) : D3{};
    std::string node = "{box: {size: " + vec(b) + "}, translate: " + vec(c);
    if (rotated) node += ", rotate: " + vec(angles);
    const auto frame = compileObject(node + "}");
    const M3 rot = eulerRotation(angles);
    for (int k = 0; k < 150; ++k) {
      const D3 o = f32(c + randomUnit(rng) * uni(rng, 0.3, 6.0));
      const D3 ol = rot.applyTransposed(o - c);  // in the box's frame
      if (std::abs(ol.x) < b.x + 0.05 && std::abs(ol.y) < b.y + 0.05 && std::abs(ol.z) < b.z + 0.05)
        continue;
      const D3 target = k % 3 == 0 ? c + randomUnit(rng) * 4.0 : c + rot.apply(inBox(rng, 1.2) * b);
      const D3 d = floatDirection(target - o);
      const D3 dl = rot.applyTransposed(d);
      const Slab sl = slab(ol, dl, b);
      if (!sl.hit) {
        // Missing the box grown by 1e-3 on every side means passing it by at least 1e-3.
        if (!slab(ol, dl, b + D3{1e-3, 1e-3, 1e-3}).hit) checkMiss(*frame, o, d, stats);
        continue;
      }
      checkHit(*frame, o, d, sl.tEnter, std::abs(get(dl, sl.axis)) / len(dl), stats);
    }
  }
  EXPECT_GT(stats.hits, 700);
  EXPECT_GT(stats.misses, 200);
}

TEST(SdfRayHit, BoxMatchesSlabMethod) { boxRays(false, 103); }
TEST(SdfRayHit, RotatedBoxMatchesSlabMethodInBoxFrame) { boxRays(true, 104); }

// ---------------------------------------------------------------------------------------------
// 2. Menger sponge: sign of the estimator against the definition.
//
// The level-n sponge in [-1, 1]^3: write each coordinate u = (v + 1) / 2 in base 3; a point is
// removed at level k if two or more of its three k-th digits are 1 (the middle third). Points
// within `guard` of a level-0..n cell boundary are undecided (float rounding may go either way).
// Returns +1 inside, -1 outside, 0 undecided.
int mengerMember(D3 p, int n, double guard) {
  const double c[3] = {p.x, p.y, p.z};
  for (double v : c)
    if (std::abs(v) > 1.0 + guard) return -1;
  for (double v : c)
    if (std::abs(std::abs(v) - 1.0) <= guard) return 0;
  double cells = 1.0;
  for (int k = 1; k <= n; ++k) {
    cells *= 3.0;
    int middle = 0;
    for (double v : c) {
      const double u = (v + 1.0) * 0.5 * cells;  // position in level-k cells
      const double cell = std::floor(u);
      const double cellSize = 2.0 / cells;
      if ((u - cell) * cellSize < guard || (cell + 1.0 - u) * cellSize < guard) return 0;
      if (static_cast<long>(cell) % 3 == 1) ++middle;
    }
    if (middle >= 2) return -1;
  }
  return 1;
}

TEST(MengerSponge, EstimatorSignMatchesMembership) {
  for (int n = 0; n <= 4; ++n) {
    SCOPED_TRACE("iterations " + std::to_string(n));
    const auto frame = compileObject("{menger: {iterations: " + std::to_string(n) + "}}");
    std::mt19937 rng(200 + n);
    int inside = 0, outside = 0, wrong = 0;
    for (int k = 0; k < 20000; ++k) {
      const D3 p = f32(inBox(rng, 1.2));
      const int m = mengerMember(p, n, 1e-4);
      if (m == 0) continue;
      const float d = de(*frame, p);
      (m > 0 ? inside : outside)++;
      if ((d <= 0.0f) != (m > 0) && ++wrong <= 5)
        ADD_FAILURE() << "at " << vec(p) << ": membership says " << (m > 0 ? "inside" : "outside")
                      << ", estimator " << d;
    }
    EXPECT_EQ(wrong, 0);
    // Volume fractions (20/27)^n of the cube's 1/1.728 share of the sampling box.
    EXPECT_GT(inside, 20000 * 0.5 * std::pow(20.0 / 27.0, n));
    EXPECT_GT(outside, 20000 * 0.3);
  }
}

// ---------------------------------------------------------------------------------------------
// 3 and 5. Fractal estimators against double-precision implementations of their formulas.
//
// Iterated fractal formulas amplify rounding errors chaotically near the set, so the float
// estimator can only be expected to agree with the exact (double) value within the formula's own
// sensitivity to float rounding at that point. That sensitivity is measured, not guessed, by
// Monte Carlo arithmetic (Parker, 1997): the same template formula is run a few times with a
// random relative error of float size (2^-23) injected into every operation; the largest
// deviation from the exact value, the spread, estimates how far any float evaluation may drift.
// A point is compared when the spread is below 1e-3 of the value (the formula is well
// conditioned there), with the tolerance 1e-6 |exact| + 8 spread; the others are counted as
// skipped and each test requires most points to be compared. (Over all compared points the float
// estimators stay within 1.6 spreads, 0.2 of the tolerance; 41 different seeds all pass.) A
// wrong formula, parameter or iteration order is off by far more than that.

struct Noisy {
  double v;
  Noisy(double x = 0.0) : v(x) {}  // implicit: constants are exact, only operations round
};
std::mt19937_64& noiseRng() {
  static std::mt19937_64 g(0x5eed);
  return g;
}
Noisy rounded(double x) {
  const double eta = std::ldexp(1.0, -23);
  return Noisy(x * (1.0 + eta * std::uniform_real_distribution<double>(-1.0, 1.0)(noiseRng())));
}
Noisy operator+(Noisy a, Noisy b) { return rounded(a.v + b.v); }
Noisy operator-(Noisy a, Noisy b) { return rounded(a.v - b.v); }
Noisy operator*(Noisy a, Noisy b) { return rounded(a.v * b.v); }
Noisy operator/(Noisy a, Noisy b) { return rounded(a.v / b.v); }
bool operator<(Noisy a, Noisy b) { return a.v < b.v; }
bool operator>(Noisy a, Noisy b) { return a.v > b.v; }
Noisy sqrt(Noisy a) { return rounded(std::sqrt(a.v)); }
Noisy acos(Noisy a) { return rounded(std::acos(std::clamp(a.v, -1.0, 1.0))); }
Noisy atan2(Noisy y, Noisy x) { return rounded(std::atan2(y.v, x.v)); }
Noisy pow(Noisy a, Noisy b) { return rounded(std::pow(a.v, b.v)); }
Noisy sin(Noisy a) { return rounded(std::sin(a.v)); }
Noisy cos(Noisy a) { return rounded(std::cos(a.v)); }
Noisy log(Noisy a) { return rounded(std::log(a.v)); }
Noisy abs(Noisy a) { return Noisy(std::abs(a.v)); }
double value(double x) { return x; }
double value(Noisy x) { return x.v; }

// The seed document's Mandelbulb estimator, transcribed (power, iterations and bailout as
// parameters; the seed has 8, 22 and 2.5).
template <class T>
T mandelbulbFormula(D3 p0, double power, int iterations, double bailout) {
  using std::acos, std::atan2, std::cos, std::log, std::pow, std::sin, std::sqrt;
  const T px = p0.x, py = p0.y, pz = p0.z;
  T zx = px, zy = py, zz = pz;
  T dr = 1.0;
  T r = 0.0;
  for (int i = 0; i < iterations; i++) {
    r = sqrt(zx * zx + zy * zy + zz * zz);
    if (r > bailout) break;
    T theta = acos(zz / r);
    T phi = atan2(zy, zx);
    dr = pow(r, power - 1.0) * power * dr + 1.0;
    T zr = pow(r, power);
    theta = theta * power;
    phi = phi * power;
    zx = zr * sin(theta) * cos(phi);
    zy = zr * sin(phi) * sin(theta);
    zz = zr * cos(theta);
    zx = zx + px;
    zy = zy + py;
    zz = zz + pz;
  }
  return 0.5 * log(r) * r / dr;
}

// Quaternion Julia set z <- z^2 + c with Hart, Sandin and Kauffman's estimate
// 0.5 |z| log|z| / |z'|, |z'| <- 2 |z| |z'|, iterating while |z| <= bailout. z^2 is taken as the
// general Hamilton product z * z.
template <class T>
T juliaFormula(D3 p, const double c[4], double slice, int iterations, double bailout) {
  using std::log, std::sqrt;
  T z[4] = {p.x, p.y, p.z, slice};
  auto norm = [](const T* q) {
    return sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  };
  T dz = 1.0;
  for (int n = 0; n < iterations && !(norm(z) > bailout); ++n) {
    dz = 2.0 * norm(z) * dz;
    const T a0 = z[0], a1 = z[1], a2 = z[2], a3 = z[3];
    z[0] = a0 * a0 - a1 * a1 - a2 * a2 - a3 * a3 + c[0];
    z[1] = a0 * a1 + a1 * a0 + a2 * a3 - a3 * a2 + c[1];
    z[2] = a0 * a2 - a1 * a3 + a2 * a0 + a3 * a1 + c[2];
    z[3] = a0 * a3 + a1 * a2 - a2 * a1 + a3 * a0 + c[3];
  }
  const T r = norm(z);
  return 0.5 * r * log(r) / dz;
}

// Mandelbox (Tglad): per-axis box fold (z > L: 2L - z, z < -L: -2L - z), sphere fold (inside
// min_radius: scale by fixed^2 / min^2; inside fixed_radius: by fixed^2 / r^2), then
// z <- scale z + p, dr <- dr |scale| + 1; stop once |z| > bailout. DE = |z| / |dr|.
struct MandelboxParams {
  double scale = 2.0;
  int iterations = 12;
  double minRadius = 0.5, fixedRadius = 1.0, foldingLimit = 1.0, bailout = 100.0;
};
template <class T>
T mandelboxFormula(D3 p, const MandelboxParams& m, double* maxNorm = nullptr) {
  using std::abs, std::sqrt;
  T z[3] = {p.x, p.y, p.z};
  const double pc[3] = {p.x, p.y, p.z};
  T dr = 1.0;
  const double L = m.foldingLimit, min2 = m.minRadius * m.minRadius;
  const double fix2 = m.fixedRadius * m.fixedRadius;
  for (int i = 0; i < m.iterations; ++i) {
    for (T& v : z) {
      if (v > L)
        v = 2.0 * L - v;
      else if (v < -L)
        v = -2.0 * L - v;
    }
    const T r2 = z[0] * z[0] + z[1] * z[1] + z[2] * z[2];
    T f = 1.0;
    if (r2 < min2)
      f = fix2 / min2;
    else if (r2 < fix2)
      f = fix2 / r2;
    for (int k = 0; k < 3; ++k) z[k] = z[k] * f * m.scale + pc[k];
    dr = dr * f * std::abs(m.scale) + 1.0;
    const T r2n = z[0] * z[0] + z[1] * z[1] + z[2] * z[2];
    if (maxNorm) *maxNorm = std::max(*maxNorm, std::sqrt(value(r2n)));
    if (r2n > m.bailout * m.bailout) break;
  }
  return sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]) / abs(dr);
}

struct FractalStats {
  int compared = 0, skipped = 0, failures = 0;
  double worst = 0.0;  // largest |error| / tolerance among compared points
};

// `formula(T{}, p)` evaluates the reference at p in number type T. Each frame is compared.
template <class Formula>
FractalStats compareWithReference(const std::vector<const rm::CompiledScene*>& frames,
                                  const std::vector<D3>& points, Formula formula) {
  FractalStats st;
  for (const D3& p : points) {
    const double exact = formula(0.0, p);
    double spread = 0.0;
    for (int run = 0; run < 6; ++run) {
      const double v = value(formula(Noisy(), p));
      spread = std::isfinite(v) ? std::max(spread, std::abs(v - exact))
                                : std::numeric_limits<double>::infinity();
    }
    if (!std::isfinite(exact) || !(spread <= 1e-3 * std::abs(exact))) {
      ++st.skipped;
      continue;
    }
    ++st.compared;
    const double tol = 1e-6 * std::abs(exact) + 8.0 * spread;
    for (size_t f = 0; f < frames.size(); ++f) {
      const double got = de(*frames[f], p);
      st.worst = std::max(st.worst, std::abs(got - exact) / tol);
      if (!(std::abs(got - exact) <= tol) && ++st.failures <= 5)
        ADD_FAILURE() << "at " << vec(p) << ": estimator " << got << " (frame " << f
                      << "), reference " << exact << " (tolerance " << tol
                      << ", float-rounding spread " << spread << ")";
    }
  }
  return st;
}
template <class Formula>
FractalStats compareWithReference(const rm::CompiledScene& frame, const std::vector<D3>& points,
                                  Formula formula) {
  return compareWithReference(std::vector<const rm::CompiledScene*>{&frame}, points, formula);
}

std::vector<D3> shellPoints(std::mt19937& rng, int count, double rMin, double rMax) {
  std::vector<D3> pts;
  for (int i = 0; i < count; ++i) pts.push_back(f32(randomUnit(rng) * uni(rng, rMin, rMax)));
  return pts;
}

TEST(MandelbulbEstimator, SeedFormulaPower8MatchesDoubleReference) {
  // Both forms of the power map: polynomial (the default) and trig.
  const std::string node = "{mandelbulb: {power: 8, iterations: 22, bailout: 2.5}}";
  const auto frame = compileObject(node, kNoBounds);
  const auto trig = compileObject(node, kTrigNoBounds);
  // The defaults are the seed's parameters too.
  const auto defaults = compileObject("{mandelbulb: {}}", kNoBounds);
  std::mt19937 rng(300);
  const std::vector<D3> pts = shellPoints(rng, 3000, 1.2, 3.0);
  const FractalStats st = compareWithReference({frame.get(), trig.get()}, pts, [](auto tag, D3 p) {
    return mandelbulbFormula<decltype(tag)>(p, 8.0, 22, 2.5);
  });
  EXPECT_EQ(st.failures, 0) << "worst error / tolerance " << st.worst;
  EXPECT_GT(st.compared, 2700) << st.skipped << " skipped";
  for (const D3& p : pts) ASSERT_EQ(de(*frame, p), de(*defaults, p));
}

TEST(MandelbulbEstimator, NearTheSetWithinRoundingSensitivity) {
  // Points just around the set's boundary (|p| from 0.6), where the orbit stays long and the
  // float-rounding spread, hence the tolerance, grows as the distance shrinks.
  const std::string node = "{mandelbulb: {power: 8, iterations: 22, bailout: 2.5}}";
  const auto frame = compileObject(node, kNoBounds);
  const auto trig = compileObject(node, kTrigNoBounds);
  std::mt19937 rng(301);
  std::vector<D3> pts;
  const auto ref = [](auto tag, D3 p) { return mandelbulbFormula<decltype(tag)>(p, 8.0, 22, 2.5); };
  while (pts.size() < 1500) {
    const D3 p = f32(randomUnit(rng) * uni(rng, 0.6, 1.3));
    const double d = ref(0.0, p);
    if (d > 0.0 && d < 0.05) pts.push_back(p);
  }
  const FractalStats st = compareWithReference({frame.get(), trig.get()}, pts, ref);
  EXPECT_EQ(st.failures, 0) << "worst error / tolerance " << st.worst;
  EXPECT_GT(st.compared, 1000) << st.skipped << " skipped";
}

TEST(MandelbulbEstimator, OtherPowersIterationsAndBailoutsMatchDoubleReference) {
  struct Case {
    double power;
    int iterations;
    double bailout;
  };
  std::vector<Case> cases;
  for (int power = 2; power <= 12; ++power) cases.push_back({double(power), 22, 2.5});
  cases.push_back({8.0, 1, 2.5});
  cases.push_back({8.0, 4, 2.5});
  cases.push_back({8.0, 60, 2.5});
  cases.push_back({3.5, 15, 2.5});  // a non-integer power
  cases.push_back({8.0, 22, 4.0});
  cases.push_back({5.0, 10, 1.5});
  std::mt19937 rng(302);
  for (const Case& c : cases) {
    SCOPED_TRACE("power " + num(c.power) + ", iterations " + std::to_string(c.iterations) +
                 ", bailout " + num(c.bailout));
    const std::string node = "{mandelbulb: {power: " + num(c.power) +
                             ", iterations: " + std::to_string(c.iterations) +
                             ", bailout: " + num(c.bailout) + "}}";
    const auto frame = compileObject(node, kNoBounds);
    const auto trig = compileObject(node, kTrigNoBounds);
    const std::vector<D3> pts = shellPoints(rng, 400, 1.2, 3.0);
    const FractalStats st =
        compareWithReference({frame.get(), trig.get()}, pts, [&](auto tag, D3 p) {
          return mandelbulbFormula<decltype(tag)>(p, c.power, c.iterations, c.bailout);
        });
    EXPECT_EQ(st.failures, 0) << "worst error / tolerance " << st.worst;
    EXPECT_GT(st.compared, 300) << st.skipped << " skipped";
  }
}

TEST(MandelbulbEstimator, PositiveOutsideTheBailoutSphere) {
  // |p| > bailout: no iteration runs, DE = 0.5 log|p| |p| exactly (with the bounding sphere on,
  // |p| - R there instead: see FractalBounds below).
  const auto frame = compileObject("{mandelbulb: {}}", kNoBounds);
  std::mt19937 rng(303);
  for (const D3& p : shellPoints(rng, 500, 2.6, 20.0)) {
    const double r = len(p);
    EXPECT_NEAR(de(*frame, p), 0.5 * std::log(r) * r, 1e-6 * r * std::log(r));
  }
}

const double kJuliaC[4] = {-0.291, -0.399, 0.339, 0.437};  // the shape's default constant

std::string juliaNode(const double c[4], int iterations, double bailout, double slice) {
  return "{julia: {c: [" + num(c[0]) + ", " + num(c[1]) + ", " + num(c[2]) + ", " + num(c[3]) +
         "], iterations: " + std::to_string(iterations) + ", bailout: " + num(bailout) +
         ", slice: " + num(slice) + "}}";
}

TEST(SdfJulia, MatchesDoubleReference) {
  std::mt19937 rng(400);
  const double c2[4] = {f32(-0.2), f32(0.6), f32(0.2), f32(-0.1)};
  const double cDefault[4] = {f32(kJuliaC[0]), f32(kJuliaC[1]), f32(kJuliaC[2]), f32(kJuliaC[3])};
  struct Case {
    const double* c;
    int iterations;
    double bailout, slice;
  };
  const Case cases[] = {
      {cDefault, 12, 4.0, 0.0}, {cDefault, 30, 4.0, 0.0}, {c2, 12, 2.0, f32(0.15)}};
  for (const Case& k : cases) {
    const std::string node = juliaNode(k.c, k.iterations, k.bailout, k.slice);
    SCOPED_TRACE(node);
    const auto frame = compileObject(node, kNoBounds);
    const std::vector<D3> pts = shellPoints(rng, 1500, 0.5, 2.5);
    const FractalStats st = compareWithReference(*frame, pts, [&](auto tag, D3 p) {
      return juliaFormula<decltype(tag)>(p, k.c, k.slice, k.iterations, k.bailout);
    });
    EXPECT_EQ(st.failures, 0) << "worst error / tolerance " << st.worst;
    EXPECT_GT(st.compared, 1000) << st.skipped << " skipped";
  }
  // The defaults are the documented ones.
  const auto frame = compileObject(juliaNode(cDefault, 12, 4.0, 0.0), kNoBounds);
  const auto defaults = compileObject("{julia: {}}", kNoBounds);
  for (const D3& p : shellPoints(rng, 200, 0.0, 3.0)) ASSERT_EQ(de(*frame, p), de(*defaults, p));
}

TEST(SdfJulia, PositiveWhereTheOrbitEscapesAtOnceNegativeWhereItStaysInTheUnitBall) {
  // Guaranteed by the estimate's form 0.5 |z_n| log|z_n| / |z'_n|: if the orbit leaves the
  // bailout sphere (>= 1) within one iteration, |z_n| > 1 and DE > 0; if it never leaves the unit
  // ball, log|z_n| < 0 and DE < 0. Which case a point is in is decided by iterating z^2 + c here,
  // in double, with margins far above float rounding.
  const double c[4] = {f32(-0.2), f32(0.1), f32(0.1), 0.0};  // attracting fixed point near -0.16
  const auto frame = compileObject(juliaNode(c, 12, 4.0, 0.0));
  std::mt19937 rng(401);
  int positive = 0, negative = 0;
  for (int i = 0; i < 4000; ++i) {
    const D3 p = f32(inBox(rng, 3.0));
    double z[4] = {p.x, p.y, p.z, 0.0};
    double maxNorm = 0.0, escapeAt = -1.0;
    for (int n = 0; n <= 12; ++n) {
      const double r = std::sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2] + z[3] * z[3]);
      maxNorm = std::max(maxNorm, r);
      if (r > 4.0) {
        escapeAt = n;
        break;
      }
      const double a0 = z[0], a1 = z[1], a2 = z[2], a3 = z[3];
      z[0] = a0 * a0 - a1 * a1 - a2 * a2 - a3 * a3 + c[0];
      z[1] = 2.0 * a0 * a1 + c[1];
      z[2] = 2.0 * a0 * a2 + c[2];
      z[3] = 2.0 * a0 * a3 + c[3];
    }
    const float d = de(*frame, p);
    if (escapeAt >= 0.0 && escapeAt <= 1.0) {
      ++positive;
      EXPECT_GT(d, 0.0f) << "at " << vec(p) << ", escaping after " << escapeAt << " iterations";
    } else if (escapeAt < 0.0 && maxNorm < 0.9) {
      ++negative;
      EXPECT_LT(d, 0.0f) << "at " << vec(p) << ", orbit within |z| < 0.9";
    }
  }
  EXPECT_GT(positive, 1000);
  EXPECT_GT(negative, 20);
}

std::string mandelboxNode(const MandelboxParams& m) {
  return "{mandelbox: {scale: " + num(m.scale) + ", iterations: " + std::to_string(m.iterations) +
         ", min_radius: " + num(m.minRadius) + ", fixed_radius: " + num(m.fixedRadius) +
         ", folding_limit: " + num(m.foldingLimit) + ", bailout: " + num(m.bailout) + "}}";
}

TEST(SdfMandelbox, MatchesDoubleReference) {
  MandelboxParams classic;  // scale 2, the defaults
  MandelboxParams negative;
  negative.scale = -1.5;
  negative.iterations = 15;
  MandelboxParams other;
  other.scale = f32(2.5);
  other.minRadius = f32(0.3);
  other.fixedRadius = f32(1.2);
  other.foldingLimit = f32(0.8);
  other.bailout = 50.0;
  other.iterations = 8;
  std::mt19937 rng(500);
  for (const MandelboxParams& m : {classic, negative, other}) {
    const std::string node = mandelboxNode(m);
    SCOPED_TRACE(node);
    const auto frame = compileObject(node, kNoBounds);
    std::vector<D3> pts;
    for (int i = 0; i < 1500; ++i) pts.push_back(f32(inBox(rng, m.scale > 0 ? 7.0 : 3.0)));
    const FractalStats st = compareWithReference(
        *frame, pts, [&](auto tag, D3 p) { return mandelboxFormula<decltype(tag)>(p, m); });
    EXPECT_EQ(st.failures, 0) << "worst error / tolerance " << st.worst;
    EXPECT_GT(st.compared, 900) << st.skipped << " skipped";
  }
  const auto frame = compileObject(mandelboxNode(classic), kNoBounds);
  const auto defaults = compileObject("{mandelbox: {}}", kNoBounds);
  for (const D3& p : shellPoints(rng, 200, 0.0, 6.0)) ASSERT_EQ(de(*frame, p), de(*defaults, p));
}

TEST(SdfMandelbox, NonNegativeAndSmallOnBoundedOrbits) {
  // DE = |z| / |dr| is never negative. Every fold factor is >= 1 (fixed_radius >= min_radius),
  // so dr_n >= |scale|^n; an orbit that never leaves the bailout sphere therefore has
  // DE <= bailout / |scale|^n. Bounded orbits are found by iterating in double (staying within
  // half the bailout radius); only points whose float-rounding spread is small (see above) are
  // used, so that the float orbit is the same one.
  const MandelboxParams m;
  const auto frame = compileObject(mandelboxNode(m));
  std::mt19937 rng(501);
  int bounded = 0;
  const double bound = m.bailout / std::pow(std::abs(m.scale), m.iterations);
  for (int i = 0; i < 6000; ++i) {
    const D3 p = f32(inBox(rng, 6.5));
    const float d = de(*frame, p);
    ASSERT_GE(d, 0.0f) << "at " << vec(p);
    double maxNorm = 0.0;
    const double exact = mandelboxFormula<double>(p, m, &maxNorm);
    if (maxNorm > 0.5 * m.bailout) continue;
    double spread = 0.0;
    for (int run = 0; run < 6; ++run)
      spread = std::max(spread, std::abs(mandelboxFormula<Noisy>(p, m).v - exact));
    if (!(spread <= 1e-3 * exact)) continue;
    ++bounded;
    EXPECT_LE(d, bound * (1.0 + 1e-5)) << "at " << vec(p) << ", a bounded orbit";
  }
  EXPECT_GT(bounded, 50);
}

// ---------------------------------------------------------------------------------------------
// 4. No overshoot: the estimator is a lower bound of the distance to the shape.
//
// Each test shape is built twice: as a scene node, and as an independent reference made of a
// point-membership test written here from the shape's definition (plus, where known, its exact
// signed distance). For random points p outside the reference shape, with estimate d = DE(p),
// nothing within d of p may be inside: checked along segments p + s u, s in [0, d - tol]
// (65 samples including the end), for a random direction u, towards a random inside point,
// towards the nearest of a pool of inside points, and down the estimator's own gradient, plus 64
// random points of the ball of radius d - tol. tol = 2e-5 allows for float rounding of points and
// distances (|p| < 10). Inside points must have DE <= tol, outside points DE >= -tol. Where the
// estimator should be the exact distance (primitives, rigid motions, uniform scale, union,
// symmetric repetition) it must also match the reference distance outside the shape, so an
// estimator that is merely small does not pass.

struct Ref {
  std::string kind;  // the node's kind entry, e.g. "sphere: {radius: 1}"
  std::string mods;  // its modifier entries, e.g. ", translate: [1, 2, 3]"
  int minRank = 5;   // the first modifier the node applies (see withModifier)
  std::function<bool(D3)> inside;
  std::function<double(D3)> dist;  // exact signed distance (outside at least), where known
  D3 half{1, 1, 1};                // the interesting region lies within |p_i| <= half_i
  std::string yaml() const { return "{" + kind + mods + "}"; }
};

constexpr double kTol = 2e-5;

// --- Primitives, from their definitions.

Ref sphereRef(double r) {
  r = f32(r);
  Ref s;
  s.kind = "sphere: {radius: " + num(r) + "}";
  s.inside = [r](D3 p) { return dot(p, p) <= r * r; };
  s.dist = [r](D3 p) { return len(p) - r; };
  s.half = {r, r, r};
  return s;
}

Ref planeRef(D3 normal, double offset) {
  normal = f32(normal);
  offset = f32(offset);
  const D3 n = unit(normal);
  Ref s;
  s.kind = "plane: {normal: " + vec(normal) + ", offset: " + num(offset) + "}";
  s.inside = [n, offset](D3 p) { return dot(p, n) <= offset; };
  s.dist = [n, offset](D3 p) { return dot(p, n) - offset; };
  s.half = {2.5, 2.5, 2.5};
  return s;
}

// Box with half extents b whose edges are rounded by r: the inner box b - r grown by a ball r.
Ref boxRef(D3 b, double r) {
  b = f32(b);
  r = f32(r);
  const D3 inner = b - D3{r, r, r};
  Ref s;
  s.kind = "box: {size: " + vec(b) + ", rounding: " + num(r) + "}";
  const auto outside = [inner](D3 p) {  // offset from the inner box's nearest point
    return p - D3{std::clamp(p.x, -inner.x, inner.x), std::clamp(p.y, -inner.y, inner.y),
                  std::clamp(p.z, -inner.z, inner.z)};
  };
  s.inside = [outside, r](D3 p) { return len(outside(p)) <= r; };
  s.dist = [outside, inner, r](D3 p) {
    const D3 q = outside(p);
    if (dot(q, q) > 0.0) return len(q) - r;
    return -std::min({inner.x - std::abs(p.x), inner.y - std::abs(p.y), inner.z - std::abs(p.z)}) -
           r;
  };
  s.half = b;
  return s;
}

// Points within `minor` of the circle of radius `major` in the xy plane.
Ref torusRef(double major, double minor) {
  major = f32(major);
  minor = f32(minor);
  Ref s;
  s.kind = "torus: {major_radius: " + num(major) + ", minor_radius: " + num(minor) + "}";
  const auto circleDist = [major](D3 p) {
    const double rho = std::hypot(p.x, p.y);
    return std::hypot(rho - major, p.z);
  };
  s.inside = [circleDist, minor](D3 p) { return circleDist(p) <= minor; };
  s.dist = [circleDist, minor](D3 p) { return circleDist(p) - minor; };
  s.half = {major + minor, major + minor, minor};
  return s;
}

Ref cylinderRef(double radius, double halfHeight) {
  radius = f32(radius);
  halfHeight = f32(halfHeight);
  Ref s;
  s.kind = "cylinder: {radius: " + num(radius) + ", half_height: " + num(halfHeight) + "}";
  s.inside = [radius, halfHeight](D3 p) {
    return p.x * p.x + p.y * p.y <= radius * radius && std::abs(p.z) <= halfHeight;
  };
  s.dist = [radius, halfHeight](D3 p) {  // distance to the rectangle [0, R] x [-h, h] in (rho, z)
    const double rho = std::hypot(p.x, p.y);
    const double dr = rho - radius, dz = std::abs(p.z) - halfHeight;
    if (dr > 0.0 || dz > 0.0) return std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
    return std::max(dr, dz);
  };
  s.half = {radius, radius, halfHeight};
  return s;
}

Ref capsuleRef(D3 a, D3 b, double r) {
  a = f32(a);
  b = f32(b);
  r = f32(r);
  Ref s;
  s.kind = "capsule: {a: " + vec(a) + ", b: " + vec(b) + ", radius: " + num(r) + "}";
  const auto segDist = [a, b](D3 p) {
    const D3 ab = b - a;
    const double t = std::clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0);
    return len(p - (a + ab * t));
  };
  s.inside = [segDist, r](D3 p) { return segDist(p) <= r; };
  s.dist = [segDist, r](D3 p) { return segDist(p) - r; };
  s.half = {std::max(std::abs(a.x), std::abs(b.x)) + r, std::max(std::abs(a.y), std::abs(b.y)) + r,
            std::max(std::abs(a.z), std::abs(b.z)) + r};
  return s;
}

// --- Modifiers. A node applies its own modifiers to the point in the order translate (rank 0),
// rotate, scale, mirror, repeat (rank 4). A modifier wrapping a node is written into that node
// when it comes before all of the node's own; otherwise the node is wrapped in a one-child union.

Ref withModifier(const Ref& c, int rank, const std::string& entry) {
  Ref r = c;
  if (c.minRank <= rank) {
    r.kind = "union: [" + c.yaml() + "]";
    r.mods.clear();
  }
  r.mods = ", " + entry + r.mods;
  r.minRank = rank;
  return r;
}

Ref translated(const Ref& c, D3 t) {
  t = f32(t);
  Ref r = withModifier(c, 0, "translate: " + vec(t));
  r.inside = [f = c.inside, t](D3 p) { return f(p - t); };
  if (c.dist) r.dist = [f = c.dist, t](D3 p) { return f(p - t); };
  r.half = c.half + D3{std::abs(t.x), std::abs(t.y), std::abs(t.z)};
  return r;
}

Ref rotated(const Ref& c, D3 degrees) {
  degrees = f32(degrees);
  const M3 m = eulerRotation(degrees);
  Ref r = withModifier(c, 1, "rotate: " + vec(degrees));
  r.inside = [f = c.inside, m](D3 p) { return f(m.applyTransposed(p)); };
  if (c.dist) r.dist = [f = c.dist, m](D3 p) { return f(m.applyTransposed(p)); };
  M3 a = m;  // |M| bounds the rotated box
  for (double& v : a.m) v = std::abs(v);
  r.half = a.apply(c.half);
  return r;
}

Ref scaled(const Ref& c, double s) {
  s = f32(s);
  Ref r = withModifier(c, 2, "scale: " + num(s));
  r.inside = [f = c.inside, s](D3 p) { return f(p * (1.0 / s)); };
  if (c.dist) r.dist = [f = c.dist, s](D3 p) { return f(p * (1.0 / s)) * s; };
  r.half = c.half * s;
  return r;
}

// The shape's part on the positive side of each flagged coordinate plane, reflected across it.
Ref mirrored(const Ref& c, bool mx, bool my, bool mz) {
  std::string axes;
  for (auto [flag, name] : {std::pair{mx, "x"}, std::pair{my, "y"}, std::pair{mz, "z"}})
    if (flag) axes += std::string(axes.empty() ? "" : ", ") + name;
  Ref r = withModifier(c, 3, "mirror: [" + axes + "]");
  r.inside = [f = c.inside, mx, my, mz](D3 p) {
    return f({mx ? std::abs(p.x) : p.x, my ? std::abs(p.y) : p.y, mz ? std::abs(p.z) : p.z});
  };
  r.dist = nullptr;  // a lower bound only: the part of the shape across the plane is cut away
  return r;
}

// Copies of the shape at k * period (period 0: that axis is not repeated), |k_i| <= limit_i, or
// unbounded when limit is negative. Domain repetition evaluates only the copy of the point's own
// cell, which is a lower bound of the distance to the union of copies (indeed the exact distance)
// only when the shape lies inside its cell and is symmetric under reflection in each repeated
// axis (then reflecting across a cell face maps any other copy onto a nearer one): the tests use
// such shapes, and the builder checks that the shape fits.
Ref repeated(const Ref& c, D3 period, std::array<int, 3> limit = {-1, -1, -1}) {
  period = f32(period);
  for (int i = 0; i < 3; ++i)
    if (get(period, i) > 0.0) {
      EXPECT_LE(get(c.half, i), 0.5 * get(period, i)) << "shape exceeds its cell";
    }
  std::string entry = "repeat: {period: " + vec(period);
  if (limit[0] >= 0)
    entry += ", limit: [" + std::to_string(limit[0]) + ", " + std::to_string(limit[1]) + ", " +
             std::to_string(limit[2]) + "]";
  Ref r = withModifier(c, 4, entry + "}");
  // Calls f(copy offset) for every copy that may matter at p: all of them when bounded, else
  // the point's cell and its neighbours.
  const auto forCopies = [period, limit](D3 p, const std::function<bool(D3)>& f) {
    int lo[3], hi[3];
    for (int i = 0; i < 3; ++i) {
      const double c = get(period, i);
      if (c <= 0.0) {
        lo[i] = hi[i] = 0;
      } else if (limit[i] >= 0) {
        lo[i] = -limit[i], hi[i] = limit[i];
      } else {
        const int k = static_cast<int>(std::floor(get(p, i) / c));
        lo[i] = k - 1, hi[i] = k + 2;
      }
    }
    for (int i = lo[0]; i <= hi[0]; ++i)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int k = lo[2]; k <= hi[2]; ++k)
          if (f(D3{i * period.x, j * period.y, k * period.z})) return;
  };
  r.inside = [f = c.inside, forCopies](D3 p) {
    bool in = false;
    forCopies(p, [&](D3 o) { return in = f(p - o); });
    return in;
  };
  if (c.dist)
    r.dist = [f = c.dist, forCopies](D3 p) {
      double d = std::numeric_limits<double>::infinity();
      forCopies(p, [&](D3 o) {
        d = std::min(d, f(p - o));
        return false;
      });
      return d;
    };
  for (int i = 0; i < 3; ++i) {
    const double c0 = get(period, i);
    if (c0 > 0.0) {
      const double h = get(c.half, i) + c0 * (limit[i] >= 0 ? limit[i] + 0.5 : 1.5);
      r.half = i == 0   ? D3{h, r.half.y, r.half.z}
               : i == 1 ? D3{r.half.x, h, r.half.z}
                        : D3{r.half.x, r.half.y, h};
    }
  }
  return r;
}

// --- Combinations, folded left to right like the scene's n-ary lists.

enum class Comb { Union, Intersection, Subtraction };

std::string listYaml(const std::vector<Ref>& parts) {
  std::string s = "[";
  for (size_t i = 0; i < parts.size(); ++i) s += (i ? ", " : "") + parts[i].yaml();
  return s + "]";
}

D3 maxHalf(const std::vector<Ref>& parts) {
  D3 h{};
  for (const Ref& p : parts)
    h = {std::max(h.x, p.half.x), std::max(h.y, p.half.y), std::max(h.z, p.half.z)};
  return h;
}

Ref combined(Comb op, const std::vector<Ref>& parts) {
  Ref r;
  static const char* const kNames[] = {"union", "intersection", "subtraction"};
  r.kind = std::string(kNames[static_cast<int>(op)]) + ": " + listYaml(parts);
  std::vector<std::function<bool(D3)>> in;
  std::vector<std::function<double(D3)>> ds;
  for (const Ref& p : parts) {
    in.push_back(p.inside);
    if (p.dist) ds.push_back(p.dist);
  }
  r.inside = [in, op](D3 p) {
    bool v = in[0](p);
    for (size_t i = 1; i < in.size(); ++i) {
      const bool b = in[i](p);
      v = op == Comb::Union ? (v || b) : op == Comb::Intersection ? (v && b) : (v && !b);
    }
    return v;
  };
  // The distance to a union (outside it) is the least distance to its parts; max() of distances,
  // for intersection and subtraction, is only a lower bound.
  if (op == Comb::Union && ds.size() == parts.size())
    r.dist = [ds](D3 p) {
      double d = ds[0](p);
      for (const auto& f : ds) d = std::min(d, f(p));
      return d;
    };
  r.half = maxHalf(parts);
  return r;
}

// Smooth blends, defined as the zero sublevel set of the polynomial smooth minimum of the parts'
// exact signed distances. Written here in its mix form (Quilez, "Smooth minimum"):
//   h = clamp(1/2 + (b - a) / (2k), 0, 1),  smin(a, b) = mix(b, a, h) - k h (1 - h),
// smooth max(a, b) = -smin(-a, -b). smin of 1-Lipschitz functions is 1-Lipschitz (its partial
// derivatives are h and 1 - h), and a 1-Lipschitz f is a lower bound of the distance to
// {f <= 0}: so the estimator must not overshoot this set, which the checks verify by searching
// for inside points closer than DE (segments and ball samples, above).
double sminRef(double a, double b, double k) {
  const double h = std::clamp(0.5 + 0.5 * (b - a) / k, 0.0, 1.0);
  return b + (a - b) * h - k * h * (1.0 - h);
}

Ref smoothCombined(Comb op, const std::vector<Ref>& parts, double k) {
  k = f32(k);
  Ref r = combined(op, parts);
  r.kind += ", blend: " + num(k);
  std::vector<std::function<double(D3)>> ds;
  for (const Ref& p : parts) {
    EXPECT_TRUE(static_cast<bool>(p.dist)) << "a smooth blend's parts need a reference distance";
    ds.push_back(p.dist);
  }
  const auto field = [ds, op, k](D3 p) {
    double v = ds[0](p);
    for (size_t i = 1; i < ds.size(); ++i) {
      const double b = ds[i](p);
      v = op == Comb::Union          ? sminRef(v, b, k)
          : op == Comb::Intersection ? -sminRef(-v, -b, k)
                                     : -sminRef(-v, b, k);  // smooth max(v, -b)
    }
    return v;
  };
  r.inside = [field](D3 p) { return field(p) <= 0.0; };
  r.dist = nullptr;  // the blend field is a lower bound, not the distance
  r.half = r.half + D3{k, k, k};
  return r;
}

// --- The check itself.

D3 gradient(const rm::CompiledScene& f, D3 p) {
  const double h = 1e-3;
  return D3{de(f, p + D3{h, 0, 0}) - de(f, p - D3{h, 0, 0}),
            de(f, p + D3{0, h, 0}) - de(f, p - D3{0, h, 0}),
            de(f, p + D3{0, 0, h}) - de(f, p - D3{0, 0, h})} *
         (0.5 / h);
}

void checkNoOvershoot(const Ref& ref, uint32_t seed, int outsidePoints = 150) {
  SCOPED_TRACE(ref.yaml());
  const auto frame = compileObject(ref.yaml());
  std::mt19937 rng(seed);
  const D3 e = ref.half + D3{0.75, 0.75, 0.75};
  const auto sample = [&] {
    return f32(D3{uni(rng, -e.x, e.x), uni(rng, -e.y, e.y), uni(rng, -e.z, e.z)});
  };
  std::vector<D3> pool;
  for (int i = 0; i < 300000 && pool.size() < 300; ++i) {
    const D3 q = sample();
    if (ref.inside(q)) pool.push_back(q);
  }
  ASSERT_GE(pool.size(), 30u) << "the reference shape is (nearly) empty";
  int outside = 0, overshoots = 0, inexact = 0;
  for (int attempt = 0; attempt < 100000 && outside < outsidePoints; ++attempt) {
    const D3 p = sample();
    const double d = de(*frame, p);
    if (ref.inside(p)) {
      EXPECT_LE(d, kTol) << "inside point " << vec(p);
      continue;
    }
    ++outside;
    ASSERT_GE(d, -kTol) << "outside point " << vec(p);
    if (ref.dist) {
      const double exact = ref.dist(p);
      if (!(std::abs(d - exact) <= kTol + 2e-6 * exact) && ++inexact <= 3)
        ADD_FAILURE() << "DE(" << vec(p) << ") = " << d << ", but the distance is " << exact;
    }
    const double reach = d - kTol;
    if (reach <= 0.0) continue;
    std::vector<D3> dirs = {randomUnit(rng), unit(pool[rng() % pool.size()] - p)};
    const D3* nearest = &pool[0];
    for (const D3& q : pool)
      if (len(q - p) < len(*nearest - p)) nearest = &q;
    dirs.push_back(unit(*nearest - p));
    const D3 g = gradient(*frame, p);
    if (len(g) > 1e-6) dirs.push_back(unit(g) * -1.0);
    std::vector<D3> probes;
    for (const D3& u : dirs)
      for (int i = 0; i <= 64; ++i) probes.push_back(p + u * (reach * i / 64.0));
    for (int i = 0; i < 64; ++i) probes.push_back(p + inBall(rng, reach));
    for (const D3& q : probes) {
      if (!ref.inside(q)) continue;
      if (++overshoots <= 3)
        ADD_FAILURE() << "overshoot: DE(" << vec(p) << ") = " << d << " but " << vec(q)
                      << " at distance " << len(q - p) << " is inside";
      break;
    }
  }
  EXPECT_EQ(overshoots, 0);
  EXPECT_EQ(inexact, 0);
  EXPECT_EQ(outside, outsidePoints);
}

TEST(MengerSponge, EstimatorNeverOvershoots) {
  // The folding estimator is also a lower bound of the distance to the level-n sponge, checked
  // as for the primitives below with the membership test above (points within 1e-6 of a cell
  // boundary count as outside).
  for (int n = 1; n <= 4; ++n) {
    SCOPED_TRACE("iterations " + std::to_string(n));
    Ref r;
    r.kind = "menger: {iterations: " + std::to_string(n) + "}";
    r.inside = [n](D3 p) { return mengerMember(p, n, 1e-6) > 0; };
    r.half = {1, 1, 1};
    checkNoOvershoot(r, 680 + n, 1000);
  }
}

Ref randomPrimitive(std::mt19937& rng, int type) {
  switch (type) {
    case 0:
      return sphereRef(uni(rng, 0.3, 1.2));
    case 1:
      return planeRef(randomUnit(rng) * uni(rng, 0.5, 2.0), uni(rng, -1.0, 1.0));
    case 2: {
      const D3 b{uni(rng, 0.2, 1.2), uni(rng, 0.2, 1.2), uni(rng, 0.2, 1.2)};
      return boxRef(b, rng() % 2 ? 0.0 : uni(rng, 0.0, std::min({b.x, b.y, b.z})));
    }
    case 3: {
      const double major = uni(rng, 0.5, 1.2);
      return torusRef(major, uni(rng, 0.1, std::min(0.5, major)));
    }
    case 4:
      return cylinderRef(uni(rng, 0.2, 1.0), uni(rng, 0.2, 1.2));
    default:
      return capsuleRef(inBox(rng, 1.0), inBox(rng, 1.0), uni(rng, 0.1, 0.6));
  }
}

const char* const kPrimitiveNames[] = {"sphere", "plane", "box", "torus", "cylinder", "capsule"};

TEST(SdfOvershoot, Primitives) {
  std::mt19937 rng(600);
  for (int type = 0; type < 6; ++type) {
    SCOPED_TRACE(kPrimitiveNames[type]);
    for (int i = 0; i < 4; ++i) checkNoOvershoot(randomPrimitive(rng, type), rng());
  }
  // The box's extreme roundings: none, and a sphere-like box rounded by its smallest half extent.
  checkNoOvershoot(boxRef({0.5, 0.8, 1.1}, 0.0), 601);
  checkNoOvershoot(boxRef({0.5, 0.8, 1.1}, 0.5), 602);
  checkNoOvershoot(boxRef({0.7, 0.7, 0.7}, 0.7), 603);
}

TEST(SdfOvershoot, TranslatedRotatedScaledPrimitives) {
  std::mt19937 rng(610);
  for (int type = 0; type < 6; ++type) {
    SCOPED_TRACE(kPrimitiveNames[type]);
    const Ref base = randomPrimitive(rng, type);
    checkNoOvershoot(translated(base, inBox(rng, 1.5)), rng());
    checkNoOvershoot(rotated(base, inBox(rng, 180.0)), rng());
    checkNoOvershoot(scaled(base, 0.35), rng());
    checkNoOvershoot(scaled(base, 2.5), rng());
    // All three in one node (the point is translated, then rotated, then scaled) and the same
    // as nested nodes in the other order.
    checkNoOvershoot(translated(rotated(scaled(base, 0.7), inBox(rng, 180.0)), inBox(rng, 1.0)),
                     rng());
    checkNoOvershoot(scaled(rotated(translated(base, inBox(rng, 1.0)), inBox(rng, 180.0)), 1.6),
                     rng());
  }
}

Ref placed(std::mt19937& rng, const Ref& r, double spread) {
  return translated(rotated(r, inBox(rng, 180.0)), inBox(rng, spread));
}
// Placed with its centre on the positive side of every coordinate plane (so mirroring keeps it).
Ref placedPositive(std::mt19937& rng, const Ref& r, double spread) {
  return translated(rotated(r, inBox(rng, 180.0)),
                    {uni(rng, 0.1, spread), uni(rng, 0.1, spread), uni(rng, 0.1, spread)});
}

TEST(SdfOvershoot, UnionIntersectionSubtraction) {
  std::mt19937 rng(620);
  for (int i = 0; i < 4; ++i) {
    std::vector<Ref> parts;
    for (int k = 0; k < 3; ++k)
      parts.push_back(placed(rng, randomPrimitive(rng, (i + 2 * k) % 6), 1.0));
    checkNoOvershoot(combined(Comb::Union, parts), rng());
  }
  const Ref ball = sphereRef(1.0);
  const Ref cube = boxRef({0.8, 0.8, 0.8}, 0.0);
  checkNoOvershoot(combined(Comb::Intersection, {ball, cube}), 621);
  checkNoOvershoot(combined(Comb::Intersection, {rotated(torusRef(1.0, 0.4), {20, -10, 0}),
                                                 translated(cylinderRef(0.7, 0.5), {0.8, 0, 0}),
                                                 rotated(boxRef({1, 0.5, 0.9}, 0.1), {0, 15, 30})}),
                   622);
  checkNoOvershoot(combined(Comb::Subtraction, {cube, ball}), 623);
  checkNoOvershoot(combined(Comb::Subtraction,
                            {boxRef({1, 1, 1}, 0.2), translated(sphereRef(0.6), {0.9, 0.9, 0}),
                             rotated(cylinderRef(0.3, 2.0), {90, 0, 0})}),
                   624);
  checkNoOvershoot(
      combined(Comb::Subtraction, {placed(rng, torusRef(1.0, 0.4), 0.2),
                                   placed(rng, capsuleRef({-1, 0, 0}, {1, 0, 0}, 0.3), 0.2)}),
      625);
  // Combinations under transforms.
  const Ref u = combined(Comb::Union, {translated(ball, {1.2, 0, 0}), placed(rng, cube, 0.5)});
  checkNoOvershoot(translated(u, {-0.5, 1.0, 0.3}), 626);
  checkNoOvershoot(rotated(u, {30, -50, 70}), 627);
  checkNoOvershoot(scaled(u, 0.4), 628);
  checkNoOvershoot(scaled(rotated(combined(Comb::Subtraction, {cube, ball}), {10, 20, 30}), 2.2),
                   629);
}

TEST(SdfOvershoot, Mirror) {
  std::mt19937 rng(630);
  // Shapes crossing the mirror plane (their far side is cut away) and shapes off to one side.
  const Ref capsule = capsuleRef({-0.4, 0.2, 0.1}, {1.0, 0.6, -0.3}, 0.3);
  checkNoOvershoot(mirrored(capsule, true, false, false), 631);
  checkNoOvershoot(mirrored(translated(sphereRef(0.5), {0.8, 0.3, -0.4}), true, true, true), 632);
  checkNoOvershoot(
      mirrored(placedPositive(rng, boxRef({0.6, 0.3, 0.4}, 0.1), 0.6), false, true, false), 633);
  checkNoOvershoot(mirrored(placedPositive(rng, torusRef(0.8, 0.2), 0.5), true, false, true), 634);
  // Mirror after translate in one node: the mirror plane moves with the node.
  checkNoOvershoot(
      translated(mirrored(translated(cylinderRef(0.3, 0.6), {0.5, 0, 0}), true, false, false),
                 {0.3, -0.2, 0.1}),
      635);
  checkNoOvershoot(
      mirrored(combined(Comb::Union, {placedPositive(rng, sphereRef(0.4), 1.0),
                                      placedPositive(rng, cylinderRef(0.2, 0.8), 1.0)}),
               true, true, false),
      636);
}

TEST(SdfOvershoot, Repeat) {
  // Unbounded, on one to three axes.
  checkNoOvershoot(repeated(sphereRef(0.4), {1.5, 1.5, 0}), 640);
  checkNoOvershoot(repeated(boxRef({0.3, 0.5, 0.4}, 0.1), {1.0, 1.2, 1.0}), 641);
  checkNoOvershoot(repeated(torusRef(0.6, 0.2), {2.0, 0, 0}), 642);
  // Bounded, with an offset lattice.
  checkNoOvershoot(repeated(cylinderRef(0.3, 0.5), {1.0, 0, 1.5}, {2, 0, 1}), 643);
  checkNoOvershoot(
      translated(repeated(capsuleRef({0, 0, -0.3}, {0, 0, 0.3}, 0.2), {0.8, 0.8, 0}, {1, 3, 0}),
                 {0.2, -0.3, 0.1}),
      644);
  checkNoOvershoot(repeated(sphereRef(0.3), {1.0, 1.0, 1.0}, {0, 0, 0}), 645);  // one copy
  // Repetition inside a scaled and rotated node.
  checkNoOvershoot(
      scaled(rotated(repeated(boxRef({0.2, 0.2, 0.3}, 0), {0.7, 0.7, 0}, {2, 2, 0}), {0, 0, 30}),
             1.5),
      646);
}

TEST(SdfOvershoot, SmoothUnionIntersectionSubtraction) {
  std::mt19937 rng(650);
  const Ref ball = translated(sphereRef(0.7), {0.35, 0, 0});
  const Ref cube = translated(boxRef({0.6, 0.5, 0.7}, 0.05), {-0.25, 0.1, 0});
  for (double k : {0.1, 0.3, 0.6}) {
    SCOPED_TRACE("blend " + num(k));
    checkNoOvershoot(smoothCombined(Comb::Union, {ball, cube}, k), rng());
    checkNoOvershoot(smoothCombined(Comb::Intersection, {ball, cube}, k), rng());
    checkNoOvershoot(smoothCombined(Comb::Subtraction, {cube, ball}, k), rng());
    checkNoOvershoot(smoothCombined(Comb::Subtraction, {ball, cube}, k), rng());
  }
  // Three parts, folded left to right, and blends of other primitives under transforms.
  checkNoOvershoot(smoothCombined(Comb::Union,
                                  {placed(rng, torusRef(0.8, 0.2), 0.5),
                                   placed(rng, capsuleRef({0, 0, -1}, {0, 0, 1}, 0.25), 0.5),
                                   placed(rng, cylinderRef(0.4, 0.3), 0.5)},
                                  0.3),
                   rng());
  checkNoOvershoot(
      scaled(
          rotated(smoothCombined(Comb::Subtraction, {cube, scaled(ball, 0.8)}, 0.25), {20, 40, 60}),
          1.7),
      rng());
}

TEST(SdfOvershoot, NestedCsg) {
  // The classic: a rounded cube intersected with a sphere, minus three crossed cylinders, moved
  // about, next to a smooth blend and a mirrored, repeated row.
  const Ref body = combined(Comb::Intersection, {boxRef({1, 1, 1}, 0.1), sphereRef(1.35)});
  const Ref cross =
      combined(Comb::Union, {cylinderRef(0.55, 2), rotated(cylinderRef(0.55, 2), {90, 0, 0}),
                             rotated(cylinderRef(0.55, 2), {0, 90, 0})});
  const Ref csg =
      translated(rotated(scaled(combined(Comb::Subtraction, {body, cross}), 0.8), {15, 25, 35}),
                 {-1.0, 0.2, 0.1});
  const Ref blob = translated(
      smoothCombined(Comb::Union, {sphereRef(0.4), translated(sphereRef(0.3), {0.5, 0.2, 0})}, 0.3),
      {1.2, -0.5, 0.4});
  const Ref row =
      mirrored(translated(repeated(torusRef(0.25, 0.08), {0.8, 0, 0}, {2, 0, 0}), {0, 1.2, 0}),
               false, true, false);
  checkNoOvershoot(combined(Comb::Union, {csg, blob, row}), 660, 300);
  checkNoOvershoot(combined(Comb::Subtraction, {combined(Comb::Union, {csg, blob}),
                                                translated(sphereRef(0.5), {0.6, 0, 0.2})}),
                   661, 300);
}

// ---------------------------------------------------------------------------------------------
// The stack machine: deep nests of combinations and transforms evaluate like min/max computed by
// hand from the separately compiled shapes' estimates.

// A random placed primitive as a scene node, and its estimate as its own one-shape program.
struct Leaf {
  std::string yaml;
  std::unique_ptr<rm::CompiledScene> frame;
  double operator()(D3 p) const { return de(*frame, p); }
};
Leaf randomLeaf(std::mt19937& rng, int type, double spread) {
  Leaf l;
  l.yaml = placed(rng, randomPrimitive(rng, type == 1 ? 0 : type), spread).yaml();  // no planes
  l.frame = compileObject(l.yaml);
  return l;
}

TEST(SdfProgram, NestedCombinationsMatchHandComputedMinMax) {
  std::mt19937 rng(700);
  int decides[10] = {};
  for (int tree = 0; tree < 12; ++tree) {
    std::vector<Leaf> L;
    for (int i = 0; i < 10; ++i) L.push_back(randomLeaf(rng, static_cast<int>(rng() % 6), 0.6));
    const D3 t1 = f32(inBox(rng, 0.4));
    const double s2 = f32(uni(rng, 0.5, 1.5));
    // subtraction[
    //   union[L0, intersection[L1, union[L2, subtraction[L3, union[L4, L5, L6]]]], translate t1],
    //   union[L7, intersection[L8, L9]], scale s2 ]
    const std::string inner = "{subtraction: [" + L[3].yaml + ", {union: [" + L[4].yaml + ", " +
                              L[5].yaml + ", " + L[6].yaml + "]}]}";
    const std::string node =
        "{subtraction: [{union: [" + L[0].yaml + ", {intersection: [" + L[1].yaml + ", {union: [" +
        L[2].yaml + ", " + inner + "]}], translate: " + vec(t1) + "}]}, {union: [" + L[7].yaml +
        ", {intersection: [" + L[8].yaml + ", " + L[9].yaml + "]}], scale: " + num(s2) + "}]}";
    SCOPED_TRACE(node);
    const auto frame = compileObject(node);
    // Uniform points, and points near each leaf's surface (where it is likeliest to matter).
    std::vector<D3> pts;
    for (int i = 0; i < 500; ++i) pts.push_back(f32(inBox(rng, 2.0)));
    for (int k = 0; k < 10; ++k)
      for (int i = 0, found = 0; i < 20000 && found < 60; ++i) {
        const D3 p = f32(inBox(rng, 2.0));
        const D3 at = k == 0 ? p : k < 7 ? p - t1 : p * (1.0 / s2);
        if (std::abs(L[k](at)) < 0.15) pts.push_back(p), ++found;
      }
    for (const D3& p : pts) {
      const D3 q = p - t1;
      const D3 r = p * (1.0 / s2);
      const double in = std::max(L[3](q), -std::min({L[4](q), L[5](q), L[6](q)}));
      const double a = std::min(L[0](p), std::max(L[1](q), std::min(L[2](q), in)));
      const double b = s2 * std::min(L[7](r), std::max(L[8](r), L[9](r)));
      const double expected = std::max(a, -b);
      ASSERT_NEAR(de(*frame, p), expected, 1e-5 * (1.0 + std::abs(expected))) << "at " << vec(p);
      // Which leaf decides the result here.
      const double cand[10] = {L[0](p),  L[1](q),  L[2](q),       L[3](q),       -L[4](q),
                               -L[5](q), -L[6](q), -s2 * L[7](r), -s2 * L[8](r), -s2 * L[9](r)};
      for (int k = 0; k < 10; ++k)
        if (cand[k] == expected) ++decides[k];
    }
  }
  // The points probe the whole structure: every leaf position decides the result somewhere.
  for (int k = 0; k < 10; ++k) EXPECT_GE(decides[k], 3) << "leaf " << k;
}

TEST(SdfProgram, ChainAsDeepAsTheStackAllows) {
  // A right-nested chain op0(s0, op1(s1, ... op30(s30, s31))) keeps 32 distances on the stack at
  // once, the program's limit; one more level must be refused by the compiler.
  std::mt19937 rng(710);
  const int n = rm::Program::kMaxStack;  // leaves
  std::vector<Leaf> leaves;
  std::vector<int> ops;
  for (int i = 0; i < n; ++i) {
    Leaf l;
    const Ref r = translated(sphereRef(uni(rng, 0.3, 0.9)), inBox(rng, 1.5));
    l.yaml = r.yaml();
    l.frame = compileObject(l.yaml);
    leaves.push_back(std::move(l));
    ops.push_back(static_cast<int>(rng() % 3));
  }
  const auto chain = [&](int count) {
    static const char* const kNames[] = {"union", "intersection", "subtraction"};
    std::string node = leaves[count - 1].yaml;
    for (int i = count - 2; i >= 0; --i)
      node = std::string("{") + kNames[ops[i]] + ": [" + leaves[i].yaml + ", " + node + "]}";
    return node;
  };
  const auto frame = compileObject(chain(n));
  for (int k = 0; k < 500; ++k) {
    const D3 p = f32(inBox(rng, 2.5));
    double e = leaves[n - 1](p);
    for (int i = n - 2; i >= 0; --i) {
      const double a = leaves[i](p);
      e = ops[i] == 0 ? std::min(a, e) : ops[i] == 1 ? std::max(a, e) : std::max(a, -e);
    }
    ASSERT_NEAR(de(*frame, p), e, 1e-6 * (1.0 + std::abs(e))) << "at " << vec(p);
  }
  leaves.push_back(Leaf{leaves[0].yaml, nullptr});
  ops.push_back(0);
  EXPECT_THROW(compileObject(chain(n + 1)), rm::SceneError);
}

TEST(SdfProgram, NestedTransformsRestoreThePointForSiblings) {
  // group_i = union[group_{i+1}, sphere_i] translated by t_i (and every fourth scaled): sphere_i
  // sees the point through all transforms of groups 0..i, and must not see group_{i+1}'s.
  std::mt19937 rng(720);
  const int levels = 30;
  std::vector<D3> t, c;
  std::vector<double> radius, scale;
  for (int i = 0; i < levels; ++i) {
    t.push_back(f32(inBox(rng, 0.3)));
    c.push_back(f32(inBox(rng, 1.0)));
    radius.push_back(f32(uni(rng, 0.1, 0.4)));
    scale.push_back(i % 4 == 3 ? f32(uni(rng, 0.9, 1.1)) : 1.0);
  }
  std::string node;
  for (int i = levels - 1; i >= 0; --i) {
    std::string sphere = "{sphere: {radius: " + num(radius[i]) + "}, translate: " + vec(c[i]) + "}";
    // The nested group first, so that the sphere after it sees the point and scale restored.
    std::string g =
        node.empty() ? "{union: [" + sphere + "]" : "{union: [" + node + ", " + sphere + "]";
    g += ", translate: " + vec(t[i]);
    if (scale[i] != 1.0) g += ", scale: " + num(scale[i]);
    node = g + "}";
  }
  const auto frame = compileObject(node);
  for (int k = 0; k < 500; ++k) {
    const D3 p0 = f32(inBox(rng, 3.0));
    D3 p = p0;
    double s = 1.0, expected = std::numeric_limits<double>::infinity();
    for (int i = 0; i < levels; ++i) {
      p = (p - t[i]) * (1.0 / scale[i]);  // the group's transform: translate, then scale
      s *= scale[i];
      expected = std::min(expected, (len(p - c[i]) - radius[i]) * s);
    }
    ASSERT_NEAR(de(*frame, p0), expected, 2e-5) << "at " << vec(p0);
  }
}

TEST(SdfProgram, ScaleScalesSmoothBlendsWithTheNode) {
  // `scale: s` scales a node uniformly, fillets included: DE_scaled(p) = s * DE(p / s), for the
  // scale on the blend's own node and on an enclosing one.
  std::mt19937 rng(730);
  for (const char* op : {"union", "intersection", "subtraction"}) {
    for (double s : {0.5, 1.7}) {
      SCOPED_TRACE(std::string(op) + ", scale " + num(s));
      const std::string blend = "{" + std::string(op) +
                                ": [{box: {size: [0.6, 0.5, 0.7]}, translate: [-0.25, 0.1, 0]},"
                                " {sphere: {radius: 0.7}, translate: [0.35, 0, 0]}], blend: 0.3";
      const auto plain = compileObject(blend + "}");
      const auto own = compileObject(blend + ", scale: " + num(s) + "}");
      const auto outer = compileObject("{union: [" + blend + "}], scale: " + num(s) + "}");
      for (int i = 0; i < 300; ++i) {
        const D3 p = f32(inBox(rng, 2.0 * s));
        const double expected = s * de(*plain, p * (1.0 / f32(s)));
        ASSERT_NEAR(de(*own, p), expected, 1e-5) << "at " << vec(p);
        ASSERT_NEAR(de(*outer, p), expected, 1e-5) << "at " << vec(p);
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// 6. The trig-free Mandelbulb, the fractals' bounding spheres and the scene bound.

std::string bulbNode(double power, int iterations = 22, double bailout = 2.5) {
  return "{mandelbulb: {power: " + num(power) + ", iterations: " + std::to_string(iterations) +
         ", bailout: " + num(bailout) + "}}";
}

TEST(MandelbulbPolynomial, AgreesWithTrigFormWithinRoundingSensitivity) {
  // The two forms compute the same map with different float rounding. Each must lie within the
  // formula's own float-rounding sensitivity at the point (the Monte Carlo spread of
  // compareWithReference, which also skips orbits too chaotic for float to mean anything) of the
  // exact double value; so the two differ by at most the sum, 2 (1e-6 |exact| + 8 spread).
  // Points from |p| = 0.3 (inside the set) to 3 (no iteration), integer powers 2 to 12 and a few
  // larger ones. Far from the set (|p| >= 1.3, the orbit escapes within a few iterations) the
  // spread is a few float ulps times the map's amplification, and the forms also agree to 2e-5
  // relative.
  std::mt19937 rng(800);
  std::vector<int> powers;
  for (int n = 2; n <= 12; ++n) powers.push_back(n);
  for (int n : {16, 23, 32}) powers.push_back(n);
  double worstFar = 0.0;
  for (int n : powers) {
    SCOPED_TRACE("power " + std::to_string(n));
    const auto poly = compileObject(bulbNode(n), kNoBounds);
    const auto trig = compileObject(bulbNode(n), kTrigNoBounds);
    ASSERT_EQ(poly->program.params[rm::Mandelbulb::kPolynomialPower], float(n));
    ASSERT_EQ(trig->program.params[rm::Mandelbulb::kPolynomialPower], 0.0f);
    const std::vector<D3> pts = shellPoints(rng, 300, 0.3, 3.0);
    const auto ref = [n](auto tag, D3 p) {
      return mandelbulbFormula<decltype(tag)>(p, n, 22, 2.5);
    };
    const FractalStats st = compareWithReference({poly.get(), trig.get()}, pts, ref);
    EXPECT_EQ(st.failures, 0) << "worst error / tolerance " << st.worst;
    EXPECT_GT(st.compared, 150) << st.skipped << " skipped";
    for (const D3& p : pts) {
      if (len(p) < 1.3) continue;
      const double a = de(*poly, p), b = de(*trig, p);
      const double rel = std::abs(a - b) / std::abs(b);
      worstFar = std::max(worstFar, rel);
      EXPECT_LE(rel, 2e-5) << "at " << vec(p) << ": polynomial " << a << ", trig " << b;
    }
  }
  RecordProperty("worst_far_relative_difference", std::to_string(worstFar));
}

TEST(MandelbulbPolynomial, OnAndNearTheZAxis) {
  // rho -> 0: phi = atan2(0, 0) = 0, the polynomial form's B = 1. Points on the axis, just off it
  // (rho from 1e-30, below the form's 1e-15 switch, to 1e-3) and at negative z (theta = pi),
  // odd and even powers.
  std::mt19937 rng(801);
  for (int n : {8, 3, 4, 7}) {
    SCOPED_TRACE("power " + std::to_string(n));
    const auto poly = compileObject(bulbNode(n), kNoBounds);
    const auto trig = compileObject(bulbNode(n), kTrigNoBounds);
    std::vector<D3> pts;
    for (int i = 0; i < 200; ++i) {
      const double z = f32(uni(rng, -3.0, 3.0));
      const double rho = i % 6 == 0 ? 0.0 : std::pow(10.0, -3.0 - 27.0 * (i % 6 - 1) / 4.0);
      const double a = uni(rng, 0.0, 6.283185307179586);
      pts.push_back(f32(D3{rho * std::cos(a), rho * std::sin(a), z}));
    }
    const auto ref = [n](auto tag, D3 p) {
      return mandelbulbFormula<decltype(tag)>(p, n, 22, 2.5);
    };
    const FractalStats st = compareWithReference({poly.get(), trig.get()}, pts, ref);
    EXPECT_EQ(st.failures, 0) << "worst error / tolerance " << st.worst;
    EXPECT_GT(st.compared, 80) << st.skipped << " skipped";
    for (const D3& p : pts) EXPECT_TRUE(std::isfinite(de(*poly, p))) << "at " << vec(p);
  }
}

TEST(MandelbulbPolynomial, OnlyForIntegerPowersAndWhenEnabled) {
  const auto frac = compileObject(bulbNode(5.5), rm::kFeatureAll);
  EXPECT_EQ(frac->program.params[rm::Mandelbulb::kPolynomialPower], 0.0f);
  const auto eight = compileObject(bulbNode(8), rm::kFeatureAll);
  EXPECT_EQ(eight->program.params[rm::Mandelbulb::kPolynomialPower], 8.0f);
  const auto off = compileObject(bulbNode(8), rm::kFeatureAll & ~rm::kFeaturePolynomialBulb);
  EXPECT_EQ(off->program.params[rm::Mandelbulb::kPolynomialPower], 0.0f);
}

// --- Bounding spheres. Independent double-precision escape tests of the fractal formulas.

// Iterates until |z| > `escape` (true) or `maxIter` iterations pass (false).
bool mandelbulbEscapes(D3 p, double n, int maxIter, double escape) {
  D3 z = p;
  for (int i = 0; i < maxIter; ++i) {
    const double r = len(z);
    if (r > escape) return true;
    const double theta = std::acos(std::clamp(z.z / std::max(r, 1e-300), -1.0, 1.0)) * n;
    const double phi = std::atan2(z.y, z.x) * n;
    const double rn = std::pow(r, n);
    z = D3{rn * std::sin(theta) * std::cos(phi), rn * std::sin(theta) * std::sin(phi),
           rn * std::cos(theta)} +
        p;
  }
  return len(z) > escape;
}

bool juliaEscapes(D3 p, const double c[4], double slice, int maxIter, double escape) {
  double z[4] = {p.x, p.y, p.z, slice};
  for (int i = 0; i < maxIter; ++i) {
    if (std::sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2] + z[3] * z[3]) > escape) return true;
    const double a0 = z[0], a1 = z[1], a2 = z[2], a3 = z[3];
    z[0] = a0 * a0 - a1 * a1 - a2 * a2 - a3 * a3 + c[0];
    z[1] = 2.0 * a0 * a1 + c[1];
    z[2] = 2.0 * a0 * a2 + c[2];
    z[3] = 2.0 * a0 * a3 + c[3];
  }
  return false;
}

bool mandelboxEscapes(D3 p, const MandelboxParams& m, int maxIter, double escape) {
  MandelboxParams big = m;
  big.iterations = maxIter;
  big.bailout = escape;
  double maxNorm = 0.0;
  mandelboxFormula<double>(p, big, &maxNorm);
  return maxNorm > escape;
}

// A fractal's bounding region as derived here from its parameters: a sphere |p| <= extent, or a
// cube |p_i| <= extent (see sdf/fractals/bound.h).
struct Region {
  bool box = false;
  double extent = 0.0;
  double distance(D3 p) const {  // from p outside the region to it
    if (!box) return len(p) - extent;
    const D3 q{std::max(std::abs(p.x) - extent, 0.0), std::max(std::abs(p.y) - extent, 0.0),
               std::max(std::abs(p.z) - extent, 0.0)};
    return len(q);
  }
  double norm(D3 p) const {  // <= extent exactly inside
    return box ? std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}) : len(p);
  }
  // A random point with norm in [lo, hi] (box: uniform in the cube, then one coordinate moved so).
  D3 sample(std::mt19937& g, double lo, double hi) const {
    if (!box) return f32(randomUnit(g) * uni(g, lo, hi));
    D3 p = inBox(g, lo);
    const int axis = static_cast<int>(g() % 3);
    const double v = (g() % 2 ? 1.0 : -1.0) * uni(g, lo, hi);
    p = axis == 0 ? D3{v, p.y, p.z} : axis == 1 ? D3{p.x, v, p.z} : D3{p.x, p.y, v};
    return f32(p);
  }
  D3 inside(std::mt19937& g, double scale = 1.0) const {
    return box ? f32(inBox(g, scale * extent)) : f32(inBall(g, scale * extent));
  }
};

struct BoundCase {
  std::string name;
  std::string node;
  Region region;                    // the bound derived here from the parameters
  std::function<bool(D3)> escapes;  // the orbit of p leaves every bounded region
};

int boundSlot(const rm::CompiledScene& f) {
  const rm::Op op = f.program.code[0].op;
  return op == rm::Op::Mandelbulb  ? rm::Mandelbulb::kBound
         : op == rm::Op::Menger    ? rm::Menger::kBound
         : op == rm::Op::Mandelbox ? rm::Mandelbox::kBound
                                   : rm::QuaternionJulia::kBound;
}
bool boxBound(const rm::CompiledScene& f) {
  const rm::Op op = f.program.code[0].op;
  return op == rm::Op::Menger || op == rm::Op::Mandelbox;
}
// The region a one-fractal program stores, and the norm beyond which its distance is used.
Region storedRegion(const rm::CompiledScene& f) {
  return {boxBound(f), f.program.params[f.program.code[0].param + boundSlot(f)]};
}
double storedThreshold(const rm::CompiledScene& f) {
  const float v = f.program.params[f.program.code[0].param + boundSlot(f) + 1];
  return boxBound(f) ? v : std::sqrt(v);
}

D3 inShell(std::mt19937& rng, double r0, double r1) {
  return f32(randomUnit(rng) * uni(rng, r0, r1));
}

std::vector<BoundCase> boundCases() {
  std::vector<BoundCase> cases;
  for (double n : {8.0, 2.0, 3.0, 5.5, 12.0}) {
    const double r = std::pow(2.0, 1.0 / (n - 1.0));  // see mandelbulb.h
    cases.push_back({"mandelbulb power " + num(n), bulbNode(n), {false, r}, [n](D3 p) {
                       return mandelbulbEscapes(p, n, 400, 1e6);
                     }});
  }
  cases.push_back({"menger", "{menger: {iterations: 3}}", {true, 1.0}, [](D3 p) {
                     return mengerMember(p, 3, 0.0) < 0;
                   }});
  struct J {
    double c[4];
    double slice;
  };
  for (const J& j : {J{{-0.291, -0.399, 0.339, 0.437}, 0.0}, J{{-0.2, 0.6, 0.2, -0.1}, 0.15},
                     J{{-0.4, 0.2, 0.1, 0.0}, 0.6}}) {
    const double c[4] = {f32(j.c[0]), f32(j.c[1]), f32(j.c[2]), f32(j.c[3])};
    const double slice = f32(j.slice);
    const double cn = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2] + c[3] * c[3]);
    const double escape = 0.5 * (1.0 + std::sqrt(1.0 + 4.0 * cn));  // see quaternion_julia.h
    const double r = std::sqrt(std::max(escape * escape - slice * slice, 0.0));
    std::array<double, 4> cc{c[0], c[1], c[2], c[3]};
    cases.push_back(
        {"julia slice " + num(slice), juliaNode(c, 12, 4.0, slice), {false, r}, [cc, slice](D3 p) {
           return juliaEscapes(p, cc.data(), slice, 400, 1e6);
         }});
  }
  const auto box = [&](MandelboxParams m) {
    m.scale = f32(m.scale);
    m.minRadius = f32(m.minRadius);
    m.fixedRadius = f32(m.fixedRadius);
    m.foldingLimit = f32(m.foldingLimit);
    const double s = m.scale, L = m.foldingLimit, mn = m.minRadius;
    const bool shrinks = m.fixedRadius < m.minRadius;
    double b = s > 1.0 ? 2.0 * L * (s + 1.0) / (s - 1.0) : 2.0 * L;  // see mandelbox.h
    if (shrinks) b = s > 1.0 ? std::max(b + mn / (s - 1.0), 2.0 * L + mn) : 2.0 * L + mn;
    cases.push_back({"mandelbox " + mandelboxNode(m), mandelboxNode(m), {true, b}, [m](D3 p) {
                       return mandelboxEscapes(p, m, 3000, 1e6);
                     }});
  };
  box(MandelboxParams{});
  box(MandelboxParams{-1.5, 15, 0.5, 1.0, 1.0, 100.0});
  box(MandelboxParams{2.5, 8, 0.3, 1.2, 0.8, 50.0});
  box(MandelboxParams{3.0, 10, 0.5, 1.0, 1.0, 100.0});
  box(MandelboxParams{2.0, 10, 1.0, 0.7, 1.0, 100.0});  // fixed < min: the fold can shrink
  box(MandelboxParams{-2.0, 10, 1.0, 0.6, 0.9, 100.0});
  return cases;
}

TEST(FractalBounds, NoPointOfTheSetOutsideTheRegion) {
  // Random points just outside the derived region (the Mandelbulb's and Julia set's sphere; the
  // sponge's and Mandelbox's cube, sampled beyond each face) escape in double precision, and the
  // estimator (bounds off) is positive there (Mandelbox: never negative): no part of the set or of
  // the estimator's zero region lies outside. The extent stored in the program is the derived
  // one, never smaller. Inside, the sampling finds points of the set (so it could find escapes
  // that fail); how near they come to the region's edge is recorded.
  for (const BoundCase& c : boundCases()) {
    SCOPED_TRACE(c.name);
    const auto frame = compileObject(c.node, kNoBounds);
    const auto bounded = compileObject(c.node);
    EXPECT_EQ(storedRegion(*frame).extent, -1.0f) << "bounds are off";
    const Region stored = storedRegion(*bounded);
    EXPECT_EQ(stored.box, c.region.box);
    EXPECT_GE(stored.extent, c.region.extent);
    EXPECT_LE(stored.extent, c.region.extent * (1.0 + 1e-5) + 1e-6);
    std::mt19937 rng(810);
    const double e = c.region.extent;
    for (int i = 0; i < 300; ++i) {
      const D3 p = c.region.sample(rng, e * 1.0001 + 1e-6, e * 1.6 + 0.1);
      ASSERT_TRUE(c.escapes(p)) << "at " << vec(p) << ", norm " << c.region.norm(p) << " > " << e;
      const double d = de(*frame, p);
      if (c.name.rfind("mandelbox", 0) == 0)
        EXPECT_GE(d, 0.0) << "at " << vec(p);
      else
        EXPECT_GT(d, 0.0) << "at " << vec(p);
    }
    int inside = 0;
    double farthest = 0.0;
    for (int i = 0; i < 400; ++i) {
      const D3 p = c.region.inside(rng);
      if (!c.escapes(p)) ++inside, farthest = std::max(farthest, c.region.norm(p));
    }
    RecordProperty(c.name + ": set points found / 400", std::to_string(inside));
    RecordProperty(c.name + ": farthest / extent", std::to_string(farthest / e));
  }
}

// Points of the set and of the rendered surface near a fractal: points within 1.2 times its
// region that do not escape (double precision), and the hits of rays marched (bounds off) from
// outside towards the centre.
std::vector<D3> setAndSurfacePoints(const BoundCase& c, const rm::CompiledScene& off,
                                    std::mt19937& rng) {
  std::vector<D3> pool;
  for (int i = 0; i < 600; ++i) {
    const D3 q = c.region.inside(rng, 1.2);
    if (!c.escapes(q)) pool.push_back(q);
  }
  const double R = c.region.box ? std::sqrt(3.0) * c.region.extent : c.region.extent;
  for (int i = 0; i < 40; ++i) {
    const D3 o = f32(randomUnit(rng) * (1.5 * R + 0.1));
    const D3 d = floatDirection(inBall(rng, 0.5 * R) - o);
    const Hit h = marchRay(off, o, d);
    if (h.hit) pool.push_back(o + d * h.t);
  }
  return pool;
}

TEST(FractalBounds, BoundNeverOvershoots) {
  // With bounds on: beyond the margin the estimate is exactly the distance to the region (|p| - R
  // or the distance to the cube); within it, the iterated estimate unchanged. That distance must
  // not exceed the distance to any point of the set or of the rendered surface, checked against
  // a pool of such points (above; for the Menger sponge the escape test is its membership test),
  // which must all lie in the region.
  for (const BoundCase& c : boundCases()) {
    SCOPED_TRACE(c.name);
    const auto on = compileObject(c.node);
    const auto off = compileObject(c.node, kNoBounds);
    const Region region = storedRegion(*on);
    const double threshold = storedThreshold(*on);
    EXPECT_GT(threshold, region.extent);
    EXPECT_LE(threshold, region.extent * 1.26 + 2e-3);
    std::mt19937 rng(820);
    const std::vector<D3> pool = setAndSurfacePoints(c, *off, rng);
    ASSERT_GE(pool.size(), 5u);
    // Surface points are hits, within the marcher's epsilon (1e-5) of the surface.
    const double tol = 2e-5 * (1.0 + region.extent);
    for (const D3& q : pool)
      EXPECT_LE(region.norm(q), region.extent + tol)
          << "set or surface point " << vec(q) << " outside";
    int beyond = 0, within = 0;
    for (int i = 0; i < 300; ++i) {
      const D3 p = region.sample(rng, 0.0, 2.5 * threshold);
      const double d = de(*on, p);
      if (region.norm(p) > threshold * (1.0 + 1e-6)) {
        ++beyond;
        EXPECT_NEAR(d, region.distance(p), 2e-6 * len(p)) << "at " << vec(p);
        double nearest = std::numeric_limits<double>::infinity();
        for (const D3& q : pool) nearest = std::min(nearest, len(p - q));
        EXPECT_LE(d, nearest + tol) << "at " << vec(p);
      } else if (region.norm(p) < threshold * (1.0 - 1e-6)) {
        ++within;
        EXPECT_EQ(d, de(*off, p)) << "at " << vec(p);
      }
    }
    EXPECT_GT(beyond, 50);
    EXPECT_GT(within, 50);
  }
}

TEST(FractalBounds, NoBoundForAMandelboxScaleWithin1) {
  for (double s : {1.0, 0.5, -1.0, -0.8}) {
    MandelboxParams m;
    m.scale = s;
    EXPECT_EQ(storedRegion(*compileObject(mandelboxNode(m))).extent, -1.0f) << "scale " << s;
  }
}

// --- The scene bound (Program::boundCenter, boundRadius).

struct SceneBound {
  D3 c;
  double r;
};
SceneBound sceneBound(const rm::CompiledScene& f) {
  const rm::Program& p = f.program;
  return {D3{p.boundCenter[0], p.boundCenter[1], p.boundCenter[2]}, p.boundRadius};
}

void expectBound(const std::string& node, D3 c, double r) {
  SCOPED_TRACE(node);
  const SceneBound b = sceneBound(*compileObject(node));
  EXPECT_NEAR(b.c.x, c.x, 1e-5);
  EXPECT_NEAR(b.c.y, c.y, 1e-5);
  EXPECT_NEAR(b.c.z, c.z, 1e-5);
  EXPECT_GE(b.r, r);                      // never smaller than the exact enclosing sphere here
  EXPECT_LE(b.r, r * (1 + 1e-4) + 1e-5);  // and only float slack larger
}

TEST(SceneBound, ShapesModifiersAndCombinations) {
  const double s3 = std::sqrt(3.0);
  expectBound("{sphere: {radius: 0.7}, translate: [1, -2, 3]}", {1, -2, 3}, 0.7);
  expectBound("{box: {size: [1, 2, 2]}, scale: 2, translate: [0, 1, 0]}", {0, 1, 0}, 6.0);
  expectBound("{torus: {major_radius: 1, minor_radius: 0.25}}", {0, 0, 0}, 1.25);
  expectBound("{cylinder: {radius: 0.6, half_height: 0.8}}", {0, 0, 0}, 1.0);
  expectBound("{capsule: {a: [0, 0, -2], b: [1, 0, 0], radius: 0.5}}", {0, 0, 0}, 2.5);
  // Rotate moves the centre; the object is translated first (innermost), then rotated.
  expectBound("{union: [{sphere: {radius: 0.5}, translate: [1, 0, 0]}], rotate: [0, 0, 90]}",
              {0, 1, 0}, 0.5);
  // Mirror: the sphere and its image, enclosed about the mirror plane.
  expectBound("{union: [{sphere: {radius: 0.5}, translate: [1, 0, 2]}], mirror: x}", {0, 0, 2},
              1.5);
  expectBound("{union: [{sphere: {radius: 0.5}, translate: [3, 4, 2]}], mirror: [x, y]}", {0, 0, 2},
              5.5);
  // Bounded repetition: copies at -1..1 periods on x and 0..2 (limit 2) on z.
  expectBound("{sphere: {radius: 0.5}, repeat: {period: [2, 0, 1], limit: [1, 0, 2]}}", {0, 0, 0},
              0.5 + std::sqrt(4.0 + 4.0));
  // Union: the enclosing sphere; intersection: the smallest child; subtraction: the first.
  expectBound(
      "{union: [{sphere: {radius: 1}, translate: [-2, 0, 0]}, {sphere: {radius: 0.5}, translate: "
      "[3, 0, 0]}]}",
      {0.25, 0, 0}, 3.25);
  expectBound("{union: [{sphere: {radius: 1}}, {sphere: {radius: 0.5}, translate: [0.2, 0, 0]}]}",
              {0, 0, 0}, 1.0);
  expectBound(
      "{intersection: [{sphere: {radius: 2}}, {sphere: {radius: 0.5}, translate: [1, 1, 0]}]}",
      {1, 1, 0}, 0.5);
  expectBound(
      "{subtraction: [{sphere: {radius: 2}}, {sphere: {radius: 0.5}, translate: [1, 1, 0]}]}",
      {0, 0, 0}, 2.0);
  expectBound("{intersection: [{plane: {}}, {sphere: {radius: 0.5}, translate: [1, 1, 0]}]}",
              {1, 1, 0}, 0.5);
  expectBound("{subtraction: [{sphere: {radius: 1}}, {plane: {}}]}", {0, 0, 0}, 1.0);
  // A smooth union grows by blend / 4 per fold.
  expectBound(
      "{union: [{sphere: {radius: 0.5}, translate: [-1, 0, 0]}, {sphere: {radius: 0.5}, translate: "
      "[1, 0, 0]}], blend: 0.4}",
      {0, 0, 0}, 1.6);
  // Fractals: their bound R plus the margin beyond which the estimate is the distance to it.
  const double bulb = std::pow(2.0, 1.0 / 7.0);
  expectBound("{mandelbulb: {}}", {0, 0, 0}, bulb * 1.25 + 1e-3);
  // Cube regions: the sphere about the cube grown by the margin.
  expectBound("{menger: {}, scale: 2, translate: [0, 0, 1]}", {0, 0, 1}, 2 * s3 * (1.25 + 1e-3));
  expectBound("{mandelbox: {}}", {0, 0, 0}, s3 * (6 * 1.25 + 1e-3));
  // Unbounded.
  for (const char* node :
       {"{plane: {}}", "{union: [{sphere: {}}, {plane: {}}]}",
        "{subtraction: [{plane: {}}, {sphere: {}}]}",
        "{sphere: {radius: 0.3}, repeat: {period: [1, 0, 0]}}", "{mandelbox: {scale: 1}}",
        "{intersection: [{plane: {}}, {plane: {normal: [1, 0, 0]}}]}"}) {
    EXPECT_LT(compileObject(node)->program.boundRadius, 0.0f) << node;
  }
  // Bounds off (the fractals' far zones): the same scene bound, since clipping rays to a sphere
  // that holds every surface is exact.
  for (const char* node :
       {"{sphere: {}}", "{mandelbulb: {}}", "{menger: {}, translate: [1, 0, 0]}"})
    EXPECT_EQ(compileObject(node, kNoBounds)->program.boundRadius,
              compileObject(node)->program.boundRadius)
        << node;
}

// Random scene trees of primitives and fractals under every modifier and combination.
std::string randomSceneNode(std::mt19937& rng, int depth) {
  std::string node;
  const int kind = depth <= 0 ? static_cast<int>(rng() % 2) : static_cast<int>(rng() % 4);
  if (kind == 0) {
    node = "{" + randomPrimitive(rng, std::array<int, 5>{0, 2, 3, 4, 5}[rng() % 5]).kind;
  } else if (kind == 1) {
    static const char* const kFractals[] = {"mandelbulb: {iterations: 8}",
                                            "menger: {iterations: 3}", "julia: {}",
                                            "mandelbox: {iterations: 8}, scale: 0.15"};
    const int f = static_cast<int>(rng() % 4);
    node = std::string("{") + kFractals[f];
    if (f == 3) return node + "}";  // already has its scale: no further modifiers in this node
  } else {
    static const char* const kOps[] = {"union", "intersection", "subtraction"};
    const int n = 2 + static_cast<int>(rng() % 2);
    node = std::string("{") + kOps[rng() % 3] + ": [";
    for (int i = 0; i < n; ++i) node += (i ? ", " : "") + randomSceneNode(rng, depth - 1);
    node += "]";
    if (rng() % 2) node += ", blend: " + num(uni(rng, 0.05, 0.5));
  }
  if (rng() % 2) node += ", translate: " + vec(inBox(rng, 1.0));
  if (rng() % 2) node += ", rotate: " + vec(inBox(rng, 180.0));
  if (rng() % 3 == 0) node += ", scale: " + num(uni(rng, 0.5, 1.5));
  if (rng() % 4 == 0) node += ", mirror: [" + std::string(rng() % 2 ? "x" : "y, z") + "]";
  if (rng() % 4 == 0)
    node += ", repeat: {period: [" + num(uni(rng, 1, 3)) + ", 0, " + num(uni(rng, 1, 3)) +
            "], limit: [1, 0, " + std::to_string(rng() % 3) + "]}";
  return node + "}";
}

TEST(SceneBound, RandomScenesLieInsideTheirBound) {
  // For random scenes: (1) outside the bound the estimate (bounds on) is at least the distance to
  // the bounding sphere, so positive: nothing is rendered there; (2) rays marched with the bounds
  // off (every fractal iterated everywhere, the unclipped surfaces) towards the scene from
  // outside hit only inside the sphere.
  std::mt19937 rng(900);
  const std::string render = "render: {epsilon_mode: absolute, epsilon: 1e-3, max_steps: 400}\n";
  int hits = 0;
  for (int scene = 0; scene < 24; ++scene) {
    const std::string node = randomSceneNode(rng, 2);
    SCOPED_TRACE(node);
    rm::Scene sc = rm::parseScene(render + "object: " + node + "\n", "sdf_test");
    const auto on = rm::compileScene(sc);
    sc.settings.features = kNoBounds;
    const auto off = rm::compileScene(sc);
    const SceneBound b = sceneBound(*on);
    ASSERT_GE(b.r, 0.0) << "a scene of bounded shapes";
    for (int i = 0; i < 200; ++i) {
      const D3 p = f32(b.c + randomUnit(rng) * (b.r * uni(rng, 1.0, 3.0)));
      const double outside = len(p - b.c) - b.r;
      const double d = de(*on, p);
      EXPECT_GE(d, outside - 1e-5 * (1.0 + len(p))) << "at " << vec(p);
      EXPECT_GT(d, 0.0) << "at " << vec(p);
    }
    for (int i = 0; i < 25; ++i) {
      const D3 o = f32(b.c + randomUnit(rng) * (b.r * 1.5 + 0.1));
      const D3 d = floatDirection(b.c + inBall(rng, 0.7 * b.r) - o);
      const Hit h = marchRay(*off, o, d);
      if (!h.hit) continue;
      ++hits;
      const D3 q = o + d * h.t;
      EXPECT_LE(len(q - b.c), b.r + 2e-3)
          << "ray from " << vec(o) << " along " << vec(d) << " hit at " << vec(q);
    }
  }
  EXPECT_GT(hits, 150);
  RecordProperty("hits", std::to_string(hits));
}

TEST(FractalBounds, PacketLanesMatchScalar) {
  // On SIMD packets (rm::FloatPack) the bound decides per lane: in packets entirely beyond it,
  // entirely within and mixed, (1) each lane's result is the one it has in a packet of copies of
  // itself, bit for bit (no lane depends on its neighbours); (2) lanes beyond the bound are the
  // distance to the region like the scalar path; (3) every lane is the scalar path's value, bit
  // for bit (one implementation of the math, no implicit FMA contraction; the conformance suite
  // checks the same for every shape and lane type).
  constexpr int W = rm::kPackWidth;
  const std::vector<std::string> nodes = {
      "{mandelbulb: {}}", "{mandelbulb: {power: 5}}", "{mandelbulb: {power: 5.5}}",
      "{menger: {}}",     "{mandelbox: {}}",          "{julia: {}}"};
  std::mt19937 rng(830);
  const auto pack = [](const float* v) { return rm::FloatPack::load_aligned(v); };
  for (const std::string& node : nodes) {
    SCOPED_TRACE(node);
    const auto frame = compileObject(node);
    const double t = storedThreshold(*frame);
    const Region region = storedRegion(*frame);
    int farLanes = 0, nearLanes = 0, nearCompared = 0;
    for (int packet = 0; packet < 200; ++packet) {
      alignas(64) float x[W], y[W], z[W], out[W], alone[W];
      bool far[W];
      const int mode = packet % 3;  // 0: all far, 1: all near, 2: mixed
      for (int i = 0; i < W; ++i) {
        far[i] = mode == 0 || (mode == 2 && (rng() % 2));
        const D3 p = far[i]
                         ? region.sample(rng, t * 1.01, 3.0 * t)
                         : (region.box ? f32(inBox(rng, t * 0.99)) : inShell(rng, 0.0, t * 0.99));
        x[i] = static_cast<float>(p.x), y[i] = static_cast<float>(p.y),
        z[i] = static_cast<float>(p.z);
        (far[i] ? farLanes : nearLanes)++;
      }
      rm::distanceAt(frame->program, rm::Vec3<rm::FloatPack>(pack(x), pack(y), pack(z)))
          .store_aligned(out);
      for (int i = 0; i < W; ++i) {
        const rm::Vec3<rm::FloatPack> copies{rm::FloatPack(x[i]), rm::FloatPack(y[i]),
                                             rm::FloatPack(z[i])};
        rm::distanceAt(frame->program, copies).store_aligned(alone);
        ASSERT_EQ(out[i], alone[0]) << "lane " << i << ", packet mode " << mode;
        const float scalar = rm::distanceAt(frame->program, rm::Vec3f(x[i], y[i], z[i]));
        const D3 p{x[i], y[i], z[i]};
        if (far[i]) {
          ASSERT_NEAR(out[i], region.distance(p), 1e-6 * len(p)) << "lane " << i;
          ASSERT_NEAR(scalar, region.distance(p), 1e-6 * len(p)) << "lane " << i;
        } else {
          ++nearCompared;
        }
        ASSERT_EQ(out[i], scalar) << "lane " << i << " at (" << x[i] << ", " << y[i] << ", " << z[i]
                                  << ")";
      }
    }
    EXPECT_GT(farLanes, 100);
    EXPECT_GT(nearLanes, 100);
    EXPECT_GT(nearCompared, 20);
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Iteration programs (`fractal`): steps written in the scene file, interpreted by one estimator.

namespace iteration_programs {

float programDe(const rm::CompiledScene& s, D3 p) { return rm::distanceAt(s.program, toF(p)); }

std::vector<D3> boxPoints(uint32_t seed, int n, double half) {
  std::mt19937 g(seed);
  std::vector<D3> out;
  for (int i = 0; i < n; ++i)
    out.push_back(f32(D3{uni(g, -half, half), uni(g, -half, half), uni(g, -half, half)}));
  return out;
}

// The fraction of points where the two estimates agree within `rel` (relative, or 1e-6 absolute),
// of the points where a's estimate is at least `away` (near a fractal's surface the orbit is
// chaotic, and the last bits of two orders of rounding part within a few iterations).
double agreement(const rm::CompiledScene& a, const rm::CompiledScene& b, const std::vector<D3>& pts,
                 double rel, double away = -1e30) {
  int ok = 0, n = 0;
  for (const D3& p : pts) {
    const double x = programDe(a, p), y = programDe(b, p);
    if (x < away) continue;
    ++n;
    ok += std::fabs(x - y) <= rel * std::max(std::fabs(x), std::fabs(y)) + 1e-6;
  }
  EXPECT_GT(n, static_cast<int>(pts.size()) / 4);
  return static_cast<double>(ok) / static_cast<double>(n);
}

// The error a node's compilation raises ("(accepted)" when none).
std::string sceneError(const std::string& node) {
  try {
    compileObject(node);
  } catch (const rm::SceneError& e) {
    return std::string(e.what());
  }
  return std::string("(accepted)");
}

// Ranges, `every` and `repeat` against closed forms: with scale-2 steps and the sphere estimate
// (|z| - size) / dr, a program that scales k times in all gives |p| - 1 / 2^k.
TEST(IterationProgram, IterationRangesEveryAndRepeatApplyStepsWhereTheySay) {
  const D3 p{0.3, -0.7, 0.4};
  const double r = len(f32(p));
  const struct {
    const char* step;
    int times;
  } cases[] = {
      {"{scale: {factor: 2}}", 3},                                // every iteration of 3
      {"{scale: {factor: 2}, iterations: [2, 3]}", 2},            // the 2nd and 3rd
      {"{scale: {factor: 2}, iterations: [1, 3], every: 2}", 2},  // the 1st and 3rd
      {"{scale: {factor: 2}, iterations: [1, 1], repeat: 3}", 3},
      {"{scale: {factor: 2}, iterations: [3, 3]}", 1},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.step);
    const auto s =
        compileObject(std::string("{fractal: {iterations: 3, bailout: 1e9, estimate: sphere, "
                                  "steps: [") +
                      c.step + "]}}");
    EXPECT_NEAR(programDe(*s, p), r - std::ldexp(1.0, -c.times), 1e-6);
  }
}

// The Mandelbox written as steps is the built-in Mandelbox, bit for bit: the parser fuses its
// sphere fold, scale and add_c into the built-in's multiply-add; with the built-in's cube as its
// box_bound, the bounded estimate is the same too.
TEST(IterationProgram, TheMandelboxAsStepsIsTheBuiltIn) {
  for (const char* scale : {"2", "-1.5"}) {
    SCOPED_TRACE(scale);
    const bool two = scale[0] == '2';
    for (uint32_t features : {kNoBounds, static_cast<uint32_t>(rm::kFeatureAll)}) {
      const auto builtIn = compileObject(
          std::string("{mandelbox: {scale: ") + scale + ", iterations: 10}}", features);
      const auto steps = compileObject(
          std::string("{fractal: {iterations: 10, bailout: 100, box_bound: ") + (two ? "6" : "2") +
              ", steps: [{box_fold: {limit: 1}}, {sphere_fold: {min_radius: 0.5, fixed_radius: "
              "1}}, "
              "{scale: {factor: " +
              scale + "}}, {add_c: {}}]}}",
          features);
      int same = 0;
      const std::vector<D3> pts = boxPoints(11, 3000, two ? 8.0 : 3.0);
      for (const D3& p : pts) same += programDe(*builtIn, p) == programDe(*steps, p);
      EXPECT_EQ(same, static_cast<int>(pts.size())) << "features " << features;
    }
  }
  // The default program (no steps given) is the Mandelbox's.
  EXPECT_EQ(std::memcmp(compileObject("{fractal: {}}")->program.params,
                        compileObject("{fractal: {steps: [{box_fold: {}}, {sphere_fold: {}}, "
                                      "{scale: {factor: 2}}, {add_c: {}}]}}")
                            ->program.params,
                        sizeof(float) * 300),
            0);
}

// The Menger sponge as steps (menger_fold, the box estimate) is the built-in one to an ulp inside
// the built-in's bounding cube, and agrees with the point-membership reference.
TEST(IterationProgram, TheMengerSpongeAsStepsIsTheBuiltIn) {
  const auto builtIn = compileObject("{menger: {iterations: 5}}", kNoBounds);
  const auto steps = compileObject(
      "{fractal: {iterations: 5, bailout: 1e9, estimate: box, steps: [{menger_fold: {scale: 3}}]}}",
      kNoBounds);
  int same = 0, signs = 0;
  const std::vector<D3> pts = boxPoints(12, 3000, 1.2);
  for (const D3& p : pts) {
    // The built-in multiplies by 3^-n rounded, the program divides by 3^n: an ulp apart at most.
    const float a = programDe(*builtIn, p), b = programDe(*steps, p);
    same += std::fabs(a - b) <= 2e-7f * std::fabs(a) + 1e-12f;
    const int member = mengerMember(p, 5, 1e-4);
    if (member != 0)
      signs += (programDe(*steps, p) <= 0.0f) == (member > 0);
    else
      ++signs;
  }
  EXPECT_EQ(same, static_cast<int>(pts.size()));
  EXPECT_EQ(signs, static_cast<int>(pts.size()));
}

// The Mandelbulb and the quaternion Julia set as steps: the built-ins (trig power map) within
// rounding.
TEST(IterationProgram, TheMandelbulbAndJuliaSetAsStepsAreTheBuiltInsWithinRounding) {
  const auto bulb =
      compileObject("{mandelbulb: {power: 8, iterations: 10, bailout: 2.5}}", kTrigNoBounds);
  const auto bulbSteps = compileObject(
      "{fractal: {iterations: 10, bailout: 2.5, estimate: log, steps: [{mandelbulb: {power: 8}}, "
      "{add_c: {}}]}}",
      kTrigNoBounds);
  const std::vector<D3> pts = boxPoints(13, 2000, 1.2);
  EXPECT_GE(agreement(*bulb, *bulbSteps, pts, 1e-4, 0.02), 0.99);
  EXPECT_GE(agreement(*bulb, *bulbSteps, pts, 1e-2), 0.9);
  const auto julia =
      compileObject("{julia: {c: [-0.291, -0.399, 0.339, 0.437], iterations: 10}}", kNoBounds);
  const auto juliaSteps = compileObject(
      "{fractal: {iterations: 10, bailout: 4, estimate: log, steps: [{quaternion_square: {}}, "
      "{julia_c: {c: [-0.291, -0.399, 0.339, 0.437]}}]}}",
      kNoBounds);
  EXPECT_GE(agreement(*julia, *juliaSteps, pts, 1e-4, 0.02), 0.99);
  EXPECT_GE(agreement(*julia, *juliaSteps, pts, 1e-2), 0.9);
}

TEST(IterationProgram, BadStepsAreRefusedWithTheirPlace) {
  EXPECT_NE(
      sceneError("{fractal: {steps: [{spin: {}}]}}")
          .find("object.fractal.steps[0]: expected a step kind, one of: box_fold, sphere_fold"),
      std::string::npos);
  EXPECT_NE(sceneError("{fractal: {steps: [{box_fold: {limit: -1}}]}}")
                .find("object.fractal.steps[0].box_fold.limit: expected a number greater than 0"),
            std::string::npos);
  EXPECT_NE(sceneError("{fractal: {steps: [{box_fold: {size: 1}}]}}").find("size"),
            std::string::npos);
  EXPECT_NE(
      sceneError("{fractal: {steps: [{scale: {}, iterations: [3, 2]}]}}").find("first <= last"),
      std::string::npos);
  EXPECT_NE(sceneError("{fractal: {steps: []}}").find("expected a list of steps"),
            std::string::npos);
  EXPECT_NE(sceneError("{fractal: {estimate: cubic}}")
                .find("expected one of linear, log, box, sphere, kleinian, plane"),
            std::string::npos);
  std::string many = "{fractal: {steps: [";
  for (int i = 0; i < 25; ++i) many += std::string(i ? ", " : "") + "{abs_fold: {}}";
  EXPECT_NE(sceneError(many + "]}}").find("at most 24 steps"), std::string::npos);
}

// The steps invert, mod_fold and box_fold (one limit per axis) and the kleinian and plane
// estimates against closed forms, one iteration at a point.
TEST(IterationProgram, NewStepsAndEstimatesMatchClosedForms) {
  const D3 p = f32(D3{0.3, -0.7, 0.4});
  const double r = len(p);
  auto de = [&](const std::string& fractal, D3 at) {
    return programDe(*compileObject("{fractal: {iterations: 1, bailout: 1e9, " + fractal + "}}"),
                     at);
  };
  // invert: z = p R^2 / |p|^2, dr = R^2 / |p|^2; (|z| - size) / dr = |p| - size |p|^2 / R^2.
  EXPECT_NEAR(de("estimate: sphere, size: 0.5, steps: [{invert: {radius: 1.5}}]", p),
              r - 0.5 * r * r / 2.25, 1e-6);
  // mod_fold: z wrapped into [-1, 1) for period 2; one axis left alone with period 0.
  const D3 q = f32(D3{2.3, -0.7, 4.9});
  EXPECT_NEAR(de("estimate: sphere, size: 0.1, steps: [{mod_fold: {period: 2}}]", q),
              len(D3{0.3, -0.7, 0.9}) - 0.1, 1e-5);
  EXPECT_NEAR(de("estimate: sphere, size: 0.1, steps: [{mod_fold: {period: [2, 0, 4]}}]", q),
              len(D3{0.3, -0.7, 0.9}) - 0.1, 1e-5);
  // box_fold per axis: 2 clamp(z, -l, l) - z with l = (0.5, 1, 2) at (0.8, 1.5, -3).
  EXPECT_NEAR(
      de("estimate: linear, steps: [{box_fold: {limit: [0.5, 1, 2]}}]", f32(D3{0.8, 1.5, -3.0})),
      len(D3{0.2, 0.5, -1.0}), 1e-6);
  // plane: |z.z| / dr, times factor; kleinian: max(rho - size, |rho z.z| / |z|).
  EXPECT_NEAR(de("estimate: plane, factor: 0.25, steps: [{translate: {}}]", p), 0.25 * 0.4, 1e-7);
  const double rho = std::sqrt(p.x * p.x + p.y * p.y);
  EXPECT_NEAR(de("estimate: kleinian, size: 0.9, steps: [{translate: {}}]", p),
              std::max(rho - 0.9, std::fabs(rho * p.z) / r), 1e-6);
  EXPECT_NEAR(de("estimate: kleinian, size: 0.5, steps: [{translate: {}}]", p),
              std::max(rho - 0.5, std::fabs(rho * p.z) / r), 1e-6);
}

// A quaternion program without add_c carries dr squared; the same program with a zero add_c (dr
// carried as itself) gives the same estimate within rounding. Scale and sphere-fold factors are
// squared too.
TEST(IterationProgram, TheSquaredDerivativeIsTheDerivative) {
  const std::string steps =
      "{quaternion_square: {}}, {julia_c: {c: [-0.2, 0.6, 0.2, 0.1]}}, {scale: {factor: 1.1}}, "
      "{sphere_fold: {min_radius: 0.3, fixed_radius: 0.8}}";
  const auto squared = compileObject(
      "{fractal: {iterations: 8, bailout: 4, estimate: log, steps: [" + steps + "]}}", kNoBounds);
  const auto plain = compileObject("{fractal: {iterations: 8, bailout: 4, estimate: log, steps: [" +
                                       steps + ", {add_c: {scale: 0}}]}}",
                                   kNoBounds);
  const std::vector<D3> pts = boxPoints(14, 2000, 1.5);
  EXPECT_GE(agreement(*squared, *plain, pts, 1e-4, 0.02), 0.99);
  EXPECT_GE(agreement(*squared, *plain, pts, 1e-2), 0.9);
}

// The loops with their steps fixed at compile time (one or two steps every iteration) give the
// interpreting loop's results bit for bit: the same program with one iteration more that runs no
// step (a range that stops before it) takes the interpreting loop.
TEST(IterationProgram, FixedLoopsAreTheInterpretingLoop) {
  const struct {
    const char* head;
    const char* steps;
    double half;
  } cases[] = {
      {"bailout: 1e9, estimate: box", "{menger_fold: {scale: 3}, iterations: [1, 6]}", 1.2},
      {"bailout: 4, estimate: log",
       "{mandelbulb: {power: 8}, iterations: [1, 6]}, {add_c: {}, "
       "iterations: [1, 6]}",
       1.2},
      {"bailout: 100, estimate: linear",
       "{box_fold: {}, iterations: [1, 6]}, {sphere_fold: {}, iterations: [1, 6]}, {scale: "
       "{factor: 2}, iterations: [1, 6]}, {add_c: {}, iterations: [1, 6]}",
       6.0},
      {"bailout: 4, estimate: log",
       "{quaternion_square: {}, iterations: [1, 6]}, {julia_c: {c: [-0.291, -0.399, 0.339, "
       "0.437]}, iterations: [1, 6]}",
       1.2},
      // A formula step and its constant (an imported Mandelbulber formula), and alone.
      {"bailout: 100, estimate: linear",
       "{mandelbox: {scale: -1.7, folding_value: 1.8}, iterations: [1, 6]}, {add_c: {scale: "
       "[1, 1.2, 1], derivative: false}, iterations: [1, 6]}",
       4.0},
      {"bailout: 100, estimate: linear", "{mandelbox: {scale: 2.1}, iterations: [1, 6]}", 4.0},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.steps);
    const auto fixed = compileObject(
        std::string("{fractal: {iterations: 6, ") + c.head + ", steps: [" + c.steps + "]}}",
        kNoBounds);
    const auto general = compileObject(
        std::string("{fractal: {iterations: 7, ") + c.head + ", steps: [" + c.steps + "]}}",
        kNoBounds);
    int same = 0;
    const std::vector<D3> pts = boxPoints(15, 1000, c.half);
    for (const D3& p : pts) same += programDe(*fixed, p) == programDe(*general, p);
    EXPECT_EQ(same, static_cast<int>(pts.size()));
  }
}

// The named formulas (fractal: {formula: NAME}): every one compiles, gives finite estimates with
// the same value in packets as alone, and the built-ins' formulas are the built-ins.
TEST(FractalFormulas, EveryFormulaCompilesAndEstimatesFinitely) {
  const auto& all = rm::fractalFormulas();
  EXPECT_GE(all.size(), 15u);
  for (const rm::FractalFormula& f : all) {
    SCOPED_TRACE(f.name);
    EXPECT_GT(std::strlen(f.description), 10u);
    EXPECT_GT(std::strlen(f.source), 10u);
    const auto s = compileObject(std::string("{fractal: {formula: ") + f.name + "}}");
    int finite = 0, inside = 0;
    const std::vector<D3> pts = boxPoints(16, 500, 2.0);
    for (const D3& p : pts) {
      const float d = programDe(*s, p);
      finite += std::isfinite(d);
      inside += d < 0.05f;
    }
    EXPECT_EQ(finite, static_cast<int>(pts.size()));
    EXPECT_GT(inside, 0) << "no point near the set in [-2, 2]^3";
  }
}

TEST(FractalFormulas, BuiltInsFormulasAreTheBuiltIns) {
  const std::vector<D3> pts = boxPoints(17, 2000, 1.4);
  int same = 0;
  const auto box = compileObject("{mandelbox: {scale: 2, iterations: 16}}");
  const auto boxF = compileObject("{fractal: {formula: mandelbox}}");
  const std::vector<D3> wide = boxPoints(18, 2000, 7.0);
  for (const D3& p : wide) same += programDe(*box, p) == programDe(*boxF, p);
  EXPECT_EQ(same, static_cast<int>(wide.size()));
  const auto menger = compileObject("{menger: {iterations: 6}}", kNoBounds);
  const auto mengerF = compileObject("{fractal: {formula: menger}}", kNoBounds);
  EXPECT_GE(agreement(*menger, *mengerF, pts, 1e-6), 1.0);
  const auto bulb =
      compileObject("{mandelbulb: {power: 8, iterations: 12, bailout: 4}}", kTrigNoBounds);
  const auto bulbF = compileObject("{fractal: {formula: mandelbulb}}", kTrigNoBounds);
  EXPECT_GE(agreement(*bulb, *bulbF, pts, 1e-4, 0.02), 0.99);
  const auto julia = compileObject("{julia: {}}", kNoBounds);
  const auto juliaF = compileObject("{fractal: {formula: quaternion_julia}}", kNoBounds);
  EXPECT_GE(agreement(*julia, *juliaF, pts, 1e-4, 0.02), 0.99);
}

TEST(FractalFormulas, KeysBesideTheFormulaReplaceItsOwn) {
  const std::vector<D3> pts = boxPoints(19, 500, 3.0);
  const auto a = compileObject("{fractal: {formula: mandelbox, iterations: 9, bound: 7}}");
  const auto b = compileObject(
      "{fractal: {iterations: 9, bound: 7, steps: [{box_fold: {limit: 1}}, {sphere_fold: "
      "{min_radius: 0.5, fixed_radius: 1}}, {scale: {factor: 2}}, {add_c: {}}]}}");
  int same = 0;
  for (const D3& p : pts) same += programDe(*a, p) == programDe(*b, p);
  EXPECT_EQ(same, static_cast<int>(pts.size()));
  const std::string unknown = sceneError("{fractal: {formula: mandelblub}}");
  EXPECT_NE(unknown.find("object.fractal.formula: expected a formula name, one of: mandelbox"),
            std::string::npos)
      << unknown;
  EXPECT_NE(unknown.find("apollonian"), std::string::npos);
  const std::string key = sceneError("{fractal: {formula: apollonian, colour: 1}}");
  EXPECT_NE(key.find("unknown key 'colour' in object.fractal"), std::string::npos) << key;
  EXPECT_NE(key.find(":2:"), std::string::npos) << key;  // its line in the file
  EXPECT_NE(sceneError("{fractal: {formula: apollonian, iterations: 0}}").find("iterations"),
            std::string::npos);
}

}  // namespace iteration_programs
