// Mandelbulber formula steps, batch B continued: Bristorbrot, the Benesi formulas, Riemann
// sphere, Msltoe donut, quaternion 4D, Mandelbulb Kali multi, Menger smooth and the transforms,
// each step's apply() against a double transcription of Mandelbulber 2.20's iteration function
// (mandelbulber_step_check.h).
#include <cmath>
#include <random>
#include <vector>

#include "mandelbulber_step_check.h"

namespace {

using namespace rm::mbcheck;

void bristorbrotRef(const Args&, V& z, double& dr, const V&, int) {
  dr = dr * 2.0 * z.len();
  z = V{z.x * z.x - z.y * z.y - z.z * z.z, z.y * (2.0 * z.x - z.z), z.z * (2.0 * z.x + z.y)};
}

void benesiRef2(const Args&, V& z, double& dr, const V& c, int) {
  dr = dr * 2.0 * z.len();
  double r1 = z.y * z.y + z.z * z.z;
  const double nx = (c.x < 0.0 || z.x < std::sqrt(r1)) ? z.x * z.x - r1 : -z.x * z.x + r1;
  r1 = -1.0 / std::sqrt(r1) * 2.0 * std::fabs(z.x);
  z = V{nx, r1 * (z.y * z.y - z.z * z.z), r1 * 2.0 * z.y * z.z};
}

void pineTreeRef(const Args& a, V& z, double& dr, const V& p, int) {
  const V c = p * a.v("scale", {1, 0, 0});
  const V zz = z * z;
  dr = std::sqrt(zz.x + zz.y + zz.z) * dr * 2.0 + 1.0;
  double t = 1.0;
  if (zz.y + zz.z > 0.0) t = 2.0 * z.x / std::sqrt(zz.y + zz.z);
  const double oz = z.z;
  z = V{zz.x - zz.y - zz.z, 2.0 * t * z.y * oz, t * (zz.y - zz.z)};
  z.x += c.x;
  z.z += c.y;
  z.y += c.z;
  const double beta = a.n("angle", 0) * kPi / 180;
  if (beta != 0) {
    const double y = z.y;
    z.y = z.y * std::cos(beta) + z.z * std::sin(beta);
    z.z = y * -std::sin(beta) + z.z * std::cos(beta);
  }
}

TEST(MandelbulberStepsB, Bristorbrot) {
  expectMatches<rm::mbf::Bristorbrot>(Args{}, bristorbrotRef, 1.5);
}
TEST(MandelbulberStepsB, Benesi) { expectMatches<rm::mbf::Benesi>(Args{}, benesiRef2, 1.5); }
TEST(MandelbulberStepsB, BenesiPineTree) {
  expectMatches<rm::mbf::BenesiPineTree>(Args{}, pineTreeRef, 1.5);
  Args a;
  a.num = {{"angle", 30}};
  a.vec = {{"scale", {1, 0.5, -0.3}}};
  expectMatches<rm::mbf::BenesiPineTree>(a, pineTreeRef, 1.5);
}

void riemannRef(const Args& a, V& z, double& dr, const V&, int) {
  const double r = z.len(), s = a.n("scale", 1);
  z = z * (s / r);
  const double q = 1.0 / (1.0 - z.z);
  V t{z.x * q, z.y * q, 0};
  t.z = (r - 1.5) * (1.0 + t.x * t.x + t.y * t.y);
  if (a.n("rotate", 0) != 0) t = rotate(a.v("rotation", {}), t);
  t.x = t.x - std::floor(t.x + 0.5);
  t.y = t.y - std::floor(t.y + 0.5);
  z = t * a.v("multiplier", {4, 4, 1}) + a.v("offset", {});
  if (a.n("derivative", 1) != 0) {
    dr *= 4.0 * s * z.len() / r;
    dr = dr * a.n("de_scale", 1) + a.n("de_offset", 1);
  }
}

TEST(MandelbulberStepsB, RiemannSphereMsltoeV1) {
  expectMatches<rm::mbf::RiemannSphereMsltoeV1>(Args{}, riemannRef, 1.5);
  Args a;
  a.num = {{"scale", 1.3}, {"rotate", 1}, {"de_scale", 0.8}, {"de_offset", 0.5}};
  a.vec = {{"rotation", {10, 20, 30}}, {"multiplier", {3, 4, 1.5}}, {"offset", {0.1, 0, 0.2}}};
  expectMatches<rm::mbf::RiemannSphereMsltoeV1>(a, riemannRef, 1.5);
}

void donutRef(const Args& a, V& z, double&, const V&, int) {
  const double rr = a.n("ring_radius", 1), th = a.n("ring_thickness", 0.1);
  const double n = 2 * kPi / a.n("number", 9), f = a.n("factor", 3);
  const double R = std::sqrt(z.x * z.x + z.y * z.y), R2 = rr - R;
  const double t = R2 * R2 + z.z * z.z - th * th;
  const double theta2 = n * std::round(std::atan2(z.y, z.x) / n);
  if (t > 0.03) {
    const double c1 = std::cos(theta2), s1 = std::sin(theta2);
    const double x1 = c1 * z.x + s1 * z.y - rr, y1 = -s1 * z.x + c1 * z.y;
    z = V{f * x1, f * z.z, f * y1};
  } else {
    z = z * (1.0 / t);
  }
}

TEST(MandelbulberStepsB, MsltoeDonut) {
  expectMatches<rm::mbf::MsltoeDonut>(Args{}, donutRef, 1.5);
  Args a;
  a.num = {{"ring_radius", 1.2}, {"ring_thickness", 0.3}, {"number", 5}, {"factor", 2.5}};
  expectMatches<rm::mbf::MsltoeDonut>(a, donutRef, 1.5);
}

void kaliMultiRef(const Args& a, V& z, double& dr, const V& c, int) {
  if (a.n("abs_x", 0) != 0) z.x = std::fabs(z.x);
  if (a.n("abs_y", 0) != 0) z.y = std::fabs(z.y);
  if (a.n("abs_z", 0) != 0) z.z = std::fabs(z.z);
  const double deg = kPi / 180, r = z.len(), n = a.n("power", 8);
  const int order = static_cast<int>(a.n("order", 0));
  const int order2 = static_cast<int>(a.n("order2", -1));
  double th = a.n("beta_offset", 0) * deg, ph = a.n("alpha_offset", 0) * deg;
  V v = reorderD(z, order);
  th += a.n("asin", 0) != 0 ? std::asin(v.x / r) : std::acos(v.x / r);
  ph += a.n("atan2", 0) != 0 ? std::atan2(v.y, v.z) : std::atan(v.y / v.z);
  th *= n * a.n("theta_scale", 1);
  if (a.n("sine_first", 0) != 0)
    z = V{std::cos(th) * std::sin(ph), std::cos(ph) * std::cos(th), std::sin(th)} * r;
  else
    z = V{std::sin(th) * std::cos(ph), std::sin(ph) * std::sin(th), std::cos(th)} * r;
  const bool second = order2 >= 0;
  v = reorderD(z, second ? order2 : order);
  const bool asin2 = second ? a.n("asin2", 0) != 0 : a.n("asin", 0) != 0;
  const bool atan22 = second ? a.n("atan2_2", 0) != 0 : a.n("atan2", 0) != 0;
  const double b2 = a.n("beta_offset2", 0) * deg;
  if (asin2)
    th += std::asin(v.x / r) + b2;
  else
    th = std::acos(v.x / r) + b2;
  ph += atan22 ? std::atan2(v.y, v.z) : std::atan(v.y / v.z);
  ph *= n * a.n("phi_scale", 1) * 0.5;
  const double zp = std::pow(r, n);
  if (a.n("sine", 0) != 0)
    z = V{std::cos(th) * std::sin(ph), std::cos(ph) * std::cos(th), std::sin(th)} * zp;
  else
    z = V{std::sin(th) * std::cos(ph), std::sin(ph) * std::sin(th), std::cos(th)} * zp;
  dr = std::pow(r, n - a.n("de_power_offset", 1)) * dr * n * a.n("de_scale", 1) +
       a.n("de_offset", 1);
  if (a.n("add_c", 0) != 0)
    z = z + reorderD(c, static_cast<int>(a.n("add_c_order", 0))) * a.v("add_c_scale", {1, 1, 1});
}

TEST(MandelbulberStepsB, MandelbulbKaliMulti) {
  expectMatches<rm::mbf::MandelbulbKaliMulti>(Args{}, kaliMultiRef, 1.2, {0}, 1.5, 2e-7);
  Args a;
  a.num = {{"abs_y", 1},        {"order", 2},       {"order2", 4},        {"asin", 1},
           {"atan2", 0},        {"asin2", 0},       {"atan2_2", 1},       {"beta_offset", 10},
           {"alpha_offset", 5}, {"power", 3},       {"theta_scale", 1.1}, {"phi_scale", 0.9},
           {"sine_first", 1},   {"sine", 1},        {"beta_offset2", 4},  {"de_power_offset", 0.9},
           {"de_scale", 1.1},   {"de_offset", 0.5}, {"add_c", 1},         {"add_c_order", 5}};
  a.vec = {{"add_c_scale", {1, 0.5, 1}}};
  expectMatches<rm::mbf::MandelbulbKaliMulti>(a, kaliMultiRef, 1.2, {0}, 1.5, 2e-7);
  a.num.erase("order2");
  expectMatches<rm::mbf::MandelbulbKaliMulti>(a, kaliMultiRef, 1.2, {0}, 1.5, 2e-7);
}

void mengerSmoothRef(const Args& a, V& z, double& dr, const V&, int i) {
  const double s3 = a.n("scale", 3), sc1 = s3 - 1.0, sc2 = sc1 / s3, S = a.n("smoothing", 0.005);
  const V C = a.v("offset", {1, 1, 0.5});
  z = V{std::sqrt(z.x * z.x + S), std::sqrt(z.y * z.y + S), std::sqrt(z.z * z.z + S)};
  const auto soft = [&](double& p, double& q) {
    double t = p - q;
    t = 0.5 * (t - std::sqrt(t * t + S));
    p -= t;
    q += t;
  };
  soft(z.x, z.y);
  soft(z.x, z.z);
  soft(z.y, z.z);
  z.z = z.z - C.z * sc2;
  z.z = -std::sqrt(z.z * z.z + S);
  z.z = z.z + C.z * sc2;
  z = V{s3 * z.x - C.x * sc1, s3 * z.y - C.y * sc1, s3 * z.z};
  dr *= s3;
  if (in(a, "rotate", false, i, 0, 250)) z = rotate(a.v("rotation", {}), z);
  if (a.n("mix", 0) != 0) {
    const V za = i == a.n("mix_iteration_a", 0) ? z : V{};
    const V zb = i == a.n("mix_iteration_b", 0) ? z : V{};
    z = z * a.n("mix_scale", 1) + za * a.n("mix_a", 0) + zb * a.n("mix_b", 0);
    dr *= a.n("mix_scale", 1);
  }
}

TEST(MandelbulberStepsB, MengerSmooth) {
  expectMatches<rm::mbf::MengerSmooth>(Args{}, mengerSmoothRef, 1.5);
  Args a;
  a.num = {{"scale", 2.8}, {"smoothing", 0.02},    {"rotate", 1},
           {"mix", 1},     {"mix_scale", 0.9},     {"mix_iteration_a", 1},
           {"mix_a", 0.2}, {"mix_iteration_b", 3}, {"mix_b", -0.1}};
  a.vec = {{"offset", {1, 0.9, 0.6}}, {"rotation", {5, 10, 15}}};
  expectMatches<rm::mbf::MengerSmooth>(a, mengerSmoothRef, 1.5);
}

// Quaternion 4D runs with the fourth component: its own check.
TEST(MandelbulberStepsB, Quaternion4d) {
  Args a;
  a.num = {{"multiplier_w", 1.5}, {"offset_w", 0.1}, {"rotate", 1}};
  a.vec = {{"multiplier", {1, 2, 1.8}},
           {"offset", {0.1, -0.2, 0}},
           {"rotation44a", {10, 20, 30}},
           {"rotation44b", {-15, 25, 35}}};
  std::vector<Args> cases = {Args{}, a};
  for (Args& c : cases) {
    const Args* args = &c;
    const std::vector<float> q = encoded<rm::mbf::Quaternion4d>(c);
    std::mt19937 rng(77);
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    for (int n = 0; n < 300; ++n) {
      const double p[4] = {f32(u(rng)), f32(u(rng)), f32(u(rng)), f32(u(rng))};
      rm::Vec3<float> z(f32(p[0]), f32(p[1]), f32(p[2]));
      float w = f32(p[3]), dr = 1.5f;
      rm::mbf::Quaternion4d::apply<true>(q.data(), z, w, dr, z, 0);
      // Transcription.
      const V m = args->v("multiplier", {1, 2, 2}), o = args->v("offset", {});
      double d = 1.5 * 2.0 * std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2] + p[3] * p[3]);
      double r[4] = {(p[0] * p[0] - p[1] * p[1] - p[2] * p[2] - p[3] * p[3]) * m.x + o.x,
                     p[0] * p[1] * m.y + o.y, p[0] * p[2] * m.z + o.z,
                     p[3] * args->n("multiplier_w", 0) + args->n("offset_w", 0)};
      if (args->n("rotate", 0) != 0) {
        const V ra = args->v("rotation44a", {}), rb = args->v("rotation44b", {});
        const double ang[6] = {ra.x, ra.y, ra.z, rb.x, rb.y, rb.z};
        const int planes[6][2] = {{0, 1}, {1, 2}, {0, 2}, {0, 3}, {1, 3}, {2, 3}};
        for (int k = 0; k < 6; ++k) {
          if (ang[k] == 0) continue;
          const double t = ang[k] * kPi / 180, x = r[planes[k][0]], y = r[planes[k][1]];
          r[planes[k][0]] = x * std::cos(t) + y * std::sin(t);
          r[planes[k][1]] = x * -std::sin(t) + y * std::cos(t);
        }
      }
      const double got[4] = {z.x, z.y, z.z, w};
      for (int k = 0; k < 4; ++k) EXPECT_NEAR(got[k], r[k], 2e-5 * std::max(1.0, std::fabs(r[k])));
      EXPECT_NEAR(dr, d, 2e-5 * d);
    }
  }
}

