// Mandelbulber's formulas as iteration-program steps (src/sdf/fractals/mandelbulber/): each
// step's apply() against a double-precision transcription of the formula written here from its
// mathematics (Mandelbulber 2.20's iteration functions), on random orbits; the steps that are
// built-in fractals too against those; and the steps' keys through the scene parser.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "scene/scene.h"
#include "sdf/evaluate.h"
#include "sdf/fractals/mandelbulber/steps.h"

namespace {

using rm::Vec3f;
namespace mbf = rm::mbf;

// --- The steps' keys without the parser: a map of values, the rest their defaults.

class Keys : public mbf::StepArgs {
 public:
  std::map<std::string, double> numbers;
  std::map<std::string, Vec3f> vectors;
  std::map<std::string, bool> flags;
  float number(const char* key, float def, float, float) override {
    auto it = numbers.find(key);
    return it == numbers.end() ? def : static_cast<float>(it->second);
  }
  int integer(const char* key, int def, int, int) override {
    auto it = numbers.find(key);
    return it == numbers.end() ? def : static_cast<int>(it->second);
  }
  Vec3f vec3(const char* key, Vec3f def) override {
    auto it = vectors.find(key);
    return it == vectors.end() ? def : it->second;
  }
  bool flag(const char* key, bool def) override {
    auto it = flags.find(key);
    return it == flags.end() ? def : it->second;
  }
  [[noreturn]] void fail(const std::string& what) override { throw std::runtime_error(what); }
};

template <class S>
std::vector<float> encoded(Keys k) {
  std::vector<float> q(static_cast<size_t>(std::max(S::kFloats, 1)), 0.0f);
  S::encode(k, q.data());
  return q;
}

// --- Double-precision orbits.

struct D4 {
  double x = 0, y = 0, z = 0, w = 0;
};
struct Orbit {
  D4 z;
  double dr = 1;
};

double len4(const D4& v) { return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z + v.w * v.w); }
double f32(double v) { return static_cast<double>(static_cast<float>(v)); }
double rad(double degrees) { return degrees * M_PI / 180.0; }

// Mandelbulber's rotation matrix of Euler angles (degrees): RotateZ, then RotateY, then RotateX
// multiplied on the right, so M v = Rz (Ry (Rx v)). Its fourth component is left alone.
D4 rotated(D4 v, double ax, double ay, double az) {
  const double cx = std::cos(rad(ax)), sx = std::sin(rad(ax));
  const double cy = std::cos(rad(ay)), sy = std::sin(rad(ay));
  const double cz = std::cos(rad(az)), sz = std::sin(rad(az));
  D4 a = v;
  a.y = cx * v.y - sx * v.z, a.z = sx * v.y + cx * v.z;
  D4 b = a;
  b.x = cy * a.x + sy * a.z, b.z = -sy * a.x + cy * a.z;
  D4 c = b;
  c.x = cz * b.x - sz * b.y, c.y = sz * b.x + cz * b.y;
  return c;
}
// Its transpose (the inverse): Rx^-1 (Ry^-1 (Rz^-1 v)).
D4 unrotated(D4 v, double ax, double ay, double az) {
  const double cx = std::cos(rad(ax)), sx = std::sin(rad(ax));
  const double cy = std::cos(rad(ay)), sy = std::sin(rad(ay));
  const double cz = std::cos(rad(az)), sz = std::sin(rad(az));
  D4 c = v;
  c.x = cz * v.x + sz * v.y, c.y = -sz * v.x + cz * v.y;
  D4 b = c;
  b.x = cy * c.x - sy * c.z, b.z = sy * c.x + cy * c.z;
  D4 a = b;
  a.y = cx * b.y + sx * b.z, a.z = -sx * b.y + cx * b.z;
  return a;
}

int sgn(double v) { return (v > 0) - (v < 0); }

// Mandelbulber's sphere fold about an offset, main rotation and scale (MandelboxIteration's
// second half); r2 as the formula measures it.
void sphereScale(Orbit& o, double r2, double scale, double minR, double fixedR, const D4& off,
                 const D4& rot) {
  const double mR2 = minR * minR, fR2 = fixedR * fixedR;
  o.z.x += off.x, o.z.y += off.y, o.z.z += off.z;
  double f = 1;
  if (r2 < mR2)
    f = fR2 / mR2;
  else if (r2 < fR2)
    f = fR2 / r2;
  o.z.x *= f, o.z.y *= f, o.z.z *= f, o.z.w *= f;
  o.dr *= f;
  o.z.x -= off.x, o.z.y -= off.y, o.z.z -= off.z;
  o.z = rotated(o.z, rot.x, rot.y, rot.z);
  o.z.x *= scale, o.z.y *= scale, o.z.z *= scale, o.z.w *= scale;
  o.dr = o.dr * std::fabs(scale) + 1;
}

