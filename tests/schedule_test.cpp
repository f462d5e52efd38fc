// Work decomposition (uniform, recursive, dynamic, guided), the measured-cost estimator and the
// list-scheduling simulator.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "schedule/decomposition.h"
#include "schedule/simulator.h"

namespace {

using rm::schedule::CostEstimator;
using rm::schedule::DecomposeOptions;
using rm::schedule::Rect;
using rm::schedule::Strategy;
using rm::schedule::Task;

// A per-pixel cost map with O(1) rectangle sums (summed-area table).
class CostMap {
 public:
  // Background cost 1 per pixel; `hot` random disks cost `heat` per pixel more.
  CostMap(int w, int h, int hot, double heat, uint32_t seed)
      : w_(w), sat_((w + 1) * size_t(h + 1)) {
    std::mt19937 rng(seed);
    std::vector<std::tuple<double, double, double>> disks;
    for (int i = 0; i < hot; ++i) {
      std::uniform_real_distribution<double> ux(0, w), uy(0, h), ur(0.5, 0.3 * std::max(w, h) + 1);
      disks.emplace_back(ux(rng), uy(rng), ur(rng));
    }
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        double c = 1.0;
        for (auto [cx, cy, r] : disks)
          if ((x + 0.5 - cx) * (x + 0.5 - cx) + (y + 0.5 - cy) * (y + 0.5 - cy) < r * r) c += heat;
        at(x + 1, y + 1) = c + at(x, y + 1) + at(x + 1, y) - at(x, y);
      }
  }
  double operator()(const Rect& r) const {
    return at(r.x1, r.y1) - at(r.x0, r.y1) - at(r.x1, r.y0) + at(r.x0, r.y0);
  }

 private:
  double& at(int x, int y) { return sat_[size_t(y) * (w_ + 1) + x]; }
  double at(int x, int y) const { return sat_[size_t(y) * (w_ + 1) + x]; }
  int w_;
  std::vector<double> sat_;
};

// Every task non-empty and inside the image, and every pixel covered exactly once.
void expectExactCover(const std::vector<Task>& tasks, int w, int h, const std::string& what) {
  std::vector<uint8_t> count(size_t(w) * h, 0);
  for (const Task& t : tasks) {
    const Rect& r = t.rect;
    ASSERT_TRUE(r.x0 >= 0 && r.y0 >= 0 && r.x1 <= w && r.y1 <= h && r.x0 < r.x1 && r.y0 < r.y1)
        << what << ": bad rect " << r.x0 << "," << r.y0 << "-" << r.x1 << "," << r.y1;
    for (int y = r.y0; y < r.y1; ++y)
      for (int x = r.x0; x < r.x1; ++x) ++count[size_t(y) * w + x];
  }
  const auto bad = std::find_if(count.begin(), count.end(), [](uint8_t c) { return c != 1; });
  EXPECT_TRUE(bad == count.end()) << what << ": pixel " << (bad - count.begin()) % w << ","
                                  << (bad - count.begin()) / w << " covered "
                                  << int(bad == count.end() ? 1 : *bad) << " times";
}

std::string describe(int w, int h, const DecomposeOptions& o) {
  return std::string(rm::schedule::strategyName(o.strategy)) + " " + std::to_string(w) + "x" +
         std::to_string(h) + " grid " + std::to_string(o.uniformGrid) + " tile " +
         std::to_string(o.tileSize) + " ways " + std::to_string(o.splitWays) + " min " +
         std::to_string(o.minSize) + " div " + std::to_string(o.thresholdDivisor);
}

std::vector<std::pair<int, int>> testSizes() {
  std::vector<std::pair<int, int>> s = {{1, 1},   {1, 37},  {53, 1},  {2, 3},      {7, 7},
                                        {97, 89}, {64, 64}, {1, 300}, {1920, 1080}};
  std::mt19937 rng(4);
  std::uniform_int_distribution<int> d(1, 400);
  for (int i = 0; i < 12; ++i) s.emplace_back(d(rng), d(rng));
  return s;
}