void sphericalInvRef(const Args& a, V& z, double& dr, const V&, int) {
  const V o = a.v("offset", {});
  const double s = a.n("scale", 1);
  z = z + o;
  z = z * s;
  dr = dr * std::fabs(s) + 1.0;
  if (a.n("conditional", 0) == 0) {
    const double inv = 1.0 / z.dot(z);
    z = z * inv;
    dr *= inv;
  } else {
    const double rr = z.dot(z), mn = a.n("min_r2", 0);
    z = z + o;
    if (rr < a.n("fixed_r2", 1)) {
      double mode = 0.0;
      if (a.n("mode", 0) == 1 && rr < mn) mode = mn;
      if (a.n("mode", 0) == 2 && rr < mn) mode = 2.0 * mn - rr;
      mode = 1.0 / mode;
      z = z * mode;
      dr *= std::fabs(mode);
    }
  }
  z = z - (o + a.v("add", {}));
  dr = dr * a.n("de_scale", 1) + a.n("de_offset", 0);
}

TEST(MandelbulberStepsB, SphericalInvert) {
  expectMatches<rm::mbf::SphericalInvert>(Args{}, sphericalInvRef, 2.0);
  Args a;
  a.num = {{"scale", 1.2}, {"conditional", 1}, {"fixed_r2", 2.5}, {"min_r2", 3.0},
           {"mode", 2},    {"de_scale", 0.9},  {"de_offset", 0.1}};
  a.vec = {{"offset", {0.1, 0.2, 0}}, {"add", {0, 0.1, 0.3}}};
  expectMatches<rm::mbf::SphericalInvert>(a, sphericalInvRef, 1.0);
  a.num["mode"] = 1;
  expectMatches<rm::mbf::SphericalInvert>(a, sphericalInvRef, 1.0);
}