// --- The comparison: random orbits through apply() (scalar lanes) and the transcription.

struct Case {
  std::string name;
  std::vector<float> q;
  bool w;             // the orbit has a fourth component
  int i = 1;          // the iteration (from 0)
  double half = 2.0;  // the orbits' box
};

template <class S>
void compare(const Case& c, const std::function<void(Orbit&, const D4& p, int i)>& ref,
             int n = 3000) {
  SCOPED_TRACE(c.name);
  std::mt19937 rng(static_cast<uint32_t>(std::hash<std::string>()(c.name)));
  std::uniform_real_distribution<double> u(-c.half, c.half);
  int bad = 0;
  for (int k = 0; k < n; ++k) {
    Orbit o;
    o.z = {f32(u(rng)), f32(u(rng)), f32(u(rng)), c.w ? f32(u(rng)) : 0.0};
    o.dr = f32(std::fabs(u(rng)) + 0.5);
    const D4 p{f32(u(rng)), f32(u(rng)), f32(u(rng)), 0.0};
    rm::Vec3<float> z(static_cast<float>(o.z.x), static_cast<float>(o.z.y),
                      static_cast<float>(o.z.z));
    float w = static_cast<float>(o.z.w), dr = static_cast<float>(o.dr);
    const rm::Vec3<float> pf(static_cast<float>(p.x), static_cast<float>(p.y),
                             static_cast<float>(p.z));
    if (c.w)
      S::template apply<true>(c.q.data(), z, w, dr, pf, c.i);
    else
      S::template apply<false>(c.q.data(), z, w, dr, pf, c.i);
    Orbit r = o;
    ref(r, p, c.i);
    const double size = len4(r.z) + 1e-3;
    const double err =
        std::sqrt((z.x - r.z.x) * (z.x - r.z.x) + (z.y - r.z.y) * (z.y - r.z.y) +
                  (z.z - r.z.z) * (z.z - r.z.z) + (c.w ? (w - r.z.w) * (w - r.z.w) : 0.0));
    const bool ok = err <= 3e-5 * size && std::fabs(dr - r.dr) <= 3e-5 * (std::fabs(r.dr) + 1e-3);
    if (!ok && ++bad <= 3)
      ADD_FAILURE() << "orbit (" << o.z.x << ", " << o.z.y << ", " << o.z.z << ", " << o.z.w
                    << ") dr " << o.dr << ": step (" << z.x << ", " << z.y << ", " << z.z << ", "
                    << w << ") dr " << dr << ", formula (" << r.z.x << ", " << r.z.y << ", "
                    << r.z.z << ", " << r.z.w << ") dr " << r.dr;
  }
  EXPECT_EQ(bad, 0);
}

// --- The formulas, transcribed.

void mengerSponge(Orbit& o, double s) {
  double a[3] = {std::fabs(o.z.x), std::fabs(o.z.y), std::fabs(o.z.z)};
  std::sort(a, a + 3, [](double l, double r) { return l > r; });
  o.z.x = a[0] * s - 2, o.z.y = a[1] * s - 2, o.z.z = a[2] * s;
  if (o.z.z > 1) o.z.z -= 2;
  o.z.w *= s;
  o.dr *= s;
}

TEST(MandelbulberFormulas, MengerSponge) {
  for (double s : {3.0, 2.5}) {
    Keys k;
    k.numbers["scale"] = s;
    const auto q = encoded<mbf::MengerSponge>(k);
    compare<mbf::MengerSponge>({"menger_sponge " + std::to_string(s), q, false},
                               [&](Orbit& o, const D4&, int) { mengerSponge(o, s); });
    compare<mbf::MengerSponge>({"menger_sponge 4D " + std::to_string(s), q, true},
                               [&](Orbit& o, const D4&, int) { mengerSponge(o, s); });
  }
}

