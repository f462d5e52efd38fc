// Checks for Mandelbulber formula steps (src/sdf/fractals/mandelbulber/): a step's keys as the
// parser hands them to encode(), and apply() on random points against a double-precision
// transcription of Mandelbulber 2.20's iteration function written in the test, on the scalar
// and the packet lane types; with the transcriptions of the folds several formulas share.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "sdf/fractals/mandelbulber/steps.h"

namespace rm::mbcheck {

using rm::Vec3f;

// A double vector for the transcriptions.
struct V {
  double x = 0, y = 0, z = 0;
  V operator+(const V& o) const { return {x + o.x, y + o.y, z + o.z}; }
  V operator-(const V& o) const { return {x - o.x, y - o.y, z - o.z}; }
  V operator*(const V& o) const { return {x * o.x, y * o.y, z * o.z}; }
  V operator*(double s) const { return {x * s, y * s, z * s}; }
  double dot(const V& o) const { return x * o.x + y * o.y + z * o.z; }
  double len() const { return std::sqrt(dot(*this)); }
};
inline V vabs(const V& v) { return {std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)}; }
inline double sgn(double v) { return v > 0 ? 1.0 : v < 0 ? -1.0 : 0.0; }
constexpr double kPi = 3.14159265358979323846;

// Mandelbulber's rotation by Euler angles in degrees (CRotationMatrix::SetRotation2: the matrix
// Rz Ry Rx, so x is turned first, then y, then z).
inline V rotate(const V& deg, const V& v) {
  const double a = deg.x * kPi / 180, b = deg.y * kPi / 180, g = deg.z * kPi / 180;
  const V x{v.x, std::cos(a) * v.y - std::sin(a) * v.z, std::sin(a) * v.y + std::cos(a) * v.z};
  const V y{std::cos(b) * x.x + std::sin(b) * x.z, x.y, -std::sin(b) * x.x + std::cos(b) * x.z};
  return {std::cos(g) * y.x - std::sin(g) * y.y, std::sin(g) * y.x + std::cos(g) * y.y, y.z};
}

// A step's keys, as the parser would hand them to encode().
class Args : public rm::mbf::StepArgs {
 public:
  std::map<std::string, double> num;
  std::map<std::string, V> vec;
  float number(const char* key, float def, float, float) override {
    auto it = num.find(key);
    return it == num.end() ? def : static_cast<float>(take(it));
  }
  int integer(const char* key, int def, int, int) override {
    auto it = num.find(key);
    return it == num.end() ? def : static_cast<int>(take(it));
  }
  bool flag(const char* key, bool def) override {
    auto it = num.find(key);
    return it == num.end() ? def : take(it) != 0.0;
  }
  Vec3f vec3(const char* key, Vec3f def) override {
    auto it = vec.find(key);
    if (it == vec.end()) return def;
    used_.push_back(key);
    return Vec3f(static_cast<float>(it->second.x), static_cast<float>(it->second.y),
                 static_cast<float>(it->second.z));
  }
  [[noreturn]] void fail(const std::string& what) override { throw std::runtime_error(what); }
  // Every key given was read.
  void expectAllUsed() const {
    for (const auto& k : num) EXPECT_TRUE(used(k.first)) << k.first << " not read";
    for (const auto& k : vec) EXPECT_TRUE(used(k.first)) << k.first << " not read";
  }
  double n(const std::string& k, double def) const {
    auto it = num.find(k);
    return it == num.end() ? def : it->second;
  }
  V v(const std::string& k, V def) const {
    auto it = vec.find(k);
    return it == vec.end() ? def : it->second;
  }

 private:
  double take(std::map<std::string, double>::iterator it) {
    used_.push_back(it->first);
    return it->second;
  }
  bool used(const std::string& k) const {
    for (const auto& u : used_)
      if (u == k) return true;
    return false;
  }
  std::vector<std::string> used_;
};

// The values a transcription works on: z, dr, c and the iteration i.
struct Orbit {
  V z;
  double dr;
};
using Ref = std::function<void(const Args&, V& z, double& dr, const V& c, int i)>;

template <class S>
inline std::vector<float> encoded(Args& a) {
  std::vector<float> q(S::kFloats, 0.0f);
  S::encode(a, q.data());
  a.expectAllUsed();
  return q;
}

inline float f32(double v) { return static_cast<float>(v); }

