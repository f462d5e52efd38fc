// The named formulas' bounds (fractal: {formula: NAME}, src/scene/fractal_library.cpp) hold their
// sets. With render.bounds on (the default), a fractal beyond its bound's margin is not iterated:
// the distance to the bound stands in for the estimate (src/sdf/fractals/bound.h), which is only
// right if no surface lies outside it. A bound that is too small cuts the set off (a Mandelbox
// with rotations had a bound of 8 and lost its corners). Here each formula is iterated everywhere
// (bounds off) and marched inward from well outside along many directions: the first point where
// the estimate says "surface" must lie inside the bound the formula claims.
#include <gtest/gtest.h>

#include <math.h>

#include <algorithm>
#include <regex>
#include <string>

#include "scene/fractal_library.h"
#include "scene/scene.h"
#include "sdf/evaluate.h"

namespace {

struct Claim {
  bool box = false;
  double extent = -1.0;  // R (a sphere) or B (a cube); negative: no bound
};

// The bound the formula's text gives: bound: R or box_bound: B.
Claim claimOf(const std::string& formula) {
  std::smatch m;
  Claim c;
  if (std::regex_search(formula, m, std::regex(R"((box_bound|bound):\s*([0-9.eE+-]+))"))) {
    c.box = m[1] == "box_bound";
    c.extent = std::stod(m[2]);
  }
  return c;
}

// The outermost surface point of the formula's set along n directions (a Fibonacci sphere): the
// distance from the origin (sphere bounds) or the largest coordinate (cube bounds).
double outermostSurface(const rm::CompiledScene& scene, const Claim& claim, int n) {
  const double start = (claim.box ? 1.7320508 : 1.0) * claim.extent * 3.0;
  const double tol = 1e-3 * claim.extent;
  double outer = 0.0;
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n, rho = sqrt(1.0 - z * z);
    const double phi = 2.39996322972865332 * i;
    const double u[3] = {rho * cos(phi), rho * sin(phi), z};
    for (double r = start; r > 0.0;) {
      const rm::Vec3f p(static_cast<float>(u[0] * r), static_cast<float>(u[1] * r),
                        static_cast<float>(u[2] * r));
      const double d = rm::distanceAt(scene.program, p);
      if (d < tol) {
        const double reach =
            claim.box ? std::max({fabs(p.x), fabs(p.y), fabs(p.z)}) : sqrt(dot(p, p));
        outer = std::max(outer, reach);
        break;
      }
      r -= std::max(0.5 * d, 0.25 * tol);
    }
  }
  return outer;
}

TEST(FractalFormulas, EveryBoundHoldsItsSet) {
  int checked = 0;
  for (const rm::FractalFormula& f : rm::fractalFormulas()) {
    const Claim claim = claimOf(f.yaml);
    if (claim.extent < 0.0) continue;
    SCOPED_TRACE(f.name);
    rm::Scene scene = rm::parseScene(std::string("object: {fractal: {formula: ") + f.name + "}}\n",
                                     "fractal_bound_test");
    scene.settings.features = rm::kFeatureAll & ~rm::kFeatureBounds;
    const auto compiled = rm::compileScene(scene);
    const double outer = outermostSurface(*compiled, claim, 3000);
    // The bound holds the set; the estimate's surface (where it falls below the tolerance, 1e-3
    // of the extent) lies a little outside it: the Mandelbox's cube of half-width 6 reaches 6.018.
    EXPECT_LE(outer, claim.extent * 1.005) << (claim.box ? "box_bound " : "bound ") << claim.extent
                                           << " but the set reaches " << outer;
    EXPECT_GT(outer, 0.2 * claim.extent) << "the march found no surface";
    ++checked;
  }
  EXPECT_GE(checked, 12);
}

}  // namespace