void sinCosMaxRef(const Args& a, V& z, double& dr, const V&, int) {
  const V old = z, pa = a.v("sin_period", {1, 1, 1}), pb = a.v("cos_period", {1, 1, 1});
  const double o[3] = {old.x, old.y, old.z}, A[3] = {pa.x, pa.y, pa.z}, B[3] = {pb.x, pb.y, pb.z};
  const char* axes[3] = {"x", "y", "z"};
  double m[3] = {old.x, old.y, old.z};
  for (int k = 0; k < 3; ++k) {
    if (a.n(axes[k], k == 0) == 0) continue;
    const double sn = std::sin(o[k] * 2 * kPi / A[k]) * a.n("sin_scale", 1);
    const double cs = std::cos(o[k] * 2 * kPi / B[k]) * a.n("cos_scale", 1);
    m[k] = std::max(std::max(sn, cs), sn * cs * a.n("product_scale", 1));
    if (a.n("divide", 0) != 0) m[k] /= std::fabs(o[k]) + 1.0;
  }
  const double s = a.n("scale", 1);
  V r = V{m[0], m[1], m[2]} * s;
  dr *= std::fabs(s);
  switch (static_cast<int>(a.n("combine", 0))) {
    case 1:
      r = r + old;
      break;
    case 2:
      r = r * old;
      break;
    case 3:
      r = r + vabs(old);
      break;
    case 4:
      r = r * vabs(old);
      break;
    default:
      break;
  }
  z = r;
  dr = dr * a.n("de_scale", 1) + a.n("de_offset", 0);
}

