// Tests of the mesher (src/mesh) against closed forms: the volume and area of meshed spheres,
// boxes, tori and capsules, converging as the grid gets finer; watertightness and consistent
// winding checked edge by edge; pruned and dense meshes equal; fractal meshes' vertices on the
// surface. The references are formulas and properties written here, never the mesher's output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <utility>

#include "engine/field.h"
#include "mesh/cube_table.h"
#include "mesh/mesh_bounds.h"
#include "mesh/mesher.h"
#include "mesh_measures.h"
#include "scene/scene.h"
#include "test_support.h"

namespace rm::mesh {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::unique_ptr<CompiledScene> sceneOf(const std::string& object) {
  return compileScene(parseScene("object:\n  " + object + "\n", "<test>"));
}

Mesh meshOf(const CompiledScene& s, double voxel, bool prune = true, const Bounds* b = nullptr) {
  MeshOptions o;
  if (b) {
    o.bounds = *b;
  } else {
    EXPECT_TRUE(sceneBounds(s, o.bounds));
  }
  o.voxel = voxel;
  o.prune = prune;
  MemorySink sink;
  meshScene(s, o, sink);
  return std::move(sink.mesh);
}

double volume(const Mesh& m) { return rm::test::meshVolume(m); }
double area(const Mesh& m) { return rm::test::meshArea(m); }

// Closed and consistently wound: every directed edge appears once, and its reverse once.
::testing::AssertionResult watertight(const Mesh& m) {
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (size_t t = 0; t < m.triangleCount(); ++t)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = m.triangles[3 * t + k], b = m.triangles[3 * t + (k + 1) % 3];
      if (a == b) return ::testing::AssertionFailure() << "triangle " << t << " is degenerate";
      if (++directed[{a, b}] > 1)
        return ::testing::AssertionFailure()
               << "edge " << a << "-" << b << " used twice the same way";
    }
  for (const auto& [e, n] : directed)
    if (!directed.count({e.second, e.first}))
      return ::testing::AssertionFailure() << "edge " << e.first << "-" << e.second << " is open";
  return ::testing::AssertionSuccess();
}

// Every case's loops use each cut edge of the cell once, and no other edge; each loop has at
// least three corners.
TEST(CubeTable, EveryCaseUsesEachCutEdgeOnce) {
  const CubeTable& t = cubeTable();
  EXPECT_EQ(t.loops[0], 0);
  EXPECT_EQ(t.loops[255], 0);
  for (int bits = 1; bits < 255; ++bits) {
    int used = 0, corners = 0;
    for (int l = 0; l < t.loops[bits]; ++l) {
      EXPECT_GE(t.loopLength[bits][l], 3) << "case " << bits;
      corners += t.loopLength[bits][l];
    }
    for (int i = 0; i < corners; ++i) {
      const int e = t.edges[bits][i];
      EXPECT_FALSE(used >> e & 1) << "case " << bits << " edge " << e << " twice";
      used |= 1 << e;
    }
    for (int e = 0; e < 12; ++e) {
      const bool cut = (bits >> t.edgeCorner[e][0] & 1) != (bits >> t.edgeCorner[e][1] & 1);
      EXPECT_EQ(cut, (used >> e & 1) != 0) << "case " << bits << " edge " << e;
    }
  }
}

struct Closed {
  const char* object;
  double volume, area;
  // Smooth shapes converge at second order (the error a quarter at half the voxel); a box's
  // edges are cut off at first order.
  double rate, finest;
};