TEST(MandelbulberFormulas, KaleidoscopicIfs) {
  struct Plane {
    D4 n, rot;
    double distance, intensity;
  };
  const Plane planes[] = {{{1, 1, 0}, {0, 0, 0}, 0.0, 1.0},
                          {{0.3, -0.6, 0.8}, {20, -10, 35}, 0.2, 0.7},
                          {{0, 0, 2}, {0, 45, 0}, -0.1, 1.3}};
  for (const Plane& pl : planes) {
    Keys k;
    k.vectors["direction"] = Vec3f(float(pl.n.x), float(pl.n.y), float(pl.n.z));
    k.vectors["rotation"] = Vec3f(float(pl.rot.x), float(pl.rot.y), float(pl.rot.z));
    k.numbers["distance"] = pl.distance;
    k.numbers["intensity"] = pl.intensity;
    const auto q = encoded<mbf::IfsFold>(k);
    compare<mbf::IfsFold>(
        {"ifs_fold " + std::to_string(pl.distance), q, false}, [&](Orbit& o, const D4&, int) {
          // IFS rotations are Mandelbulber's SetRotation3: Z by the x angle,
          // Y by y, X by the z angle.
          o.z = rotated(o.z, pl.rot.z, pl.rot.y, pl.rot.x);
          const double l = std::sqrt(pl.n.x * pl.n.x + pl.n.y * pl.n.y + pl.n.z * pl.n.z);
          const D4 n{pl.n.x / l, pl.n.y / l, pl.n.z / l, 0};
          const double d = o.z.x * n.x + o.z.y * n.y + o.z.z * n.z;
          if (d < pl.distance) {
            const double t = 2.0 * (d - pl.distance) * pl.intensity;
            o.z.x -= n.x * t, o.z.y -= n.y * t, o.z.z -= n.z * t;
          }
        });
  }
  struct Tail {
    double scale;
    D4 offset, edge, rot;
    bool menger;
  };
  const Tail tails[] = {{3.0, {1, 1, 1}, {0, 0, 0}, {0, 0, 0}, true},
                        {2.0, {1, 0, 0}, {0.8, 0, 0.5}, {30, 0, -15}, false},
                        {-1.7, {0.5, 0.2, 1}, {0, 1.2, 0}, {0, 12, 0}, true}};
  for (const Tail& t : tails) {
    Keys k;
    k.numbers["scale"] = t.scale;
    k.vectors["offset"] = Vec3f(float(t.offset.x), float(t.offset.y), float(t.offset.z));
    k.vectors["edge"] = Vec3f(float(t.edge.x), float(t.edge.y), float(t.edge.z));
    k.vectors["rotation"] = Vec3f(float(t.rot.x), float(t.rot.y), float(t.rot.z));
    k.flags["menger_sponge_mode"] = t.menger;
    const auto q = encoded<mbf::KaleidoscopicIfs>(k);
    compare<mbf::KaleidoscopicIfs>({"kaleidoscopic_ifs " + std::to_string(t.scale), q, true},
                                   [&](Orbit& o, const D4&, int) {
                                     const D4 off = t.offset;
                                     D4 v{o.z.x - off.x, o.z.y - off.y, o.z.z - off.z, o.z.w};
                                     v = rotated(v, t.rot.z, t.rot.y, t.rot.x);
                                     o.z = {v.x + off.x, v.y + off.y, v.z + off.z, v.w};
                                     if (t.edge.x > 0)
                                       o.z.x = t.edge.x - std::fabs(t.edge.x - o.z.x);
                                     if (t.edge.y > 0)
                                       o.z.y = t.edge.y - std::fabs(t.edge.y - o.z.y);
                                     if (t.edge.z > 0)
                                       o.z.z = t.edge.z - std::fabs(t.edge.z - o.z.z);
                                     const double s = t.scale;
                                     o.z.x *= s, o.z.y *= s, o.z.z *= s, o.z.w *= s;
                                     o.z.x -= off.x * (s - 1), o.z.y -= off.y * (s - 1);
                                     if (!t.menger || o.z.z > 0.5 * off.z * (s - 1))
                                       o.z.z -= off.z * (s - 1);
                                     o.dr *= std::fabs(s);
                                   });
  }
}

// Mandelbulber's Mandelbulb: latitude angle, r with the fourth component.
void latitudeBulb(Orbit& o, double n, double alpha, double beta) {
  const double r = len4(o.z);
  const double th = (std::asin(o.z.z / r) + rad(beta)) * n;
  const double ph = (std::atan2(o.z.y, o.z.x) + rad(alpha)) * n;
  const double rp = std::pow(r, n - 1);
  o.dr = rp * o.dr * n + 1;
  const double rn = rp * r;
  o.z.x = std::cos(th) * std::cos(ph) * rn;
  o.z.y = std::cos(th) * std::sin(ph) * rn;
  o.z.z = std::sin(th) * rn;
}

void xenodreambuie(Orbit& o, double n, double alpha, double beta) {
  const double r = len4(o.z);
  const double rp = std::pow(r, n - 1);
  o.dr = rp * o.dr * n + 1;
  const double rn = rp * r;
  const double th = std::atan2(o.z.y, o.z.x) + rad(beta);
  double ph = std::acos(o.z.z / r) + rad(alpha);
  if (std::fabs(ph) > 0.5 * M_PI) ph = sgn(ph) * M_PI - ph;
  o.z.x = rn * std::cos(th * n) * std::sin(ph * n);
  o.z.y = rn * std::sin(th * n) * std::sin(ph * n);
  o.z.z = rn * std::cos(ph * n);
}