TEST(MandelbulberStepsB, SinCosMax) {
  expectMatches<rm::mbf::SinCosMax>(Args{}, sinCosMaxRef, 2.0);
  Args a;
  a.num = {{"y", 1},
           {"z", 1},
           {"sin_scale", 1.2},
           {"cos_scale", 0.8},
           {"product_scale", 1.5},
           {"divide", 1},
           {"scale", -1.3},
           {"combine", 3},
           {"de_scale", 1.1},
           {"de_offset", 0.2}};
  a.vec = {{"sin_period", {1.5, 2, 0.8}}, {"cos_period", {1, 1.2, 2.5}}};
  expectMatches<rm::mbf::SinCosMax>(a, sinCosMaxRef, 2.0);
  a.num["combine"] = 2;
  expectMatches<rm::mbf::SinCosMax>(a, sinCosMaxRef, 2.0);
}

void surfFoldMultiRef(const Args& a, V& z, double& dr, const V&, int) {
  const V l = a.v("limit", {1, 1, 1});
  double* v[2] = {&z.x, &z.y};
  const double lim[2] = {l.x, l.y}, val = a.n("value", 2), outer = a.n("outer", 2);
  if (a.n("tglad", 1) != 0)
    for (int k = 0; k < 2; ++k) *v[k] = tgladD(*v[k], lim[k]);
  if (a.n("fold", 0) != 0)
    for (int k = 0; k < 2; ++k) *v[k] = lim[k] - std::fabs(std::fabs(*v[k]) - lim[k]);
  if (a.n("abs", 0) != 0)
    for (int k = 0; k < 2; ++k) *v[k] = std::fabs(*v[k] + lim[k]);
  if (a.n("box", 0) != 0)
    for (int k = 0; k < 2; ++k) {
      if (*v[k] > lim[k])
        *v[k] = val - *v[k];
      else if (*v[k] < -lim[k])
        *v[k] = -val - *v[k];
    }
  if (a.n("double", 0) != 0)
    for (int k = 0; k < 2; ++k)
      *v[k] = outer - std::fabs(std::fabs(*v[k] + lim[k]) - outer) - lim[k];
  dr = dr * a.n("de_scale", 1) + a.n("de_offset", 0);
}