TEST(Mesher, ClosedFormsConvergeAsTheGridGetsFiner) {
  const double R = 1.0, a = 0.8, b = 0.5, c = 0.3, r = 0.25, h = 1.0;
  const Closed shapes[] = {
      {"sphere: {radius: 1}", 4.0 / 3 * kPi * R * R * R, 4 * kPi * R * R, 0.35, 0.001},
      {"box: {size: [0.8, 0.5, 0.3]}", 8 * a * b * c, 8 * (a * b + b * c + a * c), 0.8, 0.015},
      {"torus: {major_radius: 1, minor_radius: 0.25}", 2 * kPi * kPi * R * r * r,
       4 * kPi * kPi * R * r, 0.35, 0.002},
      {"capsule: {a: [0, 0, -0.5], b: [0, 0, 0.5], radius: 0.25}",
       kPi * r * r * h + 4.0 / 3 * kPi * r * r * r, 2 * kPi * r * h + 4 * kPi * r * r, 0.35, 0.003},
  };
  for (const Closed& s : shapes) {
    SCOPED_TRACE(s.object);
    const auto scene = sceneOf(s.object);
    double last = 0;
    for (double voxel : {0.08, 0.04, 0.02}) {
      const Mesh m = meshOf(*scene, voxel);
      EXPECT_TRUE(watertight(m)) << "voxel " << voxel;
      const double ev = std::abs(volume(m) / s.volume - 1), ea = std::abs(area(m) / s.area - 1);
      const double e = std::max(ev, ea);
      EXPECT_LT(e, 0.07) << "voxel " << voxel;
      if (last > 0) EXPECT_LT(e, last * s.rate) << "voxel " << voxel;
      last = e;
    }
    EXPECT_LT(last, s.finest);
  }
}

// The bounds cut the solid: a sphere's lower half, closed by the bounds' face.
TEST(Mesher, BoundsCloseTheSolidTheyCut) {
  const auto scene = sceneOf("sphere: {radius: 1}");
  const Bounds lower{{-1.5, -1.5, -1.5}, {1.5, 1.5, 0.0}};
  const Mesh m = meshOf(*scene, 0.02, true, &lower);
  EXPECT_TRUE(watertight(m));
  EXPECT_NEAR(volume(m), 2.0 / 3 * kPi, 0.01 * 2.0 / 3 * kPi);
  EXPECT_NEAR(area(m), 3 * kPi, 0.01 * 3 * kPi);
}

// A plane has no bounds of its own: with bounds given it is a closed slab of the box.
TEST(Mesher, AnUnboundedSceneNeedsBoundsAndIsClosedByThem) {
  const auto scene = sceneOf("plane: {normal: [0, 0, 1], offset: 0.25}");
  Bounds b;
  EXPECT_FALSE(sceneBounds(*scene, b));
  const Bounds box{{-1, -1, -1}, {1, 1, 1}};
  const Mesh m = meshOf(*scene, 0.05, true, &box);
  EXPECT_TRUE(watertight(m));
  EXPECT_NEAR(volume(m), 4 * 1.25, 0.01 * 4 * 1.25);
}

// The distance from p to the triangle abc (Ericson, "Real-Time Collision Detection", 5.1.5).
double pointTriangle(const double p[3], const float* a, const float* b, const float* c) {
  auto sub = [](const double* x, const float* y, double* o) {
    for (int i = 0; i < 3; ++i) o[i] = x[i] - y[i];
  };
  auto dot3 = [](const double* x, const double* y) {
    return x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
  };
  double ab[3], ac[3], ap[3], bp[3], cp[3], q[3];
  for (int i = 0; i < 3; ++i) ab[i] = double(b[i]) - a[i], ac[i] = double(c[i]) - a[i];
  sub(p, a, ap), sub(p, b, bp), sub(p, c, cp);
  const double d1 = dot3(ab, ap), d2 = dot3(ac, ap), d3 = dot3(ab, bp), d4 = dot3(ac, bp),
               d5 = dot3(ab, cp), d6 = dot3(ac, cp);
  auto at = [&](double v, double w) {
    for (int i = 0; i < 3; ++i) q[i] = a[i] + ab[i] * v + ac[i] * w;
  };
  const double vc = d1 * d4 - d3 * d2, vb = d5 * d2 - d1 * d6, va = d3 * d6 - d5 * d4;
  if (d1 <= 0 && d2 <= 0)
    at(0, 0);
  else if (d3 >= 0 && d4 <= d3)
    at(1, 0);
  else if (vc <= 0 && d1 >= 0 && d3 <= 0)
    at(d1 / (d1 - d3), 0);
  else if (d6 >= 0 && d5 <= d6)
    at(0, 1);
  else if (vb <= 0 && d2 >= 0 && d6 <= 0)
    at(0, d2 / (d2 - d6));
  else if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    at(1 - w, w);
  } else {
    const double den = 1 / (va + vb + vc);
    at(vb * den, vc * den);
  }
  return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                   (p[2] - q[2]) * (p[2] - q[2]));
}