TEST(MandelbulberFormulas, TrigonometricBulbs) {
  struct P {
    double power, alpha, beta;
  };
  for (const P& b : {P{9, 0, 0}, P{8, 0, 0}, P{5.5, 20, -35}, P{3, -90, 10}}) {
    Keys k;
    k.numbers["power"] = b.power;
    k.numbers["alpha_angle_offset"] = b.alpha;
    k.numbers["beta_angle_offset"] = b.beta;
    const std::string at = std::to_string(b.power) + " " + std::to_string(b.alpha);
    for (bool w : {false, true}) {
      compare<mbf::MandelbulbLatitude>(
          {"mandelbulb_latitude " + at, encoded<mbf::MandelbulbLatitude>(k), w, 1, 1.3},
          [&](Orbit& o, const D4&, int) { latitudeBulb(o, b.power, b.alpha, b.beta); });
      compare<mbf::Xenodreambuie>(
          {"xenodreambuie " + at, encoded<mbf::Xenodreambuie>(k), w, 1, 1.3},
          [&](Orbit& o, const D4&, int) { xenodreambuie(o, b.power, b.alpha, b.beta); });
    }
  }
}

void power2(D4& z) {
  const double x2 = z.x * z.x, y2 = z.y * z.y, z2 = z.z * z.z;
  const double t = 1 - z2 / (x2 + y2);
  const D4 n{(x2 - y2) * t, 2 * z.x * z.y * t, -2 * z.z * std::sqrt(x2 + y2), z.w};
  z = n;
}

TEST(MandelbulberFormulas, SquaringFormulas) {
  for (bool w : {false, true}) {
    compare<mbf::MandelbulbPower2>({"mandelbulb_power2", {0.0f}, w}, [](Orbit& o, const D4&, int) {
      o.dr = o.dr * 2 * len4(o.z);
      power2(o.z);
    });
    compare<mbf::Quaternion>({"quaternion", {0.0f}, w}, [](Orbit& o, const D4&, int) {
      o.dr = o.dr * 2 * len4(o.z);
      const D4 z = o.z;
      o.z = {z.x * z.x - z.y * z.y - z.z * z.z, 2 * z.x * z.y, 2 * z.x * z.z, z.w};
    });
  }
  // Makin's hypercomplex square: (x + y i + z j + w k)^2 with i j = k, i^2 = j^2 = -1, k^2 = 1.
  compare<mbf::Hypercomplex>({"hypercomplex", {0.0f}, true}, [](Orbit& o, const D4&, int) {
    o.dr = o.dr * 2 * len4(o.z);
    const D4 z = o.z;
    o.z = {z.x * z.x - z.y * z.y - z.z * z.z - z.w * z.w, 2 * z.x * z.y - 2 * z.w * z.z,
           2 * z.x * z.z - 2 * z.y * z.w, 2 * z.x * z.w - 2 * z.y * z.z};
  });
}

TEST(MandelbulberFormulas, BoxFoldBulbPow2) {
  struct P {
    double fold, zf;
    bool analytic;
  };
  for (const P& b : {P{2, 5, false}, P{1, 1.5, true}, P{0.7, -2, true}}) {
    Keys k;
    k.numbers["folding_factor"] = b.fold;
    k.numbers["z_factor"] = b.zf;
    k.flags["analytic"] = b.analytic;
    k.numbers["analytic_scale"] = 0.8;
    k.numbers["analytic_offset1"] = 0.5;
    k.numbers["analytic_offset2"] = 1.5;
    compare<mbf::BoxFoldBulbPow2>(
        {"box_fold_bulb_pow2 " + std::to_string(b.fold), encoded<mbf::BoxFoldBulbPow2>(k), true, 1,
         3.0},
        [&](Orbit& o, const D4&, int) {
          const double r = len4(o.z);
          for (double* c : {&o.z.x, &o.z.y, &o.z.z})
            if (std::fabs(*c) > b.fold) *c = sgn(*c) * b.fold * 2 - *c;
          const double r2 = o.z.x * o.z.x + o.z.y * o.z.y + o.z.z * o.z.z + o.z.w * o.z.w;
          double f = 1;
          if (r2 < 0.25)
            f = 4;
          else if (r2 < 1)
            f = 1 / r2;
          o.dr *= f;
          for (double* c : {&o.z.x, &o.z.y, &o.z.z, &o.z.w}) *c *= f * 2;
          power2(o.z);
          o.z.z *= b.zf;
          if (b.analytic) o.dr = (o.dr + 1) * 5 * r * 0.8 * std::sqrt(b.zf * b.zf + 2 + 1.5) + 0.5;
        });
  }
}

