// The formula steps (step_api.h) an iteration program may use, in one list: the parser finds a
// step's kind here by name, and the estimator dispatches on its index. A new formula: its own
// header in this folder, and one line in Steps below (keep the order: it is the step's code).
#pragma once

#include "sdf/fractals/mandelbulber/mandelbox.h"

namespace rm::mbf {

template <class... S>
struct StepList {
  static constexpr int kCount = sizeof...(S);
};

using Steps = StepList<Mandelbox>;

// The iteration program's op code of step k of the list.
constexpr int kFirstOp = 64;

namespace detail {
template <bool kW, class F, class S0, class... S>
RM_HD RM_INLINE void applyAt(int k, const float* q, Vec3<F>& z, F& w, F& dr, const Vec3<F>& c,
                             int i) {
  if (k == 0) {
    S0::template apply<kW>(q, z, w, dr, c, i);
    return;
  }
  if constexpr (sizeof...(S) > 0) applyAt<kW, F, S...>(k - 1, q, z, w, dr, c, i);
}
template <bool kW, class F, class... S>
RM_HD RM_INLINE void applyList(StepList<S...>, int k, const float* q, Vec3<F>& z, F& w, F& dr,
                               const Vec3<F>& c, int i) {
  applyAt<kW, F, S...>(k, q, z, w, dr, c, i);
}
template <class... S>
constexpr bool usesW(StepList<S...>, int k) {
  const bool w[] = {S::kUsesW...};
  return k >= 0 && k < static_cast<int>(sizeof...(S)) && w[k];
}
}  // namespace detail

// Applies step k of the list.
template <bool kW, class F>
RM_HD RM_INLINE void apply(int k, const float* q, Vec3<F>& z, F& w, F& dr, const Vec3<F>& c,
                           int i) {
  detail::applyList<kW>(Steps{}, k, q, z, w, dr, c, i);
}

// Whether step k can give the orbit a fourth component.
constexpr bool usesW(int k) { return detail::usesW(Steps{}, k); }

}  // namespace rm::mbf
