// More solids, the ones a fogleman/sdf user reaches for: cones, an ellipsoid, a rounded cylinder,
// a pyramid, the Platonic solids and a slab. Distance functions after Inigo Quilez, "Distance
// functions" (https://iquilezles.org/articles/distfunctions/), in this project's z-up frame; the
// polyhedra (pyramid, tetrahedron, dodecahedron, icosahedron) as the largest of their faces'
// plane distances, as fogleman/sdf does, which is exact inside and a lower bound outside (exact
// near the faces, less near edges and corners). The octahedron is Quilez's exact one.
#pragma once

#include <math.h>

#include "sdf/shape.h"

namespace rm {

namespace solids {

template <class F>
RM_HD inline F signOf(F x) {
  return select(x < F(0.0f), F(-1.0f), F(1.0f));
}

// Quilez's capped cone between points a and b with radii ra and rb (exact).
template <class F>
RM_HD inline F cappedCone(const Vec3<F>& p, const Vec3<F>& a, const Vec3<F>& b, float ra,
                          float rb) {
  const F rba(rb - ra);
  const Vec3<F> ba = b - a, pa = p - a;
  const F baba = dot(ba, ba), papa = dot(pa, pa), paba = dot(pa, ba) / baba;
  const F x = sqrt(max(papa - paba * paba * baba, F(0.0f)));
  const F cax = max(F(0.0f), x - select(paba < F(0.5f), F(ra), F(rb)));
  const F cay = abs(paba - F(0.5f)) - F(0.5f);
  const F k = rba * rba + baba;
  const F f = clamp((rba * (x - F(ra)) + paba * baba) / k, F(0.0f), F(1.0f));
  const F cbx = x - F(ra) - f * rba, cby = paba - f;
  const F s = select((cbx < F(0.0f)) & (cay < F(0.0f)), F(-1.0f), F(1.0f));
  return s * sqrt(min(cax * cax + cay * cay * baba, cbx * cbx + cby * cby * baba));
}

// max_i dot(|p|, n_i) - r over unit normals n (3 floats each): a convex solid symmetric in the
// three coordinate planes, faces at distance r from the centre.
template <class F, int N>
RM_HD inline F planes(const Vec3<F>& p, const float (&n)[N][3], float r) {
  const Vec3<F> q = abs(p);
  F d = q.x * F(n[0][0]) + q.y * F(n[0][1]) + q.z * F(n[0][2]);
  for (int i = 1; i < N; ++i) d = max(d, q.x * F(n[i][0]) + q.y * F(n[i][1]) + q.z * F(n[i][2]));
  return d - F(r);
}

constexpr float kPhi = 1.6180339887f;

}  // namespace solids

// A cone standing on the xy plane: base radius `radius` at z = 0, apex at z = height.
struct Cone {
  static constexpr const char* kName = "cone";
  static constexpr ParamSpec kParams[] = {
      {"radius", ParamType::Float, {0.5f}, 0.0f, kNoMax, kExclusiveMin, "radius of the base"},
      {"height", ParamType::Float, {1.0f}, 0.0f, kNoMax, kExclusiveMin, "height of the apex"},
  };
  static float boundingRadius(const float* prm) { return ::fmaxf(prm[0], prm[1]); }
  template <bool kInfo, class F>
  RM_HD static F distance(const Vec3<F>& p, const float* prm, SurfaceInfo<F>&) {
    return solids::cappedCone(p, Vec3<F>(F(0.0f)), Vec3<F>(F(0.0f), F(0.0f), F(prm[1])), prm[0],
                              0.0f);
  }
};

// A cone cut at both ends: from point a with radius ra to point b with radius rb (fogleman/sdf's
// capped_cone).
struct CappedCone {
  static constexpr const char* kName = "capped_cone";
  static constexpr ParamSpec kParams[] = {
      {"a", ParamType::Vec3, {0.0f, 0.0f, -0.5f}, kNoMin, kNoMax, 0, "centre of the first end"},
      {"b", ParamType::Vec3, {0.0f, 0.0f, 0.5f}, kNoMin, kNoMax, 0, "centre of the second end"},
      {"ra", ParamType::Float, {0.5f}, 0.0f, kNoMax, 0, "radius at a"},
      {"rb", ParamType::Float, {0.25f}, 0.0f, kNoMax, 0, "radius at b"},
  };
  static std::string check(const float* prm) {
    const float d[3] = {prm[3] - prm[0], prm[4] - prm[1], prm[5] - prm[2]};
    if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] <= 1e-12f) return "a and b must differ";
    if (prm[6] <= 0.0f && prm[7] <= 0.0f) return "ra or rb must be above 0";
    return {};
  }
  static float boundingRadius(const float* prm) {
    const float a = ::sqrtf(prm[0] * prm[0] + prm[1] * prm[1] + prm[2] * prm[2]);
    const float b = ::sqrtf(prm[3] * prm[3] + prm[4] * prm[4] + prm[5] * prm[5]);
    return ::fmaxf(a, b) + ::fmaxf(prm[6], prm[7]);
  }
  template <bool kInfo, class F>
  RM_HD static F distance(const Vec3<F>& p, const float* prm, SurfaceInfo<F>&) {
    return solids::cappedCone(p, Vec3<F>::load(prm), Vec3<F>::load(prm + 3), prm[6], prm[7]);
  }
};

