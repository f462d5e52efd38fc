// Folds shared by the fractal estimators (menger.h, iteration_program.h): per-lane sorts and
// reflections written once.
#pragma once

#include "core/vec.h"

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

}  // namespace rm::fold