TEST(MandelbulberFormulas, Aexion) {
  for (int i : {0, 1, 5}) {
    for (bool analytic : {true, false}) {
      Keys k;
      k.numbers["cadd"] = i == 5 ? -0.8 : -1.3;
      k.flags["analytic"] = analytic;
      k.numbers["analytic_scale"] = 0.6;
      k.numbers["analytic_offset"] = 0.9;
      const double cadd = i == 5 ? -0.8 : -1.3;
      compare<mbf::Aexion>(
          {"aexion " + std::to_string(i) + (analytic ? " analytic" : ""), encoded<mbf::Aexion>(k),
           true, i, 1.5},
          [&](Orbit& o, const D4& p, int it) {
            const auto quad = [&](const D4& v) {
              return D4{std::fabs(v.x + v.y + v.z) + cadd, std::fabs(-v.x - v.y + v.z) + cadd,
                        std::fabs(-v.x + v.y - v.z) + cadd, std::fabs(v.x - v.y - v.z) + cadd};
            };
            const double r = len4(o.z);
            const D4 c = quad(p);
            if (it == 0) o.z = quad(o.z);
            const D4 z = o.z;
            o.z = {z.x * z.x - z.y * z.y + 2 * z.w * z.z + c.x,
                   z.y * z.y - z.x * z.x + 2 * z.w * z.z + c.y,
                   z.z * z.z - z.w * z.w + 2 * z.x * z.y + c.z,
                   z.w * z.w - z.z * z.z + 2 * z.x * z.y + c.w};
            if (analytic) {
              const double de1 = 1.1 * r, de2 = len4(o.z) / r;
              o.dr = (de1 + (de2 - de1) * 0.6) * 2 * o.dr + 0.9;
            }
          });
    }
  }
}

void mandelboxFold(Orbit& o, double limit, double value) {
  for (double* c : {&o.z.x, &o.z.y, &o.z.z})
    if (std::fabs(*c) > limit) *c = sgn(*c) * value - *c;
}

TEST(MandelbulberFormulas, Mandelbox) {
  struct P {
    double scale, limit, value, minR, fixedR;
    D4 offset, rot;
  };
  for (const P& m : {P{2, 1, 2, 0.5, 1, {}, {}}, P{-1.5, 0.8, 1.7, 0.3, 1.2, {0.1, -0.2, 0.3}, {}},
                     P{2.5, 1, 2, 0.5, 1, {}, {15, -30, 40}},
                     P{-1.5, 1, 2, 0.0, 1, {}, {}}}) {  // min radius 0, as some examples have
    Keys k;
    k.numbers["scale"] = m.scale;
    k.numbers["folding_limit"] = m.limit;
    k.numbers["folding_value"] = m.value;
    k.numbers["min_radius"] = m.minR;
    k.numbers["fixed_radius"] = m.fixedR;
    k.vectors["offset"] = Vec3f(float(m.offset.x), float(m.offset.y), float(m.offset.z));
    k.vectors["rotation"] = Vec3f(float(m.rot.x), float(m.rot.y), float(m.rot.z));
    for (bool w : {false, true})
      compare<mbf::Mandelbox>(
          {"mandelbox " + std::to_string(m.scale), encoded<mbf::Mandelbox>(k), w, 1, 3.0},
          [&](Orbit& o, const D4&, int) {
            mandelboxFold(o, m.limit, m.value);
            sphereScale(o, len4(o.z) * len4(o.z), m.scale, m.minR, m.fixedR, m.offset, m.rot);
          });
  }
}

TEST(MandelbulberFormulas, MandelboxRotatedFold) {
  const D4 rot[6] = {{10, 0, 0}, {0, 20, 0}, {0, 0, 30}, {-15, 5, 0}, {7, -8, 9}, {0, 0, 0}};
  Keys k;
  k.numbers["folding_limit"] = 0.9;
  k.numbers["folding_value"] = 1.9;
  const char* const names[6] = {"rotation_neg_1", "rotation_pos_1", "rotation_neg_2",
                                "rotation_pos_2", "rotation_neg_3", "rotation_pos_3"};
  for (int i = 0; i < 6; ++i)
    k.vectors[names[i]] = Vec3f(float(rot[i].x), float(rot[i].y), float(rot[i].z));
  compare<mbf::MandelboxRotatedFold>(
      {"mandelbox_rotated_fold", encoded<mbf::MandelboxRotatedFold>(k), false, 1, 3.0},
      [&](Orbit& o, const D4&, int) {
        for (int axis = 0; axis < 3; ++axis) {
          const D4& neg = rot[2 * axis];
          const D4& pos = rot[2 * axis + 1];
          D4 a = rotated(o.z, neg.x, neg.y, neg.z);
          double* ac = axis == 0 ? &a.x : axis == 1 ? &a.y : &a.z;
          if (*ac > 0.9) {
            *ac = 1.9 - *ac;
            o.z = unrotated(a, neg.x, neg.y, neg.z);
            continue;
          }
          D4 b = rotated(o.z, pos.x, pos.y, pos.z);
          double* bc = axis == 0 ? &b.x : axis == 1 ? &b.y : &b.z;
          if (*bc < -0.9) {
            *bc = -1.9 - *bc;
            o.z = unrotated(b, pos.x, pos.y, pos.z);
          }
        }
      });
}