bool sameTasks(const std::vector<Task>& a, const std::vector<Task>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (!(a[i].rect == b[i].rect) || a[i].estimate != b[i].estimate) return false;
  return true;
}

TEST(Decomposition, EveryStrategyCoversEveryPixelExactlyOnce) {
  uint32_t seed = 1;
  for (auto [w, h] : testSizes()) {
    const CostMap map(w, h, 3, 200.0, seed++);
    const CostEstimator cost = [&map](const Rect& r) { return map(r); };
    for (Strategy s : rm::schedule::allStrategies()) {
      std::vector<DecomposeOptions> variants;
      DecomposeOptions o;
      o.strategy = s;
      o.threads = 1;  // thread counts: RecursiveIsDeterministicAcrossThreadCounts
      variants.push_back(o);
      if (s == Strategy::Uniform)
        for (int g : {1, 3, 8, 13}) variants.push_back(o), variants.back().uniformGrid = g;
      if (s == Strategy::Dynamic || s == Strategy::Guided)
        for (int t : {1, 5, 16, 64})
          if (t > 1 || int64_t(w) * h <= 200000)
            variants.push_back(o), variants.back().tileSize = t;
      if (s == Strategy::Recursive)
        for (int ways : {2, 4})
          for (int minSize : {1, 4, 9}) {
            variants.push_back(o);
            variants.back().splitWays = ways;
            variants.back().minSize = minSize;
            variants.back().thresholdDivisor = 256;
          }
      for (const DecomposeOptions& v : variants) {
        const auto tasks = rm::schedule::decompose(w, h, v, cost);
        ASSERT_FALSE(tasks.empty()) << describe(w, h, v);
        expectExactCover(tasks, w, h, describe(w, h, v));
      }
    }
  }
}

TEST(Decomposition, UniformIsTheSeedsGrid) {
  DecomposeOptions o;
  o.strategy = Strategy::Uniform;
  o.uniformGrid = 8;
  const auto tasks = rm::schedule::decompose(1024, 1024, o, {});
  ASSERT_EQ(tasks.size(), 64u);
  for (size_t i = 0; i < tasks.size(); ++i) {
    const int col = int(i % 8), row = int(i / 8);  // row-major
    EXPECT_EQ(tasks[i].rect, (Rect{col * 128, row * 128, col * 128 + 128, row * 128 + 128}));
    EXPECT_EQ(tasks[i].estimate, 0.0);
  }
}

TEST(Decomposition, UniformSizesDifferByAtMostOnePixel) {
  DecomposeOptions o;
  o.strategy = Strategy::Uniform;
  for (auto [w, h] : testSizes()) {
    const auto tasks = rm::schedule::decompose(w, h, o, {});
    EXPECT_EQ(tasks.size(), size_t(std::min(w, 8)) * std::min(h, 8)) << w << "x" << h;
    int minW = w, maxW = 0, minH = h, maxH = 0;
    for (const Task& t : tasks) {
      minW = std::min(minW, t.rect.width()), maxW = std::max(maxW, t.rect.width());
      minH = std::min(minH, t.rect.height()), maxH = std::max(maxH, t.rect.height());
    }
    EXPECT_LE(maxW - minW, 1) << w << "x" << h;
    EXPECT_LE(maxH - minH, 1) << w << "x" << h;
    EXPECT_GE(minW, 1);
    EXPECT_GE(minH, 1);
  }
  // Smaller than the grid: fewer tasks, none empty.
  EXPECT_EQ(rm::schedule::decompose(5, 3, o, {}).size(), 15u);
  EXPECT_EQ(rm::schedule::decompose(1, 1, o, {}).size(), 1u);
}

