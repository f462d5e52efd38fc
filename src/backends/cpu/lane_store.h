// States kept by lane for the packet tracer. A state (MarchState, ShadowRay, SurfacePoint,
// PathRay, SampleResult: any struct of the kernel with `zip` and `zipOptional` member lists, as
// render/march.h's MarchState) is stored member by member, one value per lane of a lane group in
// memory, so that the same struct moves as a whole between three forms: a packet state (State<P>,
// what the stages compute on a lane group), one lane of it (State<float>, what the stages compute
// per ray), and memory (State<LaneArray>). No member is named here: a new member of a state is
// kept the day it is added to its list.
#pragma once

#include <cstdint>
#include <vector>

#include "core/twin_lanes.h"
#include "core/vec.h"

namespace rm {

// One value per lane of a group, in memory.
struct alignas(64) LaneArray {
  float v[kTwinWidth];
};
struct alignas(64) LaneMaskArray {
  float v[kTwinWidth];  // 1: set
};
// For MaskOf<LaneArray> only (a state's mask members); declared, never called.
LaneMaskArray operator<(const LaneArray&, const LaneArray&);

namespace lanes {

using P = TwinPack;
using M = TwinMask;
inline constexpr int W = kTwinWidth;

// The moves of one member, for every form a member takes (float, mask, and Vec3 of float).
inline void setLane(LaneArray& a, int i, float v) { a.v[i] = v; }
inline void setLane(LaneMaskArray& a, int i, bool m) { a.v[i] = m ? 1.0f : 0.0f; }
inline void getLane(float& out, const LaneArray& a, int i) { out = a.v[i]; }
inline void getLane(bool& out, const LaneMaskArray& a, int i) { out = a.v[i] != 0.0f; }
inline void loadFrom(P& out, const LaneArray& a) { out = P::load(a.v); }
inline void loadFrom(M& out, const LaneMaskArray& a) { out = P::load(a.v) != P(0.0f); }
inline void storeTo(LaneArray& a, const P& v) { v.store(a.v); }
inline void storeTo(LaneMaskArray& a, const M& m) { select(m, P(1.0f), P(0.0f)).store(a.v); }
template <class A>
inline void copyLane(A& to, int i, const A& from, int j) {
  to.v[i] = from.v[j];
}

template <class A, class V>
inline void setLane(Vec3<A>& a, int i, const Vec3<V>& v) {
  setLane(a.x, i, v.x), setLane(a.y, i, v.y), setLane(a.z, i, v.z);
}
template <class V, class A>
inline void getLane(Vec3<V>& out, const Vec3<A>& a, int i) {
  getLane(out.x, a.x, i), getLane(out.y, a.y, i), getLane(out.z, a.z, i);
}
template <class V, class A>
inline void loadFrom(Vec3<V>& out, const Vec3<A>& a) {
  loadFrom(out.x, a.x), loadFrom(out.y, a.y), loadFrom(out.z, a.z);
}
template <class A, class V>
inline void storeTo(Vec3<A>& a, const Vec3<V>& v) {
  storeTo(a.x, v.x), storeTo(a.y, v.y), storeTo(a.z, v.z);
}
template <class A>
inline void copyLane(Vec3<A>& to, int i, const Vec3<A>& from, int j) {
  copyLane(to.x, i, from.x, j), copyLane(to.y, i, from.y, j), copyLane(to.z, i, from.z, j);
}

// The moves of a whole state: fn over the members of State's lists, the optional ones too where
// `optional` (the scene uses them; elsewhere they are left as they are, as no stage reads them).
template <template <class> class State, class A, class B, class Fn>
inline void zipMembers(A& a, B& b, bool optional, Fn&& fn) {
  State<float>::zip(a, b, fn);
  if (optional) State<float>::zipOptional(a, b, fn);
}
template <template <class> class State>
inline void getLane(State<float>& x, const State<LaneArray>& a, int i, bool optional) {
  zipMembers<State>(x, a, optional, [i](auto& v, const auto& l) { getLane(v, l, i); });
}
template <template <class> class State>
inline void setLane(State<LaneArray>& a, int i, const State<float>& x, bool optional) {
  zipMembers<State>(a, x, optional, [i](auto& l, const auto& v) { setLane(l, i, v); });
}
template <template <class> class State>
inline void loadFrom(State<P>& x, const State<LaneArray>& a, bool optional) {
  zipMembers<State>(x, a, optional, [](auto& v, const auto& l) { loadFrom(v, l); });
}
template <template <class> class State>
inline void storeTo(State<LaneArray>& a, const State<P>& x, bool optional) {
  zipMembers<State>(a, x, optional, [](auto& l, const auto& v) { storeTo(l, v); });
}
template <template <class> class State>
inline void copyLane(State<LaneArray>& to, int i, const State<LaneArray>& from, int j,
                     bool optional) {
  zipMembers<State>(to, from, optional, [i, j](auto& t, const auto& f) { copyLane(t, i, f, j); });
}

}  // namespace lanes

// States 0..n-1 of one kind by lane: group g holds states gW..gW+W-1. Optional members are kept
// only where the store is reset with `optional`.
template <template <class> class State>
class LaneStore {
 public:
  static constexpr int W = lanes::W;
  using P = lanes::P;

  // Room for states 0..n-1 (and the rest of the last group); growing loses what was kept.
  void reset(int n, bool optional) {
    const size_t groups = static_cast<size_t>((n + W - 1) / W);
    if (groups_.size() < groups) groups_.resize(groups);
    optional_ = optional;
  }
  // The group of lanes holding states gW..gW+W-1, to read one member without the others.
  const State<LaneArray>& group(int g) const { return groups_[static_cast<size_t>(g)]; }

  State<float> get(int i) const {
    State<float> x;
    lanes::getLane<State>(x, groups_[static_cast<size_t>(i / W)], i % W, optional_);
    return x;
  }
  void set(int i, const State<float>& x) {
    lanes::setLane<State>(groups_[static_cast<size_t>(i / W)], i % W, x, optional_);
  }
  State<P> load(int g) const {
    State<P> x;
    lanes::loadFrom<State>(x, groups_[static_cast<size_t>(g)], optional_);
    return x;
  }
  void store(int g, const State<P>& x) {
    lanes::storeTo<State>(groups_[static_cast<size_t>(g)], x, optional_);
  }
  // The states index[0..W-1] as one packet state.
  State<P> gather(const int32_t* index) const {
    State<LaneArray> lanes;
    for (int i = 0; i < W; ++i)
      lanes::copyLane<State>(lanes, i, groups_[static_cast<size_t>(index[i] / W)], index[i] % W,
                             optional_);
    State<P> x;
    lanes::loadFrom<State>(x, lanes, optional_);
    return x;
  }

 private:
  std::vector<State<LaneArray>> groups_;
  bool optional_ = false;
};

}  // namespace rm