// Step S with keys a at random points of the box [-box, box]^3 (and c the point itself),
// against the transcription: z and dr within float tolerance of it, where the transcription
// is continuous about the point (points within a rounding of a fold's edge are skipped); and
// the packet lanes the same as the scalar ones, bit for bit.
template <class S>
inline void expectMatches(Args a, const Ref& ref, double box, std::vector<int> its = {0, 1, 3},
                          double dr0 = 1.5, double jitter = 2e-6) {
  static_assert(S::kFloats <= rm::mbf::kMaxStepFloats);
  const std::vector<float> q = encoded<S>(a);
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> u(-box, box);
  int compared = 0, total = 0, failures = 0;
  for (int n = 0; n < 400; ++n) {
    const V p{f32(u(rng)), f32(u(rng)), f32(u(rng))};
    for (int i : its) {
      ++total;
      rm::Vec3<float> z(f32(p.x), f32(p.y), f32(p.z));
      const rm::Vec3<float> c = z;
      float w = 0.0f, dr = f32(dr0);
      S::template apply<false>(q.data(), z, w, dr, c, i);
      V zd = p;
      double drd = dr0;
      ref(a, zd, drd, p, i);
      const double scale = std::max(1.0, zd.len());
      const double tol = 2e-4 * scale, dtol = 2e-4 * std::max(1.0, std::fabs(drd));
      // Continuity: the transcription at points a few roundings away.
      bool smooth = std::isfinite(zd.len()) && std::isfinite(drd);
      for (int j = 0; j < 6 && smooth; ++j) {
        const double e = jitter * std::max(1.0, p.len());
        const V pj = p + V{j == 0   ? e
                           : j == 1 ? -e
                                    : 0,
                           j == 2   ? e
                           : j == 3 ? -e
                                    : 0,
                           j == 4   ? e
                           : j == 5 ? -e
                                    : 0};
        V zj = pj;
        double dj = dr0;
        ref(a, zj, dj, pj, i);
        smooth = (zj - zd).len() < 0.1 * tol && std::fabs(dj - drd) < 0.1 * dtol;
      }
      if (!smooth) continue;
      ++compared;
      const double err = (V{z.x, z.y, z.z} - zd).len();
      if (err > tol || std::fabs(dr - drd) > dtol) {
        if (++failures <= 5)
          ADD_FAILURE() << S::kName << " at (" << p.x << ", " << p.y << ", " << p.z << "), i " << i
                        << ": z (" << z.x << ", " << z.y << ", " << z.z << ") dr " << dr
                        << ", expected (" << zd.x << ", " << zd.y << ", " << zd.z << ") dr " << drd;
      }
    }
  }
  EXPECT_GT(compared, total * 7 / 10) << S::kName << ": too few points compared";
  // Packets against scalars.
  constexpr int kW = rm::kPackWidth;
  alignas(64) float px[kW], py[kW], pz[kW];
  for (int round = 0; round < 20; ++round) {
    for (int l = 0; l < kW; ++l) px[l] = f32(u(rng)), py[l] = f32(u(rng)), pz[l] = f32(u(rng));
    for (int i : its) {
      using P = rm::FloatPack;
      rm::Vec3<P> z(P::load_aligned(px), P::load_aligned(py), P::load_aligned(pz));
      const rm::Vec3<P> c = z;
      P w(0.0f), dr(f32(dr0));
      S::template apply<false>(q.data(), z, w, dr, c, i);
      alignas(64) float ox[kW], oy[kW], oz[kW], od[kW];
      z.x.store_aligned(ox), z.y.store_aligned(oy), z.z.store_aligned(oz), dr.store_aligned(od);
      for (int l = 0; l < kW; ++l) {
        rm::Vec3<float> zs(px[l], py[l], pz[l]);
        const rm::Vec3<float> cs = zs;
        float ws = 0.0f, ds = f32(dr0);
        S::template apply<false>(q.data(), zs, ws, ds, cs, i);
        const auto same = [](float a, float b) { return a == b || (a != a && b != b); };
        ASSERT_TRUE(same(ox[l], zs.x) && same(oy[l], zs.y) && same(oz[l], zs.z) && same(od[l], ds))
            << S::kName << ": packet lane " << l << " differs from the scalar";
      }
    }
  }
}

// --- Transcriptions (from Mandelbulber 2.20's iteration functions) --------------------------