TEST(Decomposition, DynamicTilesAreRowMajor) {
  DecomposeOptions o;
  o.strategy = Strategy::Dynamic;
  o.tileSize = 16;
  const auto tasks = rm::schedule::decompose(40, 20, o, {});
  const std::vector<Rect> expected = {{0, 0, 16, 16},  {16, 0, 32, 16},  {32, 0, 40, 16},
                                      {0, 16, 16, 20}, {16, 16, 32, 20}, {32, 16, 40, 20}};
  ASSERT_EQ(tasks.size(), expected.size());
  for (size_t i = 0; i < tasks.size(); ++i) EXPECT_EQ(tasks[i].rect, expected[i]) << i;
}

TEST(Decomposition, GuidedIsLargestFirstWithTiesInPositionOrder) {
  const int w = 300, h = 200;
  const CostMap map(w, h, 4, 50.0, 11);
  DecomposeOptions o;
  o.strategy = Strategy::Guided;
  o.tileSize = 16;
  const auto tasks = rm::schedule::decompose(w, h, o, [&](const Rect& r) { return map(r); });
  ASSERT_FALSE(tasks.empty());
  for (size_t i = 0; i < tasks.size(); ++i) EXPECT_DOUBLE_EQ(tasks[i].estimate, map(tasks[i].rect));
  for (size_t i = 1; i < tasks.size(); ++i)
    EXPECT_GE(tasks[i - 1].estimate, tasks[i].estimate) << i;

  // All estimates equal: the order is the dynamic (row-major) order.
  o.tileSize = 10;
  const auto flat = rm::schedule::decompose(100, 50, o, [](const Rect&) { return 1.0; });
  o.strategy = Strategy::Dynamic;
  const auto dyn = rm::schedule::decompose(100, 50, o, {});
  ASSERT_EQ(flat.size(), dyn.size());
  for (size_t i = 0; i < flat.size(); ++i) EXPECT_EQ(flat[i].rect, dyn[i].rect) << i;
}

// The children the recursive split produces, for checking "cannot be split further".
bool splittable(const Rect& r, int ways, int minSize) {
  const bool sx = r.width() / 2 >= minSize, sy = r.height() / 2 >= minSize;
  if (ways == 4) return sx || sy;
  return r.width() >= r.height() ? sx : sy;
}

TEST(Decomposition, RecursiveRespectsItsThreshold) {
  struct Case {
    int w, h, ways, minSize;
    double divisor;
  };
  const std::vector<Case> cases = {
      {1920, 1080, 4, 4, 64}, {1920, 1080, 2, 4, 64}, {97, 89, 4, 1, 64}, {97, 89, 2, 3, 1000},
      {1, 500, 4, 4, 64},     {500, 1, 2, 2, 64},     {1, 1, 4, 1, 64},   {640, 480, 4, 8, 4096}};
  uint32_t seed = 20;
  for (const Case& c : cases) {
    const CostMap map(c.w, c.h, 2, 500.0, seed++);
    std::mutex mutex;
    std::vector<Rect> calls;
    const CostEstimator cost = [&](const Rect& r) {
      std::lock_guard lock(mutex);
      calls.push_back(r);
      return map(r);
    };
    DecomposeOptions o;
    o.strategy = Strategy::Recursive;
    o.splitWays = c.ways;
    o.minSize = c.minSize;
    o.thresholdDivisor = c.divisor;
    o.threads = 2;
    const auto leaves = rm::schedule::decompose(c.w, c.h, o, cost);
    const std::string what = describe(c.w, c.h, o);
    expectExactCover(leaves, c.w, c.h, what);
    const double t0 = map(Rect{0, 0, c.w, c.h});
    const double threshold = t0 / c.divisor;

    std::set<std::tuple<int, int, int, int>> leafSet;
    for (const Task& t : leaves) {
      // The stored estimate is the leaf's estimate.
      EXPECT_DOUBLE_EQ(t.estimate, map(t.rect)) << what;
      EXPECT_TRUE(t.estimate <= threshold || !splittable(t.rect, c.ways, c.minSize)) << what;
      EXPECT_GE(t.rect.width(), std::min(c.minSize, c.w)) << what;
      EXPECT_GE(t.rect.height(), std::min(c.minSize, c.h)) << what;
      leafSet.emplace(t.rect.x0, t.rect.y0, t.rect.x1, t.rect.y1);
    }
    // Every node was estimated exactly once; the nodes that are not leaves are the split ones,
    // and each was above the threshold (no leaf's parent was below it).
    std::set<std::tuple<int, int, int, int>> nodes;
    for (const Rect& r : calls) nodes.emplace(r.x0, r.y0, r.x1, r.y1);
    EXPECT_EQ(nodes.size(), calls.size()) << what << ": a rect was estimated twice";
    std::vector<Rect> internal;
    for (const Rect& r : calls)
      if (!leafSet.count({r.x0, r.y0, r.x1, r.y1})) internal.push_back(r);
    EXPECT_EQ(leaves.size() + internal.size(), calls.size()) << what;
    for (const Rect& r : internal) {
      EXPECT_GT(map(r), threshold) << what;
      EXPECT_TRUE(splittable(r, c.ways, c.minSize)) << what;
    }
    // The tree's size matches its branching: each split adds ways - 1 (or 1) leaves.
    if (c.ways == 2) {
      EXPECT_EQ(leaves.size(), internal.size() + 1) << what;
    }
  }
}