// Mandelbulber's generalized fold box normals (fractal.cpp's genFoldBox tables).
std::vector<D4> foldBoxNormals(int type) {
  const double i3 = 1 / std::sqrt(3.0), phi = (1 + std::sqrt(5.0)) / 2;
  const double b = 1 / std::sqrt(phi * phi + 1), f = std::sqrt(phi * phi + 1 / (phi * phi));
  const double c = phi / f, d = 1 / phi / f;
  std::vector<D4> corners = {{i3, i3, -i3}, {i3, -i3, i3},  {-i3, i3, i3},  {-i3, -i3, -i3},
                             {i3, i3, i3},  {-i3, -i3, i3}, {-i3, i3, -i3}, {i3, -i3, -i3}};
  const std::vector<D4> axes = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  std::vector<D4> out;
  switch (type) {
    case 0:
      return {corners.begin(), corners.begin() + 4};
    case 1:
      return axes;
    case 2:
      return corners;
    case 3:
      return {{0, b, phi * b}, {0, b, -phi * b}, {0, -b, phi * b}, {0, -b, -phi * b},
              {b, phi * b, 0}, {b, -phi * b, 0}, {-b, phi * b, 0}, {-b, -phi * b, 0},
              {phi * b, 0, b}, {-phi * b, 0, b}, {phi * b, 0, -b}, {-phi * b, 0, -b}};
    case 4:
      out = corners;
      out.insert(out.end(), axes.begin(), axes.end());
      return out;
    case 5:
      out = corners;
      for (const D4& v : std::vector<D4>{{0, d, c},
                                         {0, d, -c},
                                         {0, -d, c},
                                         {0, -d, -c},
                                         {c, 0, d},
                                         {c, 0, -d},
                                         {-c, 0, d},
                                         {-c, 0, -d},
                                         {d, c, 0},
                                         {d, -c, 0},
                                         {-d, c, 0},
                                         {-d, -c, 0}})
        out.push_back(v);
      return out;
    default: {
      const int n = type == 6 ? 6 : 5;
      out = {{0, 0, 1}, {0, 0, -1}};
      for (int k = 0; k < n; ++k)
        out.push_back({std::cos(2 * M_PI / n * k), std::sin(2 * M_PI / n * k), 0});
      return out;
    }
  }
}