// An ellipsoid with semi-axes `radii` (Quilez's estimate: exact on the surface and along the
// axes; elsewhere it can exceed the distance by up to about 30 % around an elongated one).
struct Ellipsoid {
  static constexpr const char* kName = "ellipsoid";
  static constexpr ParamSpec kParams[] = {
      {"radii", ParamType::Vec3, {1.0f, 0.6f, 0.4f}, 0.0f, kNoMax, kExclusiveMin, "semi-axes"},
  };
  static float boundingRadius(const float* prm) { return ::fmaxf(prm[0], ::fmaxf(prm[1], prm[2])); }
  template <bool kInfo, class F>
  RM_HD static F distance(const Vec3<F>& p, const float* prm, SurfaceInfo<F>&) {
    const Vec3<F> q(p.x * F(1.0f / prm[0]), p.y * F(1.0f / prm[1]), p.z * F(1.0f / prm[2]));
    const Vec3<F> q2(q.x * F(1.0f / prm[0]), q.y * F(1.0f / prm[1]), q.z * F(1.0f / prm[2]));
    const F k0 = length(q), k1 = max(length(q2), F(1e-20f));
    // At the centre k0 = k1 = 0: the estimate's limit there, minus the smallest semi-axis.
    const float rmin = ::fminf(prm[0], ::fminf(prm[1], prm[2]));
    return select(k0 < F(1e-12f), F(-rmin), k0 * (k0 - F(1.0f)) / k1);
  }
};

// A cylinder along z with its edges rounded (fogleman/sdf's rounded_cylinder).
struct RoundedCylinder {
  static constexpr const char* kName = "rounded_cylinder";
  static constexpr ParamSpec kParams[] = {
      {"radius", ParamType::Float, {0.5f}, 0.0f, kNoMax, kExclusiveMin, "radius"},
      {"half_height", ParamType::Float, {1.0f}, 0.0f, kNoMax, kExclusiveMin, "half of the length"},
      {"rounding",
       ParamType::Float,
       {0.1f},
       0.0f,
       kNoMax,
       0,
       "edge radius, at most the radius and the half height"},
  };
  static std::string check(const float* prm) {
    return prm[2] > prm[0] || prm[2] > prm[1] ? "rounding must be at most radius and half_height"
                                              : std::string();
  }
  static float boundingRadius(const float* prm) {
    return ::sqrtf(prm[0] * prm[0] + prm[1] * prm[1]);
  }
  template <bool kInfo, class F>
  RM_HD static F distance(const Vec3<F>& p, const float* prm, SurfaceInfo<F>&) {
    const F r(prm[2]);
    const F dx = sqrt(p.x * p.x + p.y * p.y) - F(prm[0]) + r, dz = abs(p.z) - F(prm[1]) + r;
    const F ox = max(dx, F(0.0f)), oz = max(dz, F(0.0f));
    return min(max(dx, dz), F(0.0f)) + sqrt(ox * ox + oz * oz) - r;
  }
};