TEST(Decomposition, RecursiveSplitsTheHotSpotFinerAndIsDepthFirst) {
  // A single hot pixel block: the leaves near it are small, the background ones large.
  const int w = 256, h = 256;
  const CostEstimator cost = [](const Rect& r) {
    const int ox = std::max(0, std::min(r.x1, 40) - std::max(r.x0, 32));
    const int oy = std::max(0, std::min(r.y1, 40) - std::max(r.y0, 32));
    return double(r.area()) + 10000.0 * ox * oy;
  };
  DecomposeOptions o;
  o.strategy = Strategy::Recursive;
  const auto tasks = rm::schedule::decompose(w, h, o, cost);
  int64_t smallest = int64_t(w) * h, largest = 0;
  for (const Task& t : tasks)
    smallest = std::min(smallest, t.rect.area()), largest = std::max(largest, t.rect.area());
  EXPECT_LT(smallest * 16, largest);
  // Depth-first, quadrants in order: the last task is inside the bottom-right quadrant and the
  // first inside the top-left one.
  EXPECT_EQ(tasks.front().rect.x0, 0);
  EXPECT_EQ(tasks.front().rect.y0, 0);
  EXPECT_EQ(tasks.back().rect.x1, w);
  EXPECT_EQ(tasks.back().rect.y1, h);
  EXPECT_GE(tasks.back().rect.x0, w / 2);
  EXPECT_GE(tasks.back().rect.y0, h / 2);
}

TEST(Decomposition, RecursiveIsDeterministicAcrossThreadCounts) {
  for (int ways : {2, 4}) {
    const CostMap map(1920, 1080, 5, 300.0, 7);
    const CostEstimator cost = [&](const Rect& r) { return map(r); };
    DecomposeOptions o;
    o.strategy = Strategy::Recursive;
    o.splitWays = ways;
    o.thresholdDivisor = 512;
    o.threads = 1;
    const auto one = rm::schedule::decompose(1920, 1080, o, cost);
    o.threads = 2;
    const auto two = rm::schedule::decompose(1920, 1080, o, cost);
    o.threads = 4;
    const auto four = rm::schedule::decompose(1920, 1080, o, cost);
    EXPECT_GT(one.size(), 64u);
    EXPECT_TRUE(sameTasks(one, two)) << "ways " << ways;
    EXPECT_TRUE(sameTasks(one, four)) << "ways " << ways;
  }
}

