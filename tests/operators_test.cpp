// Tests of the shaping operators (sdf/operators.h and their modifiers in the scene format), each
// against a closed form or an independent membership test written here: an elongated sphere is a
// capsule, an offset sphere a bigger one, a shell and a mix their formulas, a circular array the
// nearest of its copies, a twist and a bend the box seen through the inverse map; the distance
// under a twist, bend or per-axis scale stays a lower bound; a twist keeps the volume.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "engine/field.h"
#include "field_support.h"
#include "mesh/mesher.h"
#include "mesh_measures.h"
#include "scene/scene.h"

namespace rm {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::unique_ptr<CompiledScene> sceneOf(const std::string& object) {
  return test::objectScene(object);
}

double dist(const CompiledScene& s, double x, double y, double z) {
  return test::distanceOf(s, x, y, z);
}

std::vector<std::array<double, 3>> randomPoints(int n, double r, int seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-r, r);
  std::vector<std::array<double, 3>> p(n);
  for (auto& q : p) q = {float(u(rng)), float(u(rng)), float(u(rng))};
  return p;
}

// Both fields at the points, within tol.
void expectSameField(const std::string& object,
                     const std::function<double(double, double, double)>& f, double tol) {
  SCOPED_TRACE(object);
  const auto s = sceneOf(object);
  for (const auto& p : randomPoints(400, 2.0, 3)) {
    ASSERT_NEAR(dist(*s, p[0], p[1], p[2]), f(p[0], p[1], p[2]), tol)
        << "at " << p[0] << " " << p[1] << " " << p[2];
  }
}

double len(double x, double y, double z) { return std::sqrt(x * x + y * y + z * z); }

TEST(Operators, ElongatedSphereIsACapsule) {
  expectSameField(
      "  sphere: {radius: 0.5}\n  elongate: [0.7, 0, 0]\n",
      [](double x, double y, double z) {
        const double cx = std::clamp(x, -0.7, 0.7);
        return len(x - cx, y, z) - 0.5;
      },
      1e-5);
}

TEST(Operators, OffsetShellAndMixAreTheirFormulas) {
  expectSameField(
      "  sphere: {radius: 1}\n  offset: 0.25\n",
      [](double x, double y, double z) { return len(x, y, z) - 1.25; }, 1e-5);
  expectSameField(
      "  sphere: {radius: 1}\n  offset: -0.25\n",
      [](double x, double y, double z) { return len(x, y, z) - 0.75; }, 1e-5);
  expectSameField(
      "  sphere: {radius: 1}\n  shell: 0.2\n",
      [](double x, double y, double z) { return std::abs(len(x, y, z) - 1) - 0.1; }, 1e-5);
  // In the node's own frame: a scaled node's offset is scaled with it.
  expectSameField(
      "  sphere: {radius: 1}\n  offset: 0.25\n  scale: 2\n",
      [](double x, double y, double z) { return len(x, y, z) - 2.5; }, 1e-5);
  expectSameField(
      "  mix:\n    - sphere: {radius: 1}\n    - box: {size: [0.5, 0.5, 0.5]}\n  amount: 0.3\n",
      [](double x, double y, double z) {
        const double q[3] = {std::abs(x) - 0.5, std::abs(y) - 0.5, std::abs(z) - 0.5};
        const double box = len(std::max(q[0], 0.0), std::max(q[1], 0.0), std::max(q[2], 0.0)) +
                           std::min(std::max({q[0], q[1], q[2]}), 0.0);
        return 0.7 * (len(x, y, z) - 1) + 0.3 * box;
      },
      1e-5);
}

TEST(Operators, CircularArrayIsTheNearestCopy) {
  expectSameField(
      // (The copy is moved off the axis by a node inside: a node's own translate applies after
      // its array.)
      "  union:\n    - sphere: {radius: 0.3}\n      translate: [1, 0, 0]\n  circular_array: 6\n",
      [](double x, double y, double z) {
        double best = 1e30;
        for (int k = 0; k < 6; ++k) {
          const double a = k * kPi / 3;
          best = std::min(best, len(x - std::cos(a), y - std::sin(a), z) - 0.3);
        }
        return best;
      },
      2e-5);
}

// The solid seen through a map: p is inside when map(p) is in the box of half extents b.
struct Mapped {
  std::string object;
  std::function<std::array<double, 3>(double, double, double)> map;
};