// A box with a ball carved out of its middle: its twelve edges survive whole. Plain marching
// cubes cuts them off; with sharp features the mesh follows them.
TEST(Mesher, SharpFeaturesFollowTheEdges) {
  const auto scene =
      sceneOf("subtraction:\n    - box: {size: [1, 1, 1]}\n    - sphere: {radius: 1.3}");
  const double voxel = 2.3 / 64;
  const Bounds b{{-1.13, -1.12, -1.11}, {1.17, 1.16, 1.15}};  // the edges off the grid's planes
  double off[2] = {0, 0};
  for (int sharp = 0; sharp < 2; ++sharp) {
    MeshOptions o;
    o.bounds = b;
    o.voxel = voxel;
    o.sharpAngle = sharp ? 30.0f : 0.0f;
    MemorySink sink;
    meshScene(*scene, o, sink);
    const Mesh& m = sink.mesh;
    EXPECT_TRUE(watertight(m)) << "sharp " << sharp;
    // Points along the edges (away from the corners), each's distance to the mesh.
    for (int axis = 0; axis < 3; ++axis)
      for (int k = 0; k < 4; ++k)
        for (double t = -0.8; t <= 0.8; t += 0.0173) {
          double p[3];
          p[axis] = t;
          p[(axis + 1) % 3] = k & 1 ? 1.0 : -1.0;
          p[(axis + 2) % 3] = k & 2 ? 1.0 : -1.0;
          double best = 1e30;
          for (size_t i = 0; i < m.triangleCount(); ++i) {
            const float* v0 = &m.positions[3 * m.triangles[3 * i]];
            if (std::abs(v0[0] - p[0]) > 2 * voxel || std::abs(v0[1] - p[1]) > 2 * voxel ||
                std::abs(v0[2] - p[2]) > 2 * voxel)
              continue;
            best = std::min(best, pointTriangle(p, v0, &m.positions[3 * m.triangles[3 * i + 1]],
                                                &m.positions[3 * m.triangles[3 * i + 2]]));
          }
          off[sharp] = std::max(off[sharp], best);
        }
  }
  EXPECT_GT(off[0], 0.2 * voxel);  // marching cubes' cut edges
  EXPECT_LT(off[1], 0.01 * voxel);
  // A box's area, which plain marching cubes misses by 3 % at this voxel (the test above).
  const auto box = sceneOf("box: {size: [0.8, 0.5, 0.3]}");
  MeshOptions o;
  ASSERT_TRUE(sceneBounds(*box, o.bounds));
  o.voxel = 0.04;
  o.sharpAngle = 30.0f;
  MemorySink sink;
  meshScene(*box, o, sink);
  EXPECT_TRUE(watertight(sink.mesh));
  EXPECT_NEAR(area(sink.mesh), 8 * (0.8 * 0.5 + 0.5 * 0.3 + 0.8 * 0.3), 1e-3);
  EXPECT_NEAR(volume(sink.mesh), 8 * 0.8 * 0.5 * 0.3, 1e-4);
}

bool sameMesh(const Mesh& a, const Mesh& b) {
  return a.positions == b.positions && a.triangles == b.triangles && a.normals == b.normals;
}

// Skipping the bricks the estimate proves empty changes nothing, fractals included (their
// estimates are the least exact), at a voxel small enough that most bricks are skipped.
TEST(Mesher, PrunedAndDenseMeshesAreEqual) {
  const char* objects[] = {
      "mandelbulb: {power: 8, iterations: 8}",
      "menger: {iterations: 4}",
      "subtraction:\n    - box: {size: [1, 1, 1]}\n    - sphere: {radius: 1.3}",
  };
  for (const char* obj : objects) {
    SCOPED_TRACE(obj);
    const auto scene = sceneOf(obj);
    MeshOptions o;
    ASSERT_TRUE(sceneBounds(*scene, o.bounds));
    o.voxel = (o.bounds.hi[0] - o.bounds.lo[0]) / 120;
    MemorySink pruned, dense;
    const MeshStats ps = meshScene(*scene, o, pruned);
    o.prune = false;
    const MeshStats ds = meshScene(*scene, o, dense);
    EXPECT_GT(pruned.mesh.triangleCount(), 1000u);
    EXPECT_TRUE(sameMesh(pruned.mesh, dense.mesh));
    EXPECT_LT(ps.samples, ds.samples * 3 / 4);  // and the pruning skips a good part of the grid
    EXPECT_TRUE(watertight(pruned.mesh));
  }
}