TEST(Decomposition, RejectsBadOptions) {
  const CostEstimator cost = [](const Rect& r) { return double(r.area()); };
  DecomposeOptions o;
  o.strategy = Strategy::Recursive;
  EXPECT_THROW(rm::schedule::decompose(0, 10, o, cost), std::invalid_argument);
  EXPECT_THROW(rm::schedule::decompose(10, -1, o, cost), std::invalid_argument);
  EXPECT_THROW(rm::schedule::decompose(10, 10, o, {}), std::invalid_argument);
  o.splitWays = 3;
  try {
    rm::schedule::decompose(10, 10, o, cost);
    ADD_FAILURE() << "splitWays 3 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("splitWays"), std::string::npos) << e.what();
  }
  o.splitWays = 2;
  o.minSize = 0;
  EXPECT_THROW(rm::schedule::decompose(10, 10, o, cost), std::invalid_argument);
  o.minSize = 4;
  o.thresholdDivisor = 0;
  EXPECT_THROW(rm::schedule::decompose(10, 10, o, cost), std::invalid_argument);
  o = {};
  o.strategy = Strategy::Dynamic;
  o.tileSize = 0;
  EXPECT_THROW(rm::schedule::decompose(10, 10, o, cost), std::invalid_argument);
  o.strategy = Strategy::Guided;
  o.tileSize = 8;
  EXPECT_THROW(rm::schedule::decompose(10, 10, o, {}), std::invalid_argument);
  o = {};
  o.strategy = Strategy::Uniform;
  o.uniformGrid = 0;
  EXPECT_THROW(rm::schedule::decompose(10, 10, o, cost), std::invalid_argument);
}

TEST(Decomposition, EstimatorExceptionsReachTheCaller) {
  DecomposeOptions o;
  o.strategy = Strategy::Recursive;
  o.threads = 2;
  const CostEstimator cost = [](const Rect& r) -> double {
    if (r.width() < 100) throw std::runtime_error("estimator failed");
    return double(r.area());
  };
  EXPECT_THROW(rm::schedule::decompose(400, 400, o, cost), std::runtime_error);
  o.strategy = Strategy::Guided;
  EXPECT_THROW(rm::schedule::decompose(400, 400, o, cost), std::runtime_error);
}

TEST(Schedule, StrategyNamesRoundTrip) {
  const auto all = rm::schedule::allStrategies();
  ASSERT_EQ(all.size(), 4u);
  for (Strategy s : all) EXPECT_EQ(rm::schedule::parseStrategy(rm::schedule::strategyName(s)), s);
  EXPECT_STREQ(rm::schedule::strategyName(Strategy::Uniform), "uniform");
  EXPECT_STREQ(rm::schedule::strategyName(Strategy::Recursive), "recursive");
  EXPECT_STREQ(rm::schedule::strategyName(Strategy::Dynamic), "dynamic");
  EXPECT_STREQ(rm::schedule::strategyName(Strategy::Guided), "guided");
  EXPECT_FALSE(rm::schedule::parseStrategy("lpt").has_value());
  EXPECT_FALSE(rm::schedule::parseStrategy("").has_value());
}

TEST(Schedule, EstimatorFromMeasuredSumsOverlaps) {
  // A 4 x 4 grid of 16 x 16 tasks on 64 x 64, task i measured at i + 1.
  DecomposeOptions o;
  o.strategy = Strategy::Uniform;
  o.uniformGrid = 4;
  auto measured = rm::schedule::decompose(64, 64, o, {});
  ASSERT_EQ(measured.size(), 16u);
  for (size_t i = 0; i < measured.size(); ++i) measured[i].estimate = double(i + 1);
  const auto est = rm::schedule::estimatorFromMeasured(measured);
  // Aligned rects: exact sums.
  EXPECT_DOUBLE_EQ(est({0, 0, 64, 64}), 136.0);
  EXPECT_DOUBLE_EQ(est({0, 0, 16, 16}), 1.0);
  EXPECT_DOUBLE_EQ(est({0, 0, 32, 16}), 3.0);
  EXPECT_DOUBLE_EQ(est({16, 16, 48, 48}), 6.0 + 7.0 + 10.0 + 11.0);
  // Partial overlaps: proportional to the overlapped area.
  EXPECT_DOUBLE_EQ(est({0, 0, 8, 16}), 0.5);
  EXPECT_DOUBLE_EQ(est({0, 0, 4, 4}), 1.0 / 16.0);
  EXPECT_DOUBLE_EQ(est({8, 8, 24, 24}), (1.0 + 2.0 + 5.0 + 6.0) / 4.0);
  // Outside or empty: nothing.
  EXPECT_DOUBLE_EQ(est({64, 0, 80, 16}), 0.0);
  EXPECT_DOUBLE_EQ(est({5, 5, 5, 9}), 0.0);
  // Seeding the next frame: the recursive split of the measured frame covers it exactly.
  DecomposeOptions r;
  r.strategy = Strategy::Recursive;
  const auto next = rm::schedule::decompose(64, 64, r, est);
  expectExactCover(next, 64, 64, "recursive from measured");
  double sum = 0;
  for (const Task& t : next) sum += t.estimate;
  EXPECT_NEAR(sum, 136.0, 1e-9);
}