TEST(Operators, TwistBendAndScaleKeepTheSolidAndABound) {
  const double k = 60 * kPi / 180;  // 60 degrees per unit
  const Mapped cases[] = {
      {"  box: {size: [0.6, 0.25, 0.9]}\n  twist: 60\n",
       [=](double x, double y, double z) {
         const double a = k * z, c = std::cos(a), s = std::sin(a);
         return std::array<double, 3>{c * x + s * y, c * y - s * x, z};
       }},
      {"  box: {size: [0.9, 0.25, 0.2]}\n  bend: 60\n",
       [=](double x, double y, double z) {
         const double a = k * x, c = std::cos(a), s = std::sin(a);
         return std::array<double, 3>{c * x + s * z, y, c * z - s * x};
       }},
      {"  box: {size: [0.3, 0.3, 0.3]}\n  scale: [2, 1, 0.5]\n",
       [](double x, double y, double z) {
         return std::array<double, 3>{x / 2, y, z / 0.5};
       }},
  };
  const double half[3][3] = {{0.6, 0.25, 0.9}, {0.9, 0.25, 0.2}, {0.3, 0.3, 0.3}};
  std::vector<std::array<double, 3>> dirs;
  for (int i = 0; i < 2000; ++i) {
    const double z = 1 - (i + 0.5) * 2 / 2000, t = i * kPi * (3 - std::sqrt(5.0));
    dirs.push_back({std::sqrt(1 - z * z) * std::cos(t), std::sqrt(1 - z * z) * std::sin(t), z});
  }
  for (int c = 0; c < 3; ++c) {
    SCOPED_TRACE(cases[c].object);
    const auto s = sceneOf(cases[c].object);
    auto inside = [&](double x, double y, double z) {
      const auto q = cases[c].map(x, y, z);
      return std::abs(q[0]) <= half[c][0] && std::abs(q[1]) <= half[c][1] &&
             std::abs(q[2]) <= half[c][2];
    };
    int wrong = 0, nearer = 0, n = 0;
    for (const auto& p : randomPoints(300, 1.3, 11)) {
      const double d = dist(*s, p[0], p[1], p[2]);
      if (std::abs(d) < 1e-3) continue;
      ++n;
      const bool in = inside(p[0], p[1], p[2]);
      wrong += (d < 0) != in;
      bool found = false;
      for (const auto& u : dirs)
        found = found || inside(p[0] + std::abs(d) * u[0], p[1] + std::abs(d) * u[1],
                                p[2] + std::abs(d) * u[2]) != in;
      nearer += found;
    }
    EXPECT_GT(n, 250);
    EXPECT_EQ(wrong, 0);
    EXPECT_EQ(nearer, 0);  // a lower bound of the distance
  }
}

// A twist turns each slice: the volume is the box's, and the mesh is closed.
TEST(Operators, ATwistedBoxKeepsItsVolumeAndPrunesSafely) {
  const auto s = sceneOf("  box: {size: [0.6, 0.25, 0.9]}\n  twist: 60\n");
  mesh::MeshOptions o;
  ASSERT_TRUE(mesh::sceneBounds(*s, o.bounds));
  o.voxel = (o.bounds.hi[0] - o.bounds.lo[0]) / 150;
  mesh::MemorySink pruned, dense;
  mesh::meshScene(*s, o, pruned);
  o.prune = false;
  mesh::meshScene(*s, o, dense);
  EXPECT_EQ(pruned.mesh.triangles, dense.mesh.triangles);
  EXPECT_EQ(pruned.mesh.positions, dense.mesh.positions);
  const double v = test::meshVolume(pruned.mesh);
  EXPECT_NEAR(v, 8 * 0.6 * 0.25 * 0.9, 0.01 * 8 * 0.6 * 0.25 * 0.9);
}

TEST(Operators, BadValuesAreRefusedAtTheirKey) {
  auto error = [](const std::string& object) {
    try {
      compileScene(parseScene("object:\n" + object, "<test>"));
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(error("  sphere: {}\n  shell: 0\n").find("shell"), std::string::npos);
  EXPECT_NE(error("  sphere: {}\n  circular_array: 0\n").find("circular_array"), std::string::npos);
  EXPECT_NE(error("  sphere: {}\n  elongate: [1, -1, 0]\n").find("elongate"), std::string::npos);
  EXPECT_NE(error("  sphere: {}\n  scale: [1, 0, 1]\n").find("scale"), std::string::npos);
  EXPECT_NE(error("  mix: [{sphere: {}}]\n").find("two nodes"), std::string::npos);
  EXPECT_NE(error("  mix: [{sphere: {}}, {box: {}}]\n  amount: 2\n").find("amount"),
            std::string::npos);
  EXPECT_NE(error("  plane: {}\n  twist: 10\n").find("bounded"), std::string::npos);
}

}  // namespace
}  // namespace rm