TEST(MandelbulberStepsB, SurfFoldMulti) {
  expectMatches<rm::mbf::SurfFoldMulti>(Args{}, surfFoldMultiRef, 3.0);
  Args a;
  a.num = {{"fold", 1},    {"abs", 1},     {"box", 1},        {"double", 1},
           {"value", 1.7}, {"outer", 1.5}, {"de_scale", 1.2}, {"de_offset", 0.3}};
  a.vec = {{"limit", {0.8, 1.1, 1}}};
  expectMatches<rm::mbf::SurfFoldMulti>(a, surfFoldMultiRef, 3.0);
}

void rotationVaryRef(const Args& a, V& z, double&, const V&, int i) {
  V t = a.v("rotation", {});
  const int start = static_cast<int>(a.n("start", 250)), stop = static_cast<int>(a.n("stop", 250));
  const int range = stop - start;
  if (i >= start && range != 0)
    t = t + a.v("vary", {}) * (i < stop ? double(i - start) / range : 1.0);
  const auto around = [](const V& axis, const V& v, double ang) {
    const V cr{axis.y * v.z - axis.z * v.y, axis.z * v.x - axis.x * v.z,
               axis.x * v.y - axis.y * v.x};
    return v * std::cos(ang) + cr * std::sin(ang) + axis * (axis.dot(v) * (1 - std::cos(ang)));
  };
  z = around({1, 0, 0}, z, t.x * kPi / 180);
  z = around({0, 1, 0}, z, t.y * kPi / 180);
  z = around({0, 0, 1}, z, t.z * kPi / 180);
}