// The estimator indexes its tasks in a grid for speed; it must still give the plain scan's sum, bit
// for bit (same terms, same order), for overlapping and odd-sized tasks and queries anywhere.
TEST(Schedule, EstimatorFromMeasuredEqualsThePlainScan) {
  std::mt19937 rng(31);
  auto uni = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  for (int round = 0; round < 20; ++round) {
    std::vector<Task> measured;
    const int n = uni(1, 300);
    for (int i = 0; i < n; ++i) {
      const int x = uni(-20, 500), y = uni(-20, 400);
      measured.push_back({{x, y, x + uni(0, 90), y + uni(0, 70)},
                          std::uniform_real_distribution<double>(0.0, 1.0)(rng)});
    }
    const auto est = rm::schedule::estimatorFromMeasured(measured);
    for (int q = 0; q < 200; ++q) {
      const int x = uni(-50, 550), y = uni(-50, 450);
      const Rect r{x, y, x + uni(0, 300), y + uni(0, 300)};
      double plain = 0.0;
      for (const Task& t : measured) {
        if (t.rect.width() <= 0 || t.rect.height() <= 0) continue;
        const int64_t ox = std::min(r.x1, t.rect.x1) - std::max(r.x0, t.rect.x0);
        const int64_t oy = std::min(r.y1, t.rect.y1) - std::max(r.y0, t.rect.y0);
        if (ox <= 0 || oy <= 0) continue;
        const int64_t a = ox * oy;
        plain += a == t.rect.area()
                     ? t.estimate
                     : t.estimate * static_cast<double>(a) / static_cast<double>(t.rect.area());
      }
      ASSERT_EQ(est(r), plain) << "round " << round << ", query " << rm::schedule::describe(r);
    }
  }
  EXPECT_EQ(rm::schedule::estimatorFromMeasured({})({0, 0, 10, 10}), 0.0);
}

TEST(Simulator, MatchesHandComputedMakespans) {
  using rm::schedule::simulate;
  // List order, not optimal: 3,3 start together, then 2,2, then the last 2 on worker 0 (the
  // optimum, {3,3} | {2,2,2}, is 6; Graham's LPT example).
  auto r = simulate({3, 3, 2, 2, 2}, 2);
  EXPECT_DOUBLE_EQ(r.makespan, 7.0);
  EXPECT_EQ(r.worker, (std::vector<int>{0, 1, 0, 1, 0}));
  EXPECT_EQ(r.start, (std::vector<double>{0, 0, 3, 3, 5}));
  EXPECT_EQ(r.end, (std::vector<double>{3, 3, 5, 5, 7}));
  EXPECT_DOUBLE_EQ(r.totalWork, 12.0);
  EXPECT_DOUBLE_EQ(r.ideal, 6.0);
  EXPECT_DOUBLE_EQ(r.efficiency, 6.0 / 7.0);
  // An order that reaches the optimum of 6.
  r = simulate({3, 2, 2, 3, 2}, 2);
  EXPECT_DOUBLE_EQ(r.makespan, 6.0);
  EXPECT_DOUBLE_EQ(r.efficiency, 1.0);
  // The big task first: the small ones all go to the other worker.
  r = simulate({5, 1, 1, 1, 1, 1}, 2);
  EXPECT_DOUBLE_EQ(r.makespan, 5.0);
  EXPECT_EQ(r.worker, (std::vector<int>{0, 1, 1, 1, 1, 1}));
  EXPECT_DOUBLE_EQ(r.ideal, 5.0);
  EXPECT_DOUBLE_EQ(r.efficiency, 1.0);
  // The big task last: it starts late.
  r = simulate({1, 1, 1, 1, 1, 5}, 2);
  EXPECT_DOUBLE_EQ(r.makespan, 7.0);
  EXPECT_DOUBLE_EQ(r.start[5], 2.0);
  // One worker: the sum.
  r = simulate({1.5, 2.5, 3, 0}, 1);
  EXPECT_DOUBLE_EQ(r.makespan, 7.0);
  EXPECT_DOUBLE_EQ(r.efficiency, 1.0);
  EXPECT_EQ(r.worker, (std::vector<int>{0, 0, 0, 0}));
}

