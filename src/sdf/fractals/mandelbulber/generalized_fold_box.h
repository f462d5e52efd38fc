// Mandelbulber 2's "Generalized Fold Box" (its formula 37): the Mandelbox with its box fold
// replaced by a fold about a polyhedron (tetrahedron, cube, octahedron, dodecahedron, octahedron
// and cube, icosahedron, hexagonal and pentagonal prisms) whose faces lie at `solid` from the
// origin: a point outside is reflected through the nearest face, edge (a rotation line) or corner
// (an inversion point) of it, a layer `melt` thick left alone; then the Mandelbox's sphere fold
// about an offset, its main rotation and scale, dr |scale| + 1.
// Source: David Greenwood's generalized box fold ("Generalized box folding", fractalforums.com,
// 2014), as in Mandelbulber 2.20's GeneralizedFoldBoxIteration (src/fractal_formulas.cpp) and
// its face normals (src/fractal.cpp, genFoldBox).
#pragma once

#include "sdf/fractals/mandelbulber/common.h"

namespace rm::mbf {

// The face normals of Mandelbulber's generalized fold box types 0..7, and their count.
RM_HD inline int foldBoxSides(int type) {
  constexpr int kSides[8] = {4, 6, 8, 12, 14, 20, 8, 7};
  return kSides[type];
}
RM_HD inline Vec3f foldBoxNormal(int type, int k) {
  constexpr float i3 = 0.577350269189625765f;  // 1 / sqrt(3)
  constexpr float b = 0.525731112119133606f;   // 1 / sqrt(phi^2 + 1)
  constexpr float ab = 0.850650808352039932f;  // phi b
  constexpr float c = 0.934172358962715696f;   // phi / sqrt(3)
  constexpr float d = 0.356822089773089932f;   // 1 / (phi sqrt(3))
  // The eight (+-1, +-1, +-1) / sqrt(3) in Mandelbulber's order, the six axes, the dodecahedron's
  // and the icosahedron's others, the prisms' sides (cos, sin of k 60 and k 72 degrees).
  constexpr float kCorner[8][3] = {{i3, i3, -i3}, {i3, -i3, i3},  {-i3, i3, i3},  {-i3, -i3, -i3},
                                   {i3, i3, i3},  {-i3, -i3, i3}, {-i3, i3, -i3}, {i3, -i3, -i3}};
  constexpr float kAxis[6][3] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                 {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  constexpr float kDodeca[12][3] = {{0, b, ab}, {0, b, -ab}, {0, -b, ab}, {0, -b, -ab},
                                    {b, ab, 0}, {b, -ab, 0}, {-b, ab, 0}, {-b, -ab, 0},
                                    {ab, 0, b}, {-ab, 0, b}, {ab, 0, -b}, {-ab, 0, -b}};
  constexpr float kIcosa[12][3] = {{0, d, c}, {0, d, -c}, {0, -d, c}, {0, -d, -c},
                                   {c, 0, d}, {c, 0, -d}, {-c, 0, d}, {-c, 0, -d},
                                   {d, c, 0}, {d, -c, 0}, {-d, c, 0}, {-d, -c, 0}};
  constexpr float kHex[6][2] = {
      {1.0f, 0.0f},  {0.5f, 0.866025403784438647f},   {-0.5f, 0.866025403784438647f},
      {-1.0f, 0.0f}, {-0.5f, -0.866025403784438647f}, {0.5f, -0.866025403784438647f}};
  constexpr float kPent[5][2] = {{1.0f, 0.0f},
                                 {0.309016994374947424f, 0.951056516295153572f},
                                 {-0.809016994374947424f, 0.587785252292473129f},
                                 {-0.809016994374947424f, -0.587785252292473129f},
                                 {0.309016994374947424f, -0.951056516295153572f}};
  const auto v = [](const float* p) { return Vec3f(p[0], p[1], p[2]); };
  switch (type) {
    case 1:  // cube
      return v(kAxis[k]);
    case 3:  // dodecahedron
      return v(kDodeca[k]);
    case 4:  // octahedron and cube
      return k < 8 ? v(kCorner[k]) : v(kAxis[k - 8]);
    case 5:  // icosahedron
      return k < 8 ? v(kCorner[k]) : v(kIcosa[k - 8]);
    case 6:  // hexagonal prism
    case 7:  // pentagonal prism
      if (k < 2) return v(kAxis[4 + k]);
      return type == 6 ? Vec3f(kHex[k - 2][0], kHex[k - 2][1], 0.0f)
                       : Vec3f(kPent[k - 2][0], kPent[k - 2][1], 0.0f);
    default:  // 0: tetrahedron, 2: octahedron
      return v(kCorner[k]);
  }
}

struct GeneralizedFoldBox {
  static constexpr const char* kName = "generalized_fold_box";
  static constexpr const char* kDoc =
      "Mandelbulber's Generalized Fold Box: the Mandelbox with a fold about a polyhedron "
      "(type, solid, melt)";
  static constexpr int kFloats = 22;
  static constexpr bool kUsesW = false;  // it scales w (4D, as Mandelbulber), never starts it

  // q: scale, solid, melt, as encodeSphereScale (common.h) from q[3], type, melt^2.
  static void encode(StepArgs& a, float* q) {
    encodeSphereScale(a, q);
    q[1] = a.number("solid", 1.0f, -1e6f, 1e6f);
    q[2] = a.number("melt", 0.0f, -1e6f, 1e6f);
    q[19] = static_cast<float>(a.integer("type", 0, 0, 7));
    q[20] = q[2] * q[2];
  }

  // The nearest face (least a = (solid - dot(y, n)) / dot(l, n) over the faces with
  // dot(l, n) > 0 and a below 1) that cuts the segment y + l a, a in (0, 1], skipping faces
  // skipA and skipB; its index (-1: none), a and normal. As Mandelbulber's three searches.
  template <class F>
  RM_HD RM_INLINE static void nearest(int type, int sides, float solid, const Vec3<F>& y,
                                      const Vec3<F>& l, const F& skipA, const F& skipB, F& side,
                                      F& a, Vec3<F>& n) {
    side = F(-1.0f), a = F(1.0f), n = Vec3<F>(F(0.0f));
    for (int i = 0; i < sides; ++i) {
      const Vec3f nf = foldBoxNormal(type, i);
      const Vec3<F> ni{F(nf.x), F(nf.y), F(nf.z)};
      const F fi(static_cast<float>(i));
      const F b = F(solid) - dot(y, ni);
      const F c = dot(l, ni);
      const auto m = (skipA != fi) & (skipB != fi) & (c > F(0.0f)) & (a * c > b);
      a = select(m, b / c, a);
      side = select(m, fi, side);
      n = select(m, ni, n);
    }
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F& w, F& dr, const Vec3<F>&, int) {
    const int type = static_cast<int>(q[19]);
    const int sides = foldBoxSides(type);
    const float solid = q[1];
    const F none(-1.0f), zero(0.0f);
    F sideM, a;
    Vec3<F> nm;
    nearest(type, sides, solid, Vec3<F>(zero), z, none, none, sideM, a, nm);
    // The mirror point, then a second face cut by the segment from nm to it: an edge.
    const Vec3<F> xm = z - nm * (dot(z, nm) - F(solid));
    Vec3<F> l = xm - nm;
    F sideR;
    Vec3<F> nr;
    nearest(type, sides, solid, nm, l, sideM, none, sideR, a, nr);
    const Vec3<F> xmr = nm + l * a;
    Vec3<F> lr = cross(nm, nr);
    F t = (dot(z, lr) - dot(xmr, lr)) / max(dot(lr, lr), F(1e-30f));
    lr = select(t < zero, -lr, lr);
    t = abs(t);
    const Vec3<F> xr = xmr + lr * t;
    // A third face cut by the segment from the edge's point to its nearest to z: a corner.
    l = xr - xmr;
    F sideI;
    Vec3<F> ni;
    nearest(type, sides, solid, xmr, l, sideM, sideR, sideI, a, ni);
    const Vec3<F> xi = xmr + l * a;
    const Vec3<F> target = select(sideR < zero, xm, select(sideI < zero, xr, xi));
    const Vec3<F> d = target - z;
    const F d2 = dot(d, d);
    const F mag = sqrt(d2);
    const auto fold = (sideM >= zero) & (d2 > F(q[20]));
    z = select(fold, z + d * (F(2.0f) * (mag - F(q[2])) / (mag + F(1e-8f))), z);
    sphereFoldScale<kW>(q, z, w, dr, dot(z, z));
  }
};

}  // namespace rm::mbf