TEST(MandelbulberStepsB, RotationVary) {
  Args a;
  a.num = {{"start", 1}, {"stop", 4}};
  a.vec = {{"rotation", {10, 20, -30}}, {"vary", {30, -60, 90}}};
  expectMatches<rm::mbf::RotationVary>(a, rotationVaryRef, 2.0, {0, 1, 2, 5});
}

void boxFoldValueRef(const Args& a, V& z, double&, const V&, int) {
  const double l = a.n("limit", 1), v = a.n("value", 2), s = a.n("z_scale", 1);
  z = V{boxFoldD(z.x, l, v), boxFoldD(z.y, l, v), boxFoldD(z.z, l * s, v * s)};
}

void absAddTgladRef(const Args& a, V& z, double&, const V&, int i) {
  const V l = a.v("limit", {});
  z = V{tgladD(z.x, l.x), tgladD(z.y, l.y), tgladD(z.z, l.z)};
  if (in(a, "soften", false, i, 0, 250)) {
    const V s = a.v("soften_scale", {});
    z = V{softenD(z.x, l.x, s.x), softenD(z.y, l.y, s.y), softenD(z.z, l.z, s.z)};
  }
}

TEST(MandelbulberStepsB, BoxFoldValueAndAbsAddTgladFold) {
  Args a;
  a.num = {{"limit", 0.9}, {"value", 1.6}, {"z_scale", 1.3}};
  expectMatches<rm::mbf::BoxFoldValue>(a, boxFoldValueRef, 3.0);
  Args b;
  b.num = {{"soften", 1}, {"soften_start", 1}};
  b.vec = {{"limit", {1, 0.7, 1.2}}, {"soften_scale", {0.3, 0.6, 0.2}}};
  expectMatches<rm::mbf::AbsAddTgladFold>(b, absAddTgladRef, 3.0);
}

}  // namespace