TEST(Simulator, AddsOverheadPerTask) {
  using rm::schedule::simulate;
  auto r = simulate({1, 1, 1, 1}, 2, 0.5);
  EXPECT_DOUBLE_EQ(r.makespan, 3.0);
  EXPECT_DOUBLE_EQ(r.totalWork, 4.0);  // without overheads
  EXPECT_DOUBLE_EQ(r.ideal, 2.0);
  EXPECT_DOUBLE_EQ(r.efficiency, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(r.end[3], 3.0);
  r = simulate({2, 2, 2}, 1, 1.0);
  EXPECT_DOUBLE_EQ(r.makespan, 9.0);
  EXPECT_DOUBLE_EQ(r.start[2], 6.0);
}

TEST(Simulator, TiesGoToTheLowestWorkerAndEdgeCases) {
  using rm::schedule::simulate;
  auto r = simulate({1, 1, 1, 1, 1, 1}, 3);
  EXPECT_EQ(r.worker, (std::vector<int>{0, 1, 2, 0, 1, 2}));
  EXPECT_DOUBLE_EQ(r.makespan, 2.0);
  // More workers than tasks.
  r = simulate({4, 2}, 8);
  EXPECT_DOUBLE_EQ(r.makespan, 4.0);
  EXPECT_DOUBLE_EQ(r.ideal, 0.75);
  EXPECT_DOUBLE_EQ(r.efficiency, 0.75 / 4.0);
  // No tasks.
  r = simulate({}, 4);
  EXPECT_DOUBLE_EQ(r.makespan, 0.0);
  EXPECT_TRUE(r.worker.empty());
  EXPECT_THROW(simulate({1.0}, 0), std::invalid_argument);
  EXPECT_THROW(simulate({1.0}, -2), std::invalid_argument);
  EXPECT_THROW(simulate({-1.0}, 2), std::invalid_argument);
  EXPECT_THROW(simulate({1.0}, 2, -0.1), std::invalid_argument);
}

TEST(Simulator, PlansADecomposition) {
  // The seed's comparison in miniature: a hot rectangle (51 times the background cost per pixel)
  // leaves the uniform 8 x 8 grid badly balanced on 16 workers; recursive splitting and small
  // tiles fix it.
  const int w = 512, h = 512;
  const CostEstimator cost = [](const Rect& r) {
    const int ox = std::max(0, std::min(r.x1, 200) - std::max(r.x0, 100));
    const int oy = std::max(0, std::min(r.y1, 300) - std::max(r.y0, 220));
    return double(r.area()) + 50.0 * ox * oy;
  };
  auto plan = [&](Strategy s) {
    DecomposeOptions o;
    o.strategy = s;
    o.threads = 1;
    std::vector<double> c;
    for (const Task& t : rm::schedule::decompose(w, h, o, cost)) c.push_back(cost(t.rect));
    return rm::schedule::simulate(c, 16);
  };
  const auto uni = plan(Strategy::Uniform), rec = plan(Strategy::Recursive),
             dyn = plan(Strategy::Dynamic), gui = plan(Strategy::Guided);
  EXPECT_DOUBLE_EQ(uni.totalWork, gui.totalWork);
  EXPECT_DOUBLE_EQ(uni.totalWork, rec.totalWork);
  EXPECT_LT(uni.efficiency, 0.5);
  EXPECT_GT(rec.efficiency, 0.9);
  EXPECT_GT(dyn.efficiency, 0.95);
  EXPECT_GE(gui.efficiency, dyn.efficiency);
  // Overhead per task penalises many small tasks.
  std::vector<double> tiny(1024, 1.0), big(16, 64.0);
  EXPECT_GT(rm::schedule::simulate(tiny, 16, 0.5).makespan,
            rm::schedule::simulate(big, 16, 0.5).makespan);
}

}  // namespace

