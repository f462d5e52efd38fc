#include "anim/interpolate.h"

#include <algorithm>
#include <cmath>

namespace rm::anim {
namespace {

constexpr double kPi = 3.14159265358979323846;

Quat normalized(Quat q) {
  const double n = std::sqrt(dot(q, q));
  return {q.w / n, q.x / n, q.y / n, q.z / n};
}
Quat conj(const Quat& q) { return {q.w, -q.x, -q.y, -q.z}; }
Quat neg(const Quat& q) { return {-q.w, -q.x, -q.y, -q.z}; }

// log of a unit quaternion: (0, theta * axis).
Quat qlog(const Quat& q) {
  const double s = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
  const double th = std::atan2(s, q.w);
  const double k = s > 1e-12 ? th / s : 1.0;
  return {0.0, q.x * k, q.y * k, q.z * k};
}
Quat qexp(const Quat& v) {
  const double th = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
  const double k = th > 1e-12 ? std::sin(th) / th : 1.0;
  return {std::cos(th), v.x * k, v.y * k, v.z * k};
}

// Squad's inner control point at q1 between q0 and q2.
Quat squadControl(const Quat& q0, const Quat& q1, const Quat& q2) {
  const Quat inv = conj(q1);
  const Quat a = qlog(inv * q2), b = qlog(inv * q0);
  return normalized(q1 * qexp({0.0, -(a.x + b.x) / 4, -(a.y + b.y) / 4, -(a.z + b.z) / 4}));
}

Quat toQuat(const std::vector<double>& v) { return {v[0], v[1], v[2], v[3]}; }
std::vector<double> fromQuat(const Quat& q) { return {q.w, q.x, q.y, q.z}; }
Vec3d toVec3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

}  // namespace

double ease(Ease e, double u) {
  u = std::clamp(u, 0.0, 1.0);
  switch (e) {
    case Ease::None:
      return u;
    case Ease::In:
      return u * u;
    case Ease::Out:
      return 1.0 - (1.0 - u) * (1.0 - u);
    case Ease::InOut:
      return u * u * (3.0 - 2.0 * u);
  }
  return u;
}

Quat operator*(const Quat& a, const Quat& b) {
  return {
      a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
      a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

double dot(const Quat& a, const Quat& b) { return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z; }

Quat quatFromAxisAngle(const Vec3d& axis, double degrees) {
  const double n = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  const double h = degrees * kPi / 360.0, s = std::sin(h) / n;
  return {std::cos(h), axis[0] * s, axis[1] * s, axis[2] * s};
}

Quat quatFromEuler(const Vec3d& d) {
  return quatFromAxisAngle({0, 0, 1}, d[2]) * quatFromAxisAngle({0, 1, 0}, d[1]) *
         quatFromAxisAngle({1, 0, 0}, d[0]);
}

void toAxisAngle(const Quat& in, Vec3d& axis, double& degrees) {
  Quat q = normalized(in);
  if (q.w < 0) q = neg(q);
  const double s = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
  if (s < 1e-12) {
    axis = {0, 0, 1};
    degrees = 0.0;
    return;
  }
  axis = {q.x / s, q.y / s, q.z / s};
  degrees = 2.0 * std::atan2(s, q.w) * 180.0 / kPi;
}

Quat slerp(const Quat& a, Quat b, double t) {
  double c = dot(a, b);
  if (c < 0) {
    b = neg(b);
    c = -c;
  }
  if (c > 0.9999999) {  // nearly equal: a normalised lerp avoids 0 / 0
    return normalized({a.w + (b.w - a.w) * t, a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t,
                       a.z + (b.z - a.z) * t});
  }
  const double th = std::acos(std::min(c, 1.0)), s = std::sin(th);
  const double ka = std::sin((1 - t) * th) / s, kb = std::sin(t * th) / s;
  return normalized(
      {ka * a.w + kb * b.w, ka * a.x + kb * b.x, ka * a.y + kb * b.y, ka * a.z + kb * b.z});
}

Quat squad(const Quat& q0, const Quat& q1, const Quat& q2, const Quat& q3, double t) {
  // Neighbours on q1's and q2's hemispheres, so that the spline takes the short way.
  const Quat a0 = dot(q0, q1) < 0 ? neg(q0) : q0;
  const Quat a2 = dot(q2, q1) < 0 ? neg(q2) : q2;
  const Quat a3 = dot(q3, a2) < 0 ? neg(q3) : q3;
  const Quat s1 = squadControl(a0, q1, a2), s2 = squadControl(q1, a2, a3);
  return slerp(slerp(q1, a2, t), slerp(s1, s2, t), 2.0 * t * (1.0 - t));
}

Vec3d slerpDirection(const Vec3d& a0, const Vec3d& b0, double t) {
  auto unit = [](const Vec3d& v) {
    const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    return Vec3d{v[0] / n, v[1] / n, v[2] / n};
  };
  const Vec3d a = unit(a0), b = unit(b0);
  const double c = std::clamp(a[0] * b[0] + a[1] * b[1] + a[2] * b[2], -1.0, 1.0);
  // The rotation axis a x b; for opposite directions, a x (the coordinate axis least along a).
  Vec3d axis{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  double n = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  if (n < 1e-9) {
    if (c > 0) return a;
    const int k = std::fabs(a[0]) <= std::fabs(a[1]) && std::fabs(a[0]) <= std::fabs(a[2]) ? 0
                  : std::fabs(a[1]) <= std::fabs(a[2])                                     ? 1
                                                                                           : 2;
    Vec3d e{0, 0, 0};
    e[k] = 1;
    axis = {a[1] * e[2] - a[2] * e[1], a[2] * e[0] - a[0] * e[2], a[0] * e[1] - a[1] * e[0]};
    n = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  }
  axis = {axis[0] / n, axis[1] / n, axis[2] / n};
  const double th = std::acos(c) * t, ct = std::cos(th), st = std::sin(th);
  // Rodrigues: a cos + (axis x a) sin (axis is perpendicular to a).
  const Vec3d k{axis[1] * a[2] - axis[2] * a[1], axis[2] * a[0] - axis[0] * a[2],
                axis[0] * a[1] - axis[1] * a[0]};
  return unit({a[0] * ct + k[0] * st, a[1] * ct + k[1] * st, a[2] * ct + k[2] * st});
}

std::vector<double> catmullRom(const std::vector<double>& p0, const std::vector<double>& p1,
                               const std::vector<double>& p2, const std::vector<double>& p3,
                               double t, double alpha) {
  const size_t n = p1.size();
  auto dist = [&](const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0;
    for (size_t i = 0; i < n; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
    return std::pow(std::sqrt(s), alpha);
  };
  std::vector<double> out(n);
  if (alpha == 0.0) {  // uniform: the cubic Hermite form, tangents (p2 - p0) / 2, (p3 - p1) / 2
    const double t2 = t * t, t3 = t2 * t;
    for (size_t i = 0; i < n; ++i)
      out[i] = 0.5 * (2 * p1[i] + (-p0[i] + p2[i]) * t +
                      (2 * p0[i] - 5 * p1[i] + 4 * p2[i] - p3[i]) * t2 +
                      (-p0[i] + 3 * p1[i] - 3 * p2[i] + p3[i]) * t3);
    return out;
  }
  // Knots; a zero spacing (repeated points) is kept tiny so that no division is by zero.
  const double d01 = std::max(dist(p0, p1), 1e-9), d12 = std::max(dist(p1, p2), 1e-9),
               d23 = std::max(dist(p2, p3), 1e-9);
  const double t0 = 0, t1 = d01, tt2 = t1 + d12, tt3 = tt2 + d23;
  const double u = t1 + (tt2 - t1) * t;
  for (size_t i = 0; i < n; ++i) {
    const double a1 = ((t1 - u) * p0[i] + (u - t0) * p1[i]) / (t1 - t0);
    const double a2 = ((tt2 - u) * p1[i] + (u - t1) * p2[i]) / (tt2 - t1);
    const double a3 = ((tt3 - u) * p2[i] + (u - tt2) * p3[i]) / (tt3 - tt2);
    const double b1 = ((tt2 - u) * a1 + (u - t0) * a2) / (tt2 - t0);
    const double b2 = ((tt3 - u) * a2 + (u - t1) * a3) / (tt3 - t1);
    out[i] = ((tt2 - u) * b1 + (u - t1) * b2) / (tt2 - t1);
  }
  return out;
}

std::vector<double> evaluateTrack(const Track& track, double frame) {
  const std::vector<Keyframe>& k = track.keys;
  const size_t n = k.size();
  auto finish = [&](std::vector<double> v) {
    if (track.kind == ValueKind::Direction) {
      const Vec3d d = slerpDirection(toVec3(v), toVec3(v), 0.0);
      return std::vector<double>{d[0], d[1], d[2]};
    }
    return v;
  };
  if (n == 1 || frame <= k.front().frame) return finish(k.front().value);
  if (frame >= k.back().frame) return finish(k.back().value);
  const double f0 = k.front().frame, f1 = k.back().frame;
  const double f = f0 + ease(track.ease, (frame - f0) / (f1 - f0)) * (f1 - f0);
  size_t i = 0;
  while (i + 2 < n && f >= k[i + 1].frame) ++i;
  const double t = std::clamp((f - k[i].frame) / (k[i + 1].frame - k[i].frame), 0.0, 1.0);
  const std::vector<double>& a = k[i].value;
  const std::vector<double>& b = k[i + 1].value;
  switch (track.interpolation) {
    case Interpolation::Step:
      return finish(t >= 1.0 ? b : a);
    case Interpolation::Linear: {
      std::vector<double> v(a.size());
      for (size_t c = 0; c < a.size(); ++c) v[c] = a[c] + (b[c] - a[c]) * t;
      return finish(v);
    }
    case Interpolation::CatmullRom:
    case Interpolation::Centripetal: {
      // Beyond the ends, the neighbour is the end key reflected through its neighbour.
      auto reflect = [](const std::vector<double>& end, const std::vector<double>& next) {
        std::vector<double> v(end.size());
        for (size_t c = 0; c < end.size(); ++c) v[c] = 2 * end[c] - next[c];
        return v;
      };
      const std::vector<double> p0 = i > 0 ? k[i - 1].value : reflect(a, b);
      const std::vector<double> p3 = i + 2 < n ? k[i + 2].value : reflect(b, a);
      return finish(catmullRom(p0, a, b, p3, t,
                               track.interpolation == Interpolation::Centripetal ? 0.5 : 0.0));
    }
    case Interpolation::Slerp:
      if (track.kind == ValueKind::Direction) {
        const Vec3d d = slerpDirection(toVec3(a), toVec3(b), t);
        return {d[0], d[1], d[2]};
      }
      return fromQuat(slerp(toQuat(a), toQuat(b), t));
    case Interpolation::Squad: {
      const Quat q1 = toQuat(a), q2 = toQuat(b);
      const Quat q0 = i > 0 ? toQuat(k[i - 1].value) : q1;
      const Quat q3 = i + 2 < n ? toQuat(k[i + 2].value) : q2;
      return fromQuat(squad(q0, q1, q2, q3, t));
    }
  }
  return finish(a);
}

}  // namespace rm::anim
