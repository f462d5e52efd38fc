// Tests of the solids of src/sdf/primitives/solids.h, each against a description written here
// independently of its distance function: a point-membership test (half-spaces built from the
// solid's vertices, or its defining inequalities) and the closed-form volume. The distance's sign
// must be the membership; no point of the other side may lie nearer than the distance (a lower
// bound: every solid); one must lie just beyond it (exact: all but the polyhedra bounded by their
// planes and the ellipsoid); and the solid meshed with sharp features must have its volume.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "engine/field.h"
#include "mesh/mesher.h"
#include "mesh_measures.h"
#include "scene/scene.h"

namespace rm {
namespace {

constexpr double kPi = 3.14159265358979323846;
const double kPhi = (1 + std::sqrt(5.0)) / 2;

using Inside = std::function<bool(double, double, double)>;

// Half-spaces n . p <= r for the normals given (normalised here).
Inside halfSpaces(std::vector<std::array<double, 3>> normals, double r) {
  for (auto& n : normals) {
    const double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (double& c : n) c /= l;
  }
  return [normals, r](double x, double y, double z) {
    for (const auto& n : normals)
      if (n[0] * x + n[1] * y + n[2] * z > r) return false;
    return true;
  };
}

// Every sign and cyclic order of (a, b, c).
std::vector<std::array<double, 3>> signedCycles(double a, double b, double c) {
  std::vector<std::array<double, 3>> out;
  for (int s = 0; s < 8; ++s) {
    const double v[3] = {s & 1 ? -a : a, s & 2 ? -b : b, s & 4 ? -c : c};
    for (int k = 0; k < 3; ++k) out.push_back({v[k], v[(k + 1) % 3], v[(k + 2) % 3]});
  }
  return out;
}

struct Solid {
  std::string object;
  Inside inside;
  double volume;
  bool exact;
};

std::vector<Solid> solids() {
  const double r = 0.5;
  const double dodecaEdge = 2 * r / std::sqrt((25 + 11 * std::sqrt(5.0)) / 10);
  const double icosaEdge = r * 4 * std::sqrt(3.0) / (3 + std::sqrt(5.0));
  // The rounded cylinder by Pappus: its half-section's moment about the axis, times 2 pi.
  const double R = 0.5, H = 0.8, q = 0.15;
  const double corner =
      q * (R * R - (R - q) * (R - q)) / 2 - kPi * q * q / 4 * (R - q) - q * q * q / 3;
  std::vector<Solid> s = {
      {"cone: {radius: 0.6, height: 1.2}",
       [](double x, double y, double z) {
         return z >= 0 && z <= 1.2 && std::hypot(x, y) <= 0.6 * (1 - z / 1.2);
       },
       kPi * 0.36 * 1.2 / 3, true},
      {"capped_cone: {a: [0, 0, -0.5], b: [0, 0, 0.5], ra: 0.6, rb: 0.2}",
       [](double x, double y, double z) {
         return std::abs(z) <= 0.5 && std::hypot(x, y) <= 0.6 - 0.4 * (z + 0.5);
       },
       kPi / 3 * (0.36 + 0.12 + 0.04), true},
      {"ellipsoid: {radii: [0.9, 0.6, 0.4]}",
       [](double x, double y, double z) { return x * x / 0.81 + y * y / 0.36 + z * z / 0.16 <= 1; },
       4.0 / 3 * kPi * 0.9 * 0.6 * 0.4, false},
      {"rounded_cylinder: {radius: 0.5, half_height: 0.8, rounding: 0.15}",
       [=](double x, double y, double z) {
         const double rho = std::hypot(x, y), a = std::abs(z);
         if (rho > R || a > H) return false;
         if (rho <= R - q || a <= H - q) return true;
         return std::hypot(rho - (R - q), a - (H - q)) <= q;
       },
       2 * kPi * (H * R * R - 2 * corner), true},
      {"pyramid: {size: 1.2, height: 0.9}",
       [](double x, double y, double z) {
         const double h = 0.6 * (1 - z / 0.9);
         return z >= 0 && z <= 0.9 && std::abs(x) <= h && std::abs(y) <= h;
       },
       1.44 * 0.9 / 3, false},
      // The tetrahedron from its vertices, 3 r from the centre toward (1, 1, 1), (-1, -1, 1),
      // (-1, 1, -1) and (1, -1, -1): each face is opposite a vertex.
      {"tetrahedron: {radius: 0.5}",
       halfSpaces({{-1, -1, -1}, {1, 1, -1}, {1, -1, 1}, {-1, 1, 1}}, r),
       8 * std::sqrt(3.0) * r * r * r, false},
      {"octahedron: {radius: 0.5}",
       [=](double x, double y, double z) {
         return std::abs(x) + std::abs(y) + std::abs(z) <= r * std::sqrt(3.0);
       },
       4 * std::sqrt(3.0) * r * r * r, true},
      // The dodecahedron's faces face the icosahedron's vertices (0, +-1, +-phi) and their
      // cycles, and the other way round.
      {"dodecahedron: {radius: 0.5}", halfSpaces(signedCycles(0, 1, kPhi), r),
       (15 + 7 * std::sqrt(5.0)) / 4 * std::pow(dodecaEdge, 3), false},
      {"icosahedron: {radius: 0.5}",
       [=](double x, double y, double z) {
         auto n = signedCycles(0, 1 / kPhi, kPhi);
         for (int s = 0; s < 8; ++s)
           n.push_back({s & 1 ? -1.0 : 1.0, s & 2 ? -1.0 : 1.0, s & 4 ? -1.0 : 1.0});
         return halfSpaces(n, r)(x, y, z);
       },
       5 * (3 + std::sqrt(5.0)) / 12 * std::pow(icosaEdge, 3), false},
      {"slab: {lo: [-0.5, -0.3, -0.2], hi: [0.4, 0.3, 0.6]}",
       [](double x, double y, double z) {
         return x >= -0.5 && x <= 0.4 && y >= -0.3 && y <= 0.3 && z >= -0.2 && z <= 0.6;
       },
       0.9 * 0.6 * 0.8, true},
  };
  return s;
}

std::unique_ptr<CompiledScene> sceneOf(const std::string& object) {
  return compileScene(parseScene("object:\n  " + object + "\n", "<test>"));
}

TEST(Solids, DistanceSignIsMembershipAndTheDistanceBoundsTheOtherSide) {
  // Directions on a sphere (a Fibonacci lattice), to look for the other side at a radius.
  std::vector<std::array<double, 3>> dirs;
  for (int i = 0; i < 3000; ++i) {
    const double z = 1 - (i + 0.5) * 2 / 3000, t = i * kPi * (3 - std::sqrt(5.0));
    dirs.push_back({std::sqrt(1 - z * z) * std::cos(t), std::sqrt(1 - z * z) * std::sin(t), z});
  }
  for (const Solid& s : solids()) {
    SCOPED_TRACE(s.object);
    const auto scene = sceneOf(s.object);
    auto dist = [&](double x, double y, double z) {
      const float fx = float(x), fy = float(y), fz = float(z);
      float d;
      distanceFieldScalar(scene->program, &fx, &fy, &fz, 1, &d);
      return double(d);
    };
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.3, 1.3);
    int wrongSign = 0, tooFar = 0, notExact = 0, checked = 0;
    for (int i = 0; i < 300; ++i) {
      const double x = float(u(rng)), y = float(u(rng)), z = float(u(rng));
      const double d = dist(x, y, z);
      const bool in = s.inside(x, y, z);
      if (std::abs(d) < 1e-3) continue;  // too near the surface to tell
      ++checked;
      wrongSign += (d < 0) != in;
      // No point of the other side nearer than the distance (the ellipsoid's estimate: within
      // 30 % of it).
      const double a = (s.object.rfind("ellipsoid", 0) == 0 ? 0.7 : 0.98) * std::abs(d);
      bool nearer = false;
      for (const auto& dir : dirs)
        nearer = nearer || s.inside(x + a * dir[0], y + a * dir[1], z + a * dir[2]) != in;
      tooFar += nearer;
      if (!s.exact) continue;
      // Exact: the point the distance leads to, down the gradient, is on the surface.
      const double e = 1e-4;
      double g[3] = {dist(x + e, y, z) - dist(x - e, y, z), dist(x, y + e, z) - dist(x, y - e, z),
                     dist(x, y, z + e) - dist(x, y, z - e)};
      const double gl = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
      for (double& c : g) c /= gl;
      // On the surface: both sides within a small ball around it (its 26 neighbours).
      const double q[3] = {x - d * g[0], y - d * g[1], z - d * g[2]}, k = 2e-3;
      bool seenIn = false, seenOut = false;
      for (int n = 0; n < 27; ++n) {
        if (n == 13) continue;
        const bool i2 =
            s.inside(q[0] + k * (n % 3 - 1), q[1] + k * (n / 3 % 3 - 1), q[2] + k * (n / 9 - 1));
        seenIn = seenIn || i2, seenOut = seenOut || !i2;
      }
      notExact += !(seenIn && seenOut);
    }
    EXPECT_GT(checked, 250);
    EXPECT_EQ(wrongSign, 0);
    EXPECT_EQ(tooFar, 0);                 // the distance is a lower bound
    if (s.exact) EXPECT_EQ(notExact, 0);  // and the true distance
  }
}

TEST(Solids, MeshedWithSharpFeaturesTheyHaveTheirVolume) {
  for (const Solid& s : solids()) {
    SCOPED_TRACE(s.object);
    const auto scene = sceneOf(s.object);
    mesh::MeshOptions o;
    ASSERT_TRUE(mesh::sceneBounds(*scene, o.bounds));
    o.voxel = (o.bounds.hi[0] - o.bounds.lo[0]) / 120;
    o.sharpAngle = 30.0f;
    mesh::MemorySink sink;
    mesh::meshScene(*scene, o, sink);
    const double v = test::meshVolume(sink.mesh);
    EXPECT_NEAR(v, s.volume, 0.005 * s.volume);
  }
}

}  // namespace
}  // namespace rm
