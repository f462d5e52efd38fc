// The formula steps (step_api.h) an iteration program may use, in one list: the parser finds a
// step's kind here by name, and the estimator dispatches on its index. A new formula: its own
// header in this folder, and one line in Steps below (keep the order: it is the step's code).
#pragma once

#include <tuple>
#include <type_traits>
#include <utility>

#include "sdf/fractals/mandelbulber/abox_mod11.h"
#include "sdf/fractals/mandelbulber/abs_add_tglad_fold.h"
#include "sdf/fractals/mandelbulber/add_c_permuted.h"
#include "sdf/fractals/mandelbulber/aexion.h"
#include "sdf/fractals/mandelbulber/amazing_surf_mod2.h"
#include "sdf/fractals/mandelbulber/benesi.h"
#include "sdf/fractals/mandelbulber/benesi_pine_tree.h"
#include "sdf/fractals/mandelbulber/benesi_transform.h"
#include "sdf/fractals/mandelbulber/box_fold_bulb_pow2.h"
#include "sdf/fractals/mandelbulber/box_fold_bulb_pow2_v2.h"
#include "sdf/fractals/mandelbulber/box_fold_value.h"
#include "sdf/fractals/mandelbulber/bristorbrot.h"
#include "sdf/fractals/mandelbulber/generalized_fold_box.h"
#include "sdf/fractals/mandelbulber/hypercomplex.h"
#include "sdf/fractals/mandelbulber/jos_kleinian.h"
#include "sdf/fractals/mandelbulber/kaleidoscopic_ifs.h"
#include "sdf/fractals/mandelbulber/mandelbox.h"
#include "sdf/fractals/mandelbulber/mandelbulb_kali_multi.h"
#include "sdf/fractals/mandelbulber/mandelbulb_latitude.h"
#include "sdf/fractals/mandelbulber/mandelbulb_power2.h"
#include "sdf/fractals/mandelbulber/menger_mod1.h"
#include "sdf/fractals/mandelbulber/menger_smooth.h"
#include "sdf/fractals/mandelbulber/menger_sponge.h"
#include "sdf/fractals/mandelbulber/msltoe_donut.h"
#include "sdf/fractals/mandelbulber/pseudo_kleinian.h"
#include "sdf/fractals/mandelbulber/pseudo_kleinian_mod2.h"
#include "sdf/fractals/mandelbulber/pseudo_kleinian_pre.h"
#include "sdf/fractals/mandelbulber/pseudo_kleinian_std.h"
#include "sdf/fractals/mandelbulber/quaternion.h"
#include "sdf/fractals/mandelbulber/quaternion4d.h"
#include "sdf/fractals/mandelbulber/riemann_sphere_msltoe_v1.h"
#include "sdf/fractals/mandelbulber/rotation_vary.h"
#include "sdf/fractals/mandelbulber/sin_cos_max.h"
#include "sdf/fractals/mandelbulber/spherical_invert.h"
#include "sdf/fractals/mandelbulber/surf_fold_multi.h"
#include "sdf/fractals/mandelbulber/xenodreambuie.h"

namespace rm::mbf {

template <class... S>
struct StepList {
  static constexpr int kCount = sizeof...(S);
};

using Steps =
    StepList<Mandelbox, PseudoKleinian, PseudoKleinianPre, BenesiTransform, PseudoKleinianStd,
             PseudoKleinianMod2, AddCPermuted, AmazingSurfMod2, AboxMod11, JosKleinian,
             BoxFoldBulbPow2Folds, BoxFoldBulbPow2V2, Bristorbrot, BenesiPineTree, Benesi,
             RiemannSphereMsltoeV1, MsltoeDonut, Quaternion4d, MandelbulbKaliMulti, MengerSmooth,
             SphericalInvert, SinCosMax, SurfFoldMulti, RotationVary, BoxFoldValue, AbsAddTgladFold,
             MengerSponge, IfsFold, KaleidoscopicIfs, MandelbulbLatitude, MandelbulbPower2,
             Hypercomplex, Quaternion, BoxFoldBulbPow2, Xenodreambuie, Aexion, GeneralizedFoldBox,
             MengerMod1, MandelboxRotatedFold>;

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

// Applies step k of the list: one out-of-line dispatcher for each lane type, so that the many
// places that run a program of any steps share one copy of every step's code.
template <bool kW, class F>
RM_HD RM_NOINLINE void apply(int k, const float* q, Vec3<F>& z, F& w, F& dr, const Vec3<F>& c,
                             int i) {
  detail::applyList<kW>(Steps{}, k, q, z, w, dr, c, i);
}

// Step K of the list, as a type (for loops with the step fixed: inlined there).
template <int K, class... S>
auto stepAt(StepList<S...>) -> std::tuple_element_t<K, std::tuple<S...>>;
template <int K>
using StepAt = decltype(stepAt<K>(Steps{}));

// The steps that have a loop of their own (the estimator with the step fixed at compile time, no
// dispatch: about 2.5 times faster) when a program is the step alone or the step and its
// constant: the most common single formulas of Mandelbulber's example library. Each one adds
// about a second of build time per lane type; the others run through the dispatcher.
using LoopSteps = StepList<Mandelbox, KaleidoscopicIfs, MengerSponge, MandelbulbLatitude,
                           MandelbulbPower2, Hypercomplex, Xenodreambuie, PseudoKleinian>;

// The index of step T in the list.
template <class T, class... S>
constexpr int indexIn(StepList<S...>) {
  int i = 0;
  bool found = false;
  ((found = found || std::is_same_v<T, S>, i += found ? 0 : 1), ...);
  return found ? i : -1;
}

namespace detail {
template <class Body, class... L>
RM_HD RM_INLINE bool withLoopStep(int k, const Body& body, StepList<L...>) {
  return ((k == indexIn<L>(Steps{})
               ? (body(std::integral_constant<int, indexIn<L>(Steps{})>()), true)
               : false) ||
          ...);
}
}  // namespace detail

// Calls body(std::integral_constant<int, k>()) if step k of the list has a loop of its own (a
// compile-time index, for loops with the step fixed); false if not.
template <class Body>
RM_HD RM_INLINE bool withStep(int k, const Body& body) {
  return detail::withLoopStep(k, body, LoopSteps{});
}

// Whether step k can give the orbit a fourth component.
constexpr bool usesW(int k) { return detail::usesW(Steps{}, k); }

}  // namespace rm::mbf