double dot3(const D4& a, const D4& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
D4 add3(const D4& a, const D4& b, double t) {
  return {a.x + b.x * t, a.y + b.y * t, a.z + b.z * t, a.w};
}

// The nearest face cutting y + l a (a in (0, 1]) that is not one of `skip`: Mandelbulber's search.
int nearestFace(const std::vector<D4>& nv, double solid, const D4& y, const D4& l,
                std::vector<int> skip, double& a) {
  a = 1;
  int side = -1;
  for (int i = 0; i < static_cast<int>(nv.size()); ++i) {
    if (std::find(skip.begin(), skip.end(), i) != skip.end()) continue;
    const double b = solid - dot3(y, nv[i]), c = dot3(l, nv[i]);
    if (c > 0 && a * c > b) side = i, a = b / c;
  }
  return side;
}

void generalizedFold(Orbit& o, int type, double solid, double melt) {
  const std::vector<D4> nv = foldBoxNormals(type);
  D4 z = o.z;
  double a;
  const int m = nearestFace(nv, solid, D4{}, z, {}, a);
  if (m < 0) return;
  const D4 nm = nv[m];
  const D4 xm = add3(z, nm, -(dot3(z, nm) - solid));
  D4 l = add3(xm, nm, -1);
  D4 target = xm;
  const int r = nearestFace(nv, solid, nm, l, {m}, a);
  if (r >= 0) {
    const D4 xmr = add3(nm, l, a);
    const D4 nr = nv[r];
    D4 lr{nm.y * nr.z - nm.z * nr.y, nm.z * nr.x - nm.x * nr.z, nm.x * nr.y - nm.y * nr.x, 0};
    double t = (dot3(z, lr) - dot3(xmr, lr)) / dot3(lr, lr);
    if (t < 0) t = -t, lr = {-lr.x, -lr.y, -lr.z, 0};
    const D4 xr = add3(xmr, lr, t);
    l = add3(xr, xmr, -1);
    const int i = nearestFace(nv, solid, xmr, l, {m, r}, a);
    target = i >= 0 ? add3(xmr, l, a) : xr;
  }
  const D4 d = add3(target, z, -1);
  const double d2 = dot3(d, d);
  if (d2 > melt * melt) {
    const double mag = std::sqrt(d2);
    o.z = add3(z, d, 2 * (mag - melt) / (mag + 1e-8));
  }
}

TEST(MandelbulberFormulas, GeneralizedFoldBox) {
  for (int type = 0; type < 8; ++type) {
    Keys k;
    k.numbers["type"] = type;
    k.numbers["solid"] = type % 2 ? 1.0 : 0.8;
    k.numbers["melt"] = type % 3 ? 0.0 : 0.1;
    k.numbers["scale"] = 2.2;
    const double solid = type % 2 ? 1.0 : 0.8, melt = type % 3 ? 0.0 : 0.1;
    compare<mbf::GeneralizedFoldBox>({"generalized_fold_box " + std::to_string(type),
                                      encoded<mbf::GeneralizedFoldBox>(k), false, 1, 2.5},
                                     [&](Orbit& o, const D4&, int) {
                                       generalizedFold(o, type, solid, melt);
                                       sphereScale(o, dot3(o.z, o.z), 2.2, 0.5, 1.0, D4{}, D4{});
                                     });
  }
}

TEST(MandelbulberFormulas, MengerMod1) {
  for (int i : {0, 1, 2, 4}) {
    for (bool options : {false, true}) {
      Keys k;
      k.numbers["scale"] = 2.8;
      k.vectors["shift"] = Vec3f(1.0f, 0.9f, 1.2f);
      k.vectors["translation"] = options ? Vec3f(0.1f, -0.2f, 0.05f) : Vec3f(0.0f);
      k.vectors["rotation"] = options ? Vec3f(10.0f, 20.0f, -30.0f) : Vec3f(0.0f);
      k.numbers["rotation_start"] = 1;
      k.numbers["rotation_stop"] = 4;
      k.flags["box_offset_enabled"] = options;
      k.vectors["box_offset"] = Vec3f(0.2f, 0.0f, -0.1f);
      k.numbers["box_offset_start"] = 2;
      k.flags["final_scale"] = options;
      k.numbers["final_factor"] = 1.1;
      k.numbers["add_iteration_a"] = 2;
      k.numbers["add_factor_a"] = 0.3;
      k.numbers["add_iteration_b"] = 4;
      k.numbers["add_factor_b"] = -0.2;
      compare<mbf::MengerMod1>(
          {"menger_mod1 " + std::to_string(i) + (options ? " options" : ""),
           encoded<mbf::MengerMod1>(k), true, i, 1.5},
          [&](Orbit& o, const D4&, int it) {
            double a[3] = {std::fabs(o.z.x), std::fabs(o.z.y), std::fabs(o.z.z)};
            std::sort(a, a + 3, [](double l, double r) { return l > r; });
            const double s = 2.8;
            o.z.x = a[0] * s - 2 * 1.0, o.z.y = a[1] * s - 2 * f32(0.9);
            o.z.z = a[2] * s;
            if (o.z.z > 1) o.z.z -= 2 * f32(1.2);
            o.z.w = std::fabs(o.z.w) * s;
            o.dr *= s;
            if (options && it >= 1 && it < 4) o.z = rotated(o.z, 10, 20, -30);
            if (options) o.z.x += f32(0.1), o.z.y -= f32(0.2), o.z.z += f32(0.05);
            if (options && it >= 2 && it < 250) {
              const double before = len4(o.z);
              o.z.x += sgn(o.z.x) * f32(0.2);
              o.z.z += sgn(o.z.z) * f32(-0.1);
              o.dr = o.dr * len4(o.z) / before + 1;
            }
            if (options) {
              const double f = 1.1 + (it == 2 ? 0.3 : 0.0) + (it == 4 ? -0.2 : 0.0);
              o.z.x *= f, o.z.y *= f, o.z.z *= f, o.z.w *= f;
              o.dr *= 1.1;
            }
          });
    }
  }
}

// --- Against the built-in fractals, through the scene parser.

const char* const kRender = "render: {epsilon_mode: absolute, epsilon: 1e-5, max_steps: 1000}\n";
constexpr uint32_t kNoBounds = rm::kFeatureAll & ~rm::kFeatureBounds;

std::unique_ptr<rm::CompiledScene> compiled(const std::string& node) {
  rm::Scene scene = rm::parseScene(std::string(kRender) + "object: " + node + "\n", "formulas");
  scene.settings.features = kNoBounds;
  return rm::compileScene(scene);
}

float distanceOf(const rm::CompiledScene& s, double x, double y, double z) {
  return rm::distanceAt(s.program, rm::Vec3<float>(float(x), float(y), float(z)));
}

// The fraction of random points in the box where a and b agree within rel (or 1e-6).
double agreement(const rm::CompiledScene& a, const rm::CompiledScene& b, double half, double rel,
                 uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-half, half);
  int ok = 0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const double x = u(rng), y = u(rng), z = u(rng);
    const double da = distanceOf(a, x, y, z), db = distanceOf(b, x, y, z);
    ok += std::fabs(da - db) <= rel * std::max(std::fabs(da), std::fabs(db)) + 1e-6;
  }
  return static_cast<double>(ok) / n;
}