// A square pyramid: base of side `size` on the xy plane, centred, apex at z = height; the
// largest of its five faces' plane distances (exact inside, a lower bound outside).
struct Pyramid {
  static constexpr const char* kName = "pyramid";
  static constexpr ParamSpec kParams[] = {
      {"size", ParamType::Float, {1.0f}, 0.0f, kNoMax, kExclusiveMin, "side of the square base"},
      {"height", ParamType::Float, {1.0f}, 0.0f, kNoMax, kExclusiveMin, "height of the apex"},
  };
  static float boundingRadius(const float* prm) { return ::fmaxf(prm[0] * 0.7072f, prm[1]); }
  template <bool kInfo, class F>
  RM_HD static F distance(const Vec3<F>& p, const float* prm, SurfaceInfo<F>&) {
    // The face toward +x: h x + (s / 2) z = h s / 2, over its normal's length.
    const float half = 0.5f * prm[0], h = prm[1], k = 1.0f / ::sqrtf(h * h + half * half);
    const F sides = max(abs(p.x), abs(p.y)) * F(h * k) + p.z * F(half * k) - F(h * half * k);
    return max(sides, -p.z);
  }
};

// The regular tetrahedron, faces at distance `radius` from the centre (its inradius), its
// vertices toward (1, 1, 1), (-1, -1, 1), (-1, 1, -1) and (1, -1, -1).
struct Tetrahedron {
  static constexpr const char* kName = "tetrahedron";
  static constexpr ParamSpec kParams[] = {
      {"radius",
       ParamType::Float,
       {0.5f},
       0.0f,
       kNoMax,
       kExclusiveMin,
       "distance from the centre to each face"},
  };
  static float boundingRadius(const float* prm) { return 3.0f * prm[0] * 1.0001f; }
  template <bool kInfo, class F>
  RM_HD static F distance(const Vec3<F>& p, const float* prm, SurfaceInfo<F>&) {
    constexpr float k = 0.57735027f;
    const F a = (p.x + p.y - p.z) * F(k), b = (-p.x - p.y - p.z) * F(k);
    const F c = (p.x - p.y + p.z) * F(k), d = (-p.x + p.y + p.z) * F(k);
    return max(max(a, b), max(c, d)) - F(prm[0]);
  }
};

// The regular octahedron, faces at distance `radius` from the centre (Quilez's, exact).
struct Octahedron {
  static constexpr const char* kName = "octahedron";
  static constexpr ParamSpec kParams[] = {
      {"radius",
       ParamType::Float,
       {0.5f},
       0.0f,
       kNoMax,
       kExclusiveMin,
       "distance from the centre to each face"},
  };
  static float boundingRadius(const float* prm) { return 1.7320508f * prm[0] * 1.0001f; }
  template <bool kInfo, class F>
  RM_HD static F distance(const Vec3<F>& pw, const float* prm, SurfaceInfo<F>&) {
    const float s = prm[0] * 1.7320508f;  // Quilez's size: the vertices' distance
    const Vec3<F> p = abs(pw);
    const F m = p.x + p.y + p.z - F(s);
    const auto cx = F(3.0f) * p.x < m, cy = F(3.0f) * p.y < m, cz = F(3.0f) * p.z < m;
    // q: p's coordinates rotated so that the chosen one comes first.
    const F qx = select(cx, p.x, select(cy, p.y, p.z));
    const F qy = select(cx, p.y, select(cy, p.z, p.x));
    const F qz = select(cx, p.z, select(cy, p.x, p.y));
    const F k = clamp(F(0.5f) * (qz - qy + F(s)), F(0.0f), F(s));
    const F edge = sqrt(qx * qx + (qy - F(s) + k) * (qy - F(s) + k) + (qz - k) * (qz - k));
    return select(cx | cy | cz, edge, m * F(0.57735027f));
  }
};