inline double tgladD(double v, double l) { return std::fabs(v + l) - std::fabs(v - l) - v; }
inline double boxFoldD(double v, double lim, double val) {
  return std::fabs(v) > lim ? sgn(v) * val - v : v;
}
// PseudoKleinian's fold: the clamp as Mandelbulber's ifs, then 2 t - z, the inversion.
inline void kleinianD(V& z, double& dr, const V& size, double minR, double tweak,
                      double pre = 1.0) {
  V t = z;
  const double s[3] = {size.x, size.y, size.z};
  double* tv[3] = {&t.x, &t.y, &t.z};
  const double zv[3] = {z.x, z.y, z.z};
  for (int k = 0; k < 3; ++k) {
    if (zv[k] > s[k]) *tv[k] = s[k];
    if (zv[k] < -s[k]) *tv[k] = -s[k];
  }
  z = z * pre;
  z = t * 2.0 - z;
  const double k = std::max(minR / z.dot(z), 1.0);
  z = z * k;
  dr *= k + tweak;
}
inline void kleinianOutsideD(V& z, double& dr, const V& s, double minR, double tweak) {
  double* zv[3] = {&z.x, &z.y, &z.z};
  const double c[3] = {s.x, s.y, s.z};
  for (int k = 0; k < 3; ++k) {
    if (*zv[k] > c[k]) *zv[k] = c[k] * 2.0 - *zv[k];
    if (*zv[k] < -c[k]) *zv[k] = -c[k] * 2.0 - *zv[k];
  }
  const double k = std::max(minR / z.dot(z), 1.0);
  z = z * k;
  dr *= k + tweak;
}
inline void prismD(V& z, const V& gap, double scale) {
  const double s34 = std::sqrt(0.75), s3 = std::sqrt(3.0);
  z.y = std::fabs(z.y);
  z.z = std::fabs(z.z);
  const double t = std::max(0.0, (z.x * -s34 + z.y * 0.5) * scale);
  z.x -= t * -s3;
  z.y = std::fabs(z.y - t);
  if (z.y > z.z) std::swap(z.y, z.z);
  z = z - gap * V{s34, 1.5, 1.5};
  if (z.z > z.x) std::swap(z.z, z.x);
  if (z.x > 0.0) {
    z.y = std::max(0.0, z.y);
    z.z = std::max(0.0, z.z);
  }
}
inline bool in(const Args& a, const std::string& name, bool on, int i, int start, int stop) {
  if (a.n(name, on) == 0.0) return false;
  return i >= a.n(name + "_start", start) && i < a.n(name + "_stop", stop);
}

inline void sphereFoldD(V& z, double& dr, double minR2, double maxR2, const V& o) {
  const double rr = z.dot(z);
  z = z + o;
  if (rr < minR2) {
    z = z * (maxR2 / minR2);
    dr *= maxR2 / minR2;
  } else if (rr < maxR2) {
    z = z * (maxR2 / rr);
    dr *= maxR2 / rr;
  }
  z = z - o;
}

inline V reorderD(const V& v, int o) {
  switch (o) {
    case 1:
      return {v.x, v.z, v.y};
    case 2:
      return {v.y, v.x, v.z};
    case 3:
      return {v.y, v.z, v.x};
    case 4:
      return {v.z, v.x, v.y};
    case 5:
      return {v.z, v.y, v.x};
    default:
      return v;
  }
}
inline double softenD(double v, double lim, double s) {
  const double len = 2 * lim, ts = 1 / len;
  double add = 0;
  if (std::fabs(v) < lim) add = v * v * ts;
  if (std::fabs(v) > lim && std::fabs(v) < len)
    add = (len - std::fabs(v)) * (len - std::fabs(v)) * ts;
  return v - sgn(v) * add * s;
}
// aux.actualScaleA at iteration i, the update run at every earlier iteration in both windows.
inline double scaleVaryD(const Args& a, int i, int sStart, int sStop) {
  double s = 0;
  if (a.n("scale_vary_amount", 0) == 0) return 0;
  for (int j = 0; j < i; ++j) {
    if (!(j >= a.n("scale_start", sStart) && j < a.n("scale_stop", sStop))) continue;
    if (!in(a, "scale_vary", false, j, 0, 250)) continue;
    const double vary = a.n("scale_vary_amount", 0) * (std::fabs(s) - a.n("scale_vary_base", 1));
    s = a.n("scale_vary_negate", 0) != 0 ? -vary : s - vary;
  }
  return s;
}

// The Menger fold inside some formulas, on an already folded |z| (Mandelbulber's swaps).
inline void mengerD(V& z, double s, const V& m, bool zAbove1) {
  if (z.x - z.y < 0.0) std::swap(z.y, z.x);
  if (z.x - z.z < 0.0) std::swap(z.z, z.x);
  if (z.y - z.z < 0.0) std::swap(z.z, z.y);
  z = z * s;
  z.x -= 2.0 * m.x;
  z.y -= 2.0 * m.y;
  if (!zAbove1 || z.z > 1.0) z.z -= 2.0 * m.z;
}

}  // namespace rm::mbcheck