// Mandelbulber's Menger sponge with the box estimate is the built-in sponge (its shift of the
// third axis where above 1 is the built-in's where below -1 after the shift).
TEST(MandelbulberFormulas, MengerSpongeIsTheBuiltIn) {
  const auto builtIn = compiled("{menger: {iterations: 5}}");
  const auto steps = compiled(
      "{fractal: {iterations: 5, bailout: 1e9, estimate: box, steps: [{menger_sponge: {}}]}}");
  EXPECT_GE(agreement(*builtIn, *steps, 1.2, 1e-5, 71), 0.999);
}

// Mandelbulber's Mandelbox (box fold, sphere fold, scale, then the point added) is the built-in
// Mandelbox and the same program of built-in steps.
TEST(MandelbulberFormulas, MandelboxIsTheBuiltIn) {
  for (const char* scale : {"2", "-1.5"}) {
    SCOPED_TRACE(scale);
    const auto builtIn =
        compiled(std::string("{mandelbox: {scale: ") + scale + ", iterations: 10}}");
    const auto builtInSteps = compiled(
        std::string("{fractal: {iterations: 10, bailout: 100, steps: [{box_fold: {limit: 1}}, "
                    "{sphere_fold: {min_radius: 0.5, fixed_radius: 1}}, {scale: {factor: ") +
        scale + "}}, {add_c: {}}]}}");
    const auto formula = compiled(
        std::string("{fractal: {iterations: 10, bailout: 100, steps: [{mandelbox: {scale: ") +
        scale + "}}, {add_c: {derivative: false}}]}}");
    const double half = scale[0] == '2' ? 6.0 : 2.5;
    EXPECT_GE(agreement(*builtIn, *formula, half, 1e-4, 72), 0.99);
    EXPECT_GE(agreement(*builtInSteps, *formula, half, 1e-4, 73), 0.99);
  }
}

// Mandelbulber's quaternion (3D slice) with a Julia constant without w is the built-in quaternion
// square's program.
TEST(MandelbulberFormulas, QuaternionIsTheBuiltInSquare) {
  const auto builtIn = compiled(
      "{fractal: {iterations: 10, bailout: 4, estimate: log, steps: [{quaternion_square: {}}, "
      "{julia_c: {c: [-0.291, -0.399, 0.339]}}]}}");
  const auto formula = compiled(
      "{fractal: {iterations: 10, bailout: 4, estimate: log, steps: [{quaternion: {}}, "
      "{julia_c: {c: [-0.291, -0.399, 0.339]}}]}}");
  EXPECT_GE(agreement(*builtIn, *formula, 1.5, 1e-4, 74), 0.99);
}

// The formulas' keys through the parser: defaults, and a bad key or value named by its place.
std::string sceneError(const std::string& node) {
  try {
    compiled(node);
  } catch (const rm::SceneError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(MandelbulberFormulas, KeysAreParsedAndCheckedWithTheirPlace) {
  for (const char* step :
       {"menger_sponge", "ifs_fold", "kaleidoscopic_ifs", "mandelbulb_latitude",
        "mandelbulb_power2", "hypercomplex", "quaternion", "box_fold_bulb_pow2", "xenodreambuie",
        "aexion", "generalized_fold_box", "menger_mod1", "mandelbox_rotated_fold"}) {
    SCOPED_TRACE(step);
    EXPECT_EQ(sceneError(std::string("{fractal: {steps: [{") + step + ": {}}]}}"), "(accepted)");
    const std::string e =
        sceneError(std::string("{fractal: {steps: [{box_fold: {}}, {") + step + ": {scael: 3}}]}}");
    EXPECT_NE(e.find("object.fractal.steps[1]." + std::string(step)), std::string::npos) << e;
    EXPECT_NE(e.find("scael"), std::string::npos) << e;
  }
  EXPECT_NE(sceneError("{fractal: {steps: [{generalized_fold_box: {type: 8}}]}}")
                .find("object.fractal.steps[0].generalized_fold_box.type"),
            std::string::npos);
  EXPECT_NE(sceneError("{fractal: {steps: [{ifs_fold: {direction: [0, 0, 0]}}]}}")
                .find("direction must not be 0"),
            std::string::npos);
  EXPECT_NE(sceneError("{fractal: {steps: [{mandelbulb_latitude: {power: 100}}]}}")
                .find("object.fractal.steps[0].mandelbulb_latitude.power"),
            std::string::npos);
}

}  // namespace