// The regular dodecahedron, faces at distance `radius` from the centre.
struct Dodecahedron {
  static constexpr const char* kName = "dodecahedron";
  static constexpr ParamSpec kParams[] = {
      {"radius",
       ParamType::Float,
       {0.5f},
       0.0f,
       kNoMax,
       kExclusiveMin,
       "distance from the centre to each face"},
  };
  static float boundingRadius(const float* prm) { return 1.2584096f * prm[0] * 1.0001f; }
  template <bool kInfo, class F>
  RM_HD static F distance(const Vec3<F>& p, const float* prm, SurfaceInfo<F>&) {
    constexpr float n = 0.52573111f, m = solids::kPhi * 0.52573111f;  // (0, 1, phi) / |.|
    static constexpr float normals[3][3] = {{0.0f, n, m}, {n, m, 0.0f}, {m, 0.0f, n}};
    return solids::planes(p, normals, prm[0]);
  }
};

// The regular icosahedron, faces at distance `radius` from the centre.
struct Icosahedron {
  static constexpr const char* kName = "icosahedron";
  static constexpr ParamSpec kParams[] = {
      {"radius",
       ParamType::Float,
       {0.5f},
       0.0f,
       kNoMax,
       kExclusiveMin,
       "distance from the centre to each face"},
  };
  static float boundingRadius(const float* prm) { return 1.2584096f * prm[0] * 1.0001f; }
  template <bool kInfo, class F>
  RM_HD static F distance(const Vec3<F>& p, const float* prm, SurfaceInfo<F>&) {
    constexpr float k = 0.57735027f, a = 0.35682209f, b = 0.93417236f;  // (0, 1/phi, phi) / sqrt 3
    static constexpr float normals[4][3] = {{k, k, k}, {0.0f, a, b}, {a, b, 0.0f}, {b, 0.0f, a}};
    return solids::planes(p, normals, prm[0]);
  }
};

// The region between two corners, any side of which may be open (fogleman/sdf's slab): lo..hi
// along each axis, a bound of 1e9 or more meaning none.
struct Slab {
  static constexpr const char* kName = "slab";
  static constexpr ParamSpec kParams[] = {
      {"lo", ParamType::Vec3, {-1e9f, -1e9f, -0.5f}, kNoMin, kNoMax, 0, "lowest corner"},
      {"hi", ParamType::Vec3, {1e9f, 1e9f, 0.5f}, kNoMin, kNoMax, 0, "highest corner"},
  };
  static std::string check(const float* prm) {
    for (int i = 0; i < 3; ++i)
      if (!(prm[3 + i] > prm[i])) return "each of hi must be above lo";
    return {};
  }
  static float boundingRadius(const float* prm) {
    float r2 = 0.0f;
    for (int i = 0; i < 6; ++i) {
      if (::fabsf(prm[i]) >= 1e8f) return -1.0f;
      r2 = ::fmaxf(r2, prm[i] * prm[i]);
    }
    return ::sqrtf(3.0f * r2);
  }
  template <bool kInfo, class F>
  RM_HD static F distance(const Vec3<F>& p, const float* prm, SurfaceInfo<F>&) {
    const Vec3<F> q(max(F(prm[0]) - p.x, p.x - F(prm[3])), max(F(prm[1]) - p.y, p.y - F(prm[4])),
                    max(F(prm[2]) - p.z, p.z - F(prm[5])));
    return length(max(q, F(0.0f))) + min(maxComponent(q), F(0.0f));
  }
};

}  // namespace rm
