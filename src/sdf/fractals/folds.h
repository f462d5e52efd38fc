// Pieces shared by the fractal estimators (menger.h, mandelbox.h, iteration_program.h): per-lane
// sorts and reflections, and an escape-time orbit's bookkeeping, written once.
#pragma once

#include "core/vec.h"
#include "sdf/shape.h"

namespace rm::fold {

// Sorts the three values descending (a >= b >= c), lane by lane.
template <class F>
RM_HD inline void sortDescending(F& a, F& b, F& c) {
  F t = min(a, b);
  a = max(a, b);
  b = t;
  t = min(b, c);
  b = max(b, c);
  c = t;
  t = min(a, b);
  a = max(a, b);
  b = t;
}

// Reflects (a, b) across the plane a + s b = 0 (s = 1: a + b = 0; s = -1: a = b) where the point
// is on its negative side: (a, b) becomes (-s b, -s a).
template <class F>
RM_HD inline void reflectPair(F& a, F& b, float s) {
  const auto m = a + b * F(s) < F(0.0f);
  const F t = a;
  a = select(m, b * F(-s), a);
  b = select(m, t * F(-s), b);
}

// An escape-time orbit's bookkeeping, lane by lane: which lanes still iterate, and for shading
// (kInfo) the orbit trap (the least |z|^2) and the iterations run.
template <bool kInfo, class F>
struct Escape {
  MaskOf<F> active = F(0.0f) == F(0.0f);
  F trap = F(1e30f), count = F(0.0f);
  // After an iteration whose orbit point has |z|^2 = m (kept only in active lanes): false when no
  // lane goes on.
  RM_HD bool next(const F& m, const F& bailout2) {
    if (kInfo) {
      trap = select(active, min(trap, m), trap);
      count = select(active, count + F(1.0f), count);
    }
    active = active & (m <= bailout2);
    return !none(active);
  }
  RM_HD void report(SurfaceInfo<F>& info) const {
    if (kInfo) {
      info.trap = sqrt(trap);
      info.iterations = count;
    }
  }
};

}  // namespace rm::fold
