// The packet tracer's lane state (src/backends/cpu/lane_store.h) is made from the kernel states'
// own member lists: the lists must name every member (else a member added to a state would be lost
// between the packet tracer's stages), and every move of a state by lane must keep its bits.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "backends/cpu/lane_store.h"
#include "render/sample.h"

namespace {

constexpr int W = rm::lanes::W;

// Whether a state's lists name all its members: the bytes they cover leave no gap a float would
// fit in (what is left is the padding after bools).
template <class F, class Lists>
bool listsCoverTheState(Lists lists) {
  F x{};
  std::vector<bool> covered(sizeof x, false);
  const char* base = reinterpret_cast<const char*>(&x);
  lists(x, x, [&](auto& m, const auto&) {
    const size_t at = static_cast<size_t>(reinterpret_cast<const char*>(&m) - base);
    for (size_t k = 0; k < sizeof m; ++k) covered[at + k] = true;
  });
  size_t gap = 0;
  for (size_t k = 0; k < sizeof x; ++k) {
    gap = covered[k] ? 0 : gap + 1;
    if (gap >= sizeof(float)) return false;
  }
  return true;
}

#define RM_ALL_LISTS(State)                                           \
  [](auto& a, auto& b, auto&& fn) {                                   \
    State<float>::zip(a, b, fn), State<float>::zipOptional(a, b, fn); \
  }

TEST(LaneStore, TheListsNameEveryMemberOfTheStatesKeptByLane) {
  EXPECT_TRUE(listsCoverTheState<rm::SurfacePoint<float>>(RM_ALL_LISTS(rm::SurfacePoint)));
  EXPECT_TRUE(listsCoverTheState<rm::PathRay<float>>(RM_ALL_LISTS(rm::PathRay)));
  EXPECT_TRUE(listsCoverTheState<rm::ShadowRay<float>>(RM_ALL_LISTS(rm::ShadowRay)));
  EXPECT_TRUE(listsCoverTheState<rm::SampleResult<float>>(RM_ALL_LISTS(rm::SampleResult)));
  // A march state is kept by what its later stages read; the refill moves all of it.
  EXPECT_TRUE(listsCoverTheState<rm::MarchState<float>>([](auto& a, auto& b, auto&& fn) {
    rm::MarchState<float>::zipFixed(a, b, fn), rm::MarchState<float>::zipChanging(a, b, fn);
    rm::MarchState<float>::zipGlow(a, b, fn);
  }));
  EXPECT_TRUE(listsCoverTheState<rm::ShadowState<float>>([](auto& a, auto& b, auto&& fn) {
    rm::ShadowState<float>::zipFixed(a, b, fn), rm::ShadowState<float>::zipChanging(a, b, fn);
  }));
  // And the check sees a member left out.
  EXPECT_FALSE(listsCoverTheState<rm::PathRay<float>>([](auto& a, auto& b, auto&& fn) {
    fn(a.origin, b.origin), fn(a.dir, b.dir), fn(a.go, b.go);
  }));
}

// State number i, every member a different value (masks alternating).
rm::SurfacePoint<float> numbered(int i) {
  rm::SurfacePoint<float> x{};
  float k = static_cast<float>(i) * 1000.0f;
  bool flag = (i & 1) != 0;
  const auto fill = [&](auto& m, const auto&) {
    if constexpr (sizeof m == sizeof(bool)) {
      std::memcpy(&m, &flag, sizeof m), flag = !flag;
    } else {
      float* f = reinterpret_cast<float*>(&m);
      for (size_t c = 0; c < sizeof m / sizeof(float); ++c) f[c] = (k += 1.25f);
    }
  };
  rm::SurfacePoint<float>::zip(x, x, fill), rm::SurfacePoint<float>::zipOptional(x, x, fill);
  return x;
}

bool sameBits(const rm::SurfacePoint<float>& a, const rm::SurfacePoint<float>& b) {
  bool same = true;
  const auto cmp = [&](const auto& x, const auto& y) { same &= !std::memcmp(&x, &y, sizeof x); };
  rm::SurfacePoint<float>::zip(a, b, cmp), rm::SurfacePoint<float>::zipOptional(a, b, cmp);
  return same;
}

// Lane by lane, a group as a packet state, and states gathered from anywhere come back as they
// went in.
TEST(LaneStore, KeepsEveryMemberBitForBitInEachForm) {
  const int n = 3 * W;
  rm::LaneStore<rm::SurfacePoint> store, copy;
  store.reset(n, true), copy.reset(n, true);
  for (int i = 0; i < n; ++i) store.set(i, numbered(i));
  for (int i = 0; i < n; ++i) EXPECT_TRUE(sameBits(store.get(i), numbered(i))) << i;
  for (int g = 0; g < 3; ++g) copy.store(g, store.load(g));
  for (int i = 0; i < n; ++i) EXPECT_TRUE(sameBits(copy.get(i), numbered(i))) << i;
  std::vector<int32_t> order(W);
  for (int i = 0; i < W; ++i) order[i] = (7 * i + 5) % n;
  copy.store(0, store.gather(order.data()));
  for (int i = 0; i < W; ++i) EXPECT_TRUE(sameBits(copy.get(i), numbered(order[i]))) << i;
}

}  // namespace
