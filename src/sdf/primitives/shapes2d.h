// Flat shapes in the xy plane: a circle, a rectangle, a polygon and text. Each is, in 3D, the
// endless prism along z its outline sweeps (the distance ignores z); `extrude` gives it a
// thickness and `revolve` spins it about the z axis (the scene format's modifiers), which make it
// a solid to render or mesh. The polygon's and the text's outlines are edges in the shape's extra
// parameters, as many as the outline has (the parser makes them; text from a font's outlines by
// FreeType, scene/text_outline.cpp). Distances after Inigo Quilez, "2D distance functions"
// (https://iquilezles.org/articles/distfunctions2d/): exact; the polygon's sign by the crossing
// rule over all its edges, so holes (a letter's counter) and several contours work.
#pragma once

#include <math.h>

#include "sdf/shape.h"

namespace rm {

namespace flat {

// Edges (x0, y0, x1, y1 each) after their count: the distance to the nearest, negative inside
// (an odd number of crossings of the ray toward +x).
template <class F>
RM_HD inline F edges(const Vec3<F>& p, const float* e) {
  const int n = static_cast<int>(e[0]);
  F d2(1e30f), s(1.0f);
  for (int i = 0; i < n; ++i) {
    const float* q = e + 1 + 4 * i;
    const F ex(q[2] - q[0]), ey(q[3] - q[1]);
    const F wx = p.x - F(q[0]), wy = p.y - F(q[1]);
    const float ee = (q[2] - q[0]) * (q[2] - q[0]) + (q[3] - q[1]) * (q[3] - q[1]);
    const F t = clamp((wx * ex + wy * ey) * F(1.0f / (ee > 0.0f ? ee : 1.0f)), F(0.0f), F(1.0f));
    const F bx = wx - ex * t, by = wy - ey * t;
    d2 = min(d2, bx * bx + by * by);
    // The edge crosses the horizontal line through p to its right.
    const auto up = p.y >= F(q[1]), down = p.y<F(q[3]), left = ex * wy> ey * wx;
    const auto cross = (up & down & left) | ((!up) & (!down) & (!left));
    s = select(cross, -s, s);
  }
  return s * sqrt(d2);
}

// The largest distance of an edge's end from the origin.
inline float edgesRadius(const float* e) {
  float r2 = 0.0f;
  for (int i = 0; i < 2 * static_cast<int>(e[0]); ++i)
    r2 = ::fmaxf(r2, e[1 + 2 * i] * e[1 + 2 * i] + e[2 + 2 * i] * e[2 + 2 * i]);
  return ::sqrtf(r2);
}

}  // namespace flat

struct Circle {
  static constexpr const char* kName = "circle";
  static constexpr bool kFlat = true;
  static constexpr ParamSpec kParams[] = {
      {"radius", ParamType::Float, {0.5f}, 0.0f, kNoMax, kExclusiveMin, "radius"},
  };
  static float flatRadius(const float* prm) { return prm[0]; }
  template <bool kInfo, class F>
  RM_HD static F distance(const Vec3<F>& p, const float* prm, SurfaceInfo<F>&) {
    return sqrt(p.x * p.x + p.y * p.y) - F(prm[0]);
  }
};

// A rectangle centred at the origin, its sides along x and y.
struct Rectangle {
  static constexpr const char* kName = "rectangle";
  static constexpr bool kFlat = true;
  static constexpr ParamSpec kParams[] = {
      {"width", ParamType::Float, {1.0f}, 0.0f, kNoMax, kExclusiveMin, "the side along x"},
      {"height", ParamType::Float, {0.5f}, 0.0f, kNoMax, kExclusiveMin, "the side along y"},
  };
  static float flatRadius(const float* prm) {
    return 0.5f * ::sqrtf(prm[0] * prm[0] + prm[1] * prm[1]);
  }
  template <bool kInfo, class F>
  RM_HD static F distance(const Vec3<F>& p, const float* prm, SurfaceInfo<F>&) {
    const F qx = abs(p.x) - F(0.5f * prm[0]), qy = abs(p.y) - F(0.5f * prm[1]);
    const F ox = max(qx, F(0.0f)), oy = max(qy, F(0.0f));
    return sqrt(ox * ox + oy * oy) + min(max(qx, qy), F(0.0f));
  }
};

// A polygon (or several: its `points` or `contours`), grown by `offset` for rounded corners.
struct Polygon {
  static constexpr const char* kName = "polygon";
  static constexpr bool kFlat = true;
  static constexpr bool kVariableExtras = true;
  static constexpr ParamSpec kParams[] = {
      {"offset",
       ParamType::Float,
       {0.0f},
       0.0f,
       kNoMax,
       0,
       "grows the outline by this, rounding its corners"},
  };
  static float flatRadius(const float* prm) { return flat::edgesRadius(prm + 1) + prm[0]; }
  template <bool kInfo, class F>
  RM_HD static F distance(const Vec3<F>& p, const float* prm, SurfaceInfo<F>&) {
    return flat::edges(p, prm + 1) - F(prm[0]);
  }
};

// A line of text in a font's outlines, its baseline along x through the origin, centred on it.
struct Text {
  static constexpr const char* kName = "text";
  static constexpr bool kFlat = true;
  static constexpr bool kVariableExtras = true;
  static constexpr ParamSpec kParams[] = {
      {"size",
       ParamType::Float,
       {1.0f},
       0.0f,
       kNoMax,
       kExclusiveMin,
       "the font's size (its em square's side)"},
  };
  static float flatRadius(const float* prm) { return flat::edgesRadius(prm + 1); }
  template <bool kInfo, class F>
  RM_HD static F distance(const Vec3<F>& p, const float* prm, SurfaceInfo<F>&) {
    return flat::edges(p, prm + 1);
  }
};

}  // namespace rm