// Fractal meshes: closed, and every vertex on the surface (the estimate there within a voxel).
TEST(Mesher, FractalMeshesAreClosedAndOnTheSurface) {
  for (const char* obj : {"mandelbulb: {power: 8, iterations: 8}", "menger: {iterations: 4}"}) {
    SCOPED_TRACE(obj);
    const auto scene = sceneOf(obj);
    MeshOptions o;
    ASSERT_TRUE(sceneBounds(*scene, o.bounds));
    o.voxel = (o.bounds.hi[0] - o.bounds.lo[0]) / 256;
    MemorySink sink;
    const MeshStats st = meshScene(*scene, o, sink);
    const Mesh& m = sink.mesh;
    EXPECT_EQ(st.vertices, m.vertexCount());
    EXPECT_TRUE(watertight(m));
    const size_t n = m.vertexCount();
    std::vector<float> x(n), y(n), z(n), d(n);
    for (size_t i = 0; i < n; ++i)
      x[i] = m.positions[3 * i], y[i] = m.positions[3 * i + 1], z[i] = m.positions[3 * i + 2];
    distanceField(scene->program, x.data(), y.data(), z.data(), n, d.data());
    // Outside, the estimate bounds the distance to the surface: no vertex is a voxel away.
    // Inside, an escape-time estimate can jump (its magnitude means little there): a vertex where
    // it is below -voxel must still have the outside within a voxel (sampled along the axes).
    // And nearly all vertices have the estimate within a voxel of zero.
    size_t far = 0, outsideFar = 0;
    std::vector<float> nx, ny, nz;
    for (size_t i = 0; i < n; ++i) {
      if (std::abs(d[i]) <= o.voxel) continue;
      ++far;
      outsideFar += !(d[i] < 0);
      for (int a = 0; a < 6; ++a)
        for (int k = 1; k <= 4; ++k) {
          const float s = (a & 1 ? 0.25f : -0.25f) * k * float(o.voxel);
          nx.push_back(x[i] + (a / 2 == 0 ? s : 0.0f));
          ny.push_back(y[i] + (a / 2 == 1 ? s : 0.0f));
          nz.push_back(z[i] + (a / 2 == 2 ? s : 0.0f));
        }
    }
    EXPECT_EQ(outsideFar, 0u);
    EXPECT_LT(far, n / 100) << "of " << n << " vertices";
    std::vector<float> nd(nx.size());
    distanceField(scene->program, nx.data(), ny.data(), nz.data(), nx.size(), nd.data());
    size_t stranded = 0;
    for (size_t i = 0; i < far; ++i)
      stranded += !(*std::max_element(&nd[24 * i], &nd[24 * i] + 24) >= 0);
    // (A handful, 1 in 15 000 at this grid, sit where the estimate jumps across a thin shell of
    // the inside: their grid edge's outside end is within the voxel, off these sample points.)
    EXPECT_LT(stranded, n / 5000);
  }
}

// Every example scene meshes, closed, with its default bounds and level (fractal estimates that
// are not signed inside, endless scenes, planes and repetitions included).
TEST(Mesher, EveryExampleSceneMeshesClosed) {
  for (const std::string& name : rm::test::exampleNames()) {
    SCOPED_TRACE(name);
    const Scene scene = rm::test::smallExampleScene(name, 16, 16, 1);
    const auto compiled = compileScene(scene);
    MeshOptions o;
    defaultBounds(scene, o.bounds);
    o.voxel = voxelFor(o.bounds, 32);
    o.level = defaultLevel(*compiled, o.voxel);
    MemorySink sink;
    meshScene(*compiled, o, sink);
    EXPECT_GT(sink.mesh.triangleCount(), 50u);
    EXPECT_TRUE(watertight(sink.mesh));
  }
}

}  // namespace
}  // namespace rm::mesh