namespace {

// The cluster model: closed forms at its limits.
TEST(ClusterSimulator, WithAFreeNetworkItIsListScheduling) {
  const std::vector<double> costs = {5, 3, 3, 2, 2, 1, 1, 1};
  const std::vector<double> bytes(costs.size(), 1e6);
  rm::schedule::NetworkModel free;
  free.latency = 0;
  free.messageOverhead = 0;
  free.bandwidth = 1e300;
  for (int nodes : {1, 2, 3, 5}) {
    const auto c = rm::schedule::simulateCluster(costs, bytes, nodes, free);
    const auto l = rm::schedule::simulate(costs, nodes);
    EXPECT_DOUBLE_EQ(c.makespan, l.makespan) << nodes;
    EXPECT_EQ(c.worker, l.worker) << nodes;
  }
}

TEST(ClusterSimulator, TheGatherBoundsTheMakespan) {
  // 101 tasks of 1 ms on 1000 nodes, 10 MB each over 1 GB/s: node 0's result stays local, the
  // other 100 take 10 ms each of rank 0's link, in a row.
  const std::vector<double> costs(101, 1e-3), bytes(101, 1e7);
  rm::schedule::NetworkModel net;
  net.latency = 0;
  net.messageOverhead = 0;
  net.bandwidth = 1e9;
  const auto r = rm::schedule::simulateCluster(costs, bytes, 1000, net);
  EXPECT_NEAR(r.makespan, 1e-3 + 100 * 1e-2, 1e-9);
  EXPECT_NEAR(r.efficiency, (0.101 / 1000) / r.makespan, 1e-12);
}

TEST(ClusterSimulator, OneTaskInFlightWaitsARoundTripPerTask) {
  // Two nodes, 8 tasks of 1 s, latency 0.1 s, no transfer time. Node 0 (rank 0) renders its 4
  // back to back; node 1 starts at 0.1 s, and with one task in flight each later task starts
  // after its predecessor's result arrived (0.1 s) and the next task came (0.1 s).
  const std::vector<double> costs(8, 1.0), bytes(8, 0.0);
  rm::schedule::NetworkModel net;
  net.latency = 0.1;
  net.messageOverhead = 0;
  net.bandwidth = 1e300;
  const auto queued = rm::schedule::simulateCluster(costs, bytes, 2, net, 3);
  const auto single = rm::schedule::simulateCluster(costs, bytes, 2, net, 1);
  EXPECT_NEAR(queued.makespan, 0.1 + 4.0 + 0.1, 1e-12);
  EXPECT_EQ(queued.worker, (std::vector<int>{0, 1, 0, 1, 0, 1, 0, 1}));
  // Node 1 starts at 0.1, 1.3, 2.5, 3.7 (a task ends, its result arrives 0.1 later, the next
  // task 0.1 after that), node 0 at 0, 1, 2, 3: the last result arrives at 3.7 + 1 + 0.1.
  EXPECT_NEAR(single.makespan, 4.8, 1e-12);
  EXPECT_THROW(rm::schedule::simulateCluster(costs, {1.0}, 1, net), std::invalid_argument);
}

}  // namespace
