// Tests of the flat shapes (sdf/primitives/shapes2d.h) and of extrude and revolve, against the
// solids they must equal (an extruded circle is a cylinder, a revolved circle a torus, an extruded
// rectangle or square polygon a box), a polygon with a hole against its membership, and text
// against its own outline: the extruded text's meshed volume is the outline's area (the shoelace
// formula over its edges) times the thickness.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "engine/field.h"
#include "field_support.h"
#include "mesh/mesher.h"
#include "mesh_measures.h"
#include "scene/scene.h"
#include "scene/text_outline.h"

namespace rm {
namespace {

std::unique_ptr<CompiledScene> sceneOf(const std::string& object) {
  return test::objectScene(object);
}

double dist(const CompiledScene& s, double x, double y, double z) {
  return test::distanceOf(s, x, y, z);
}

void expectSameField(const std::string& a, const std::string& b, double tol) {
  SCOPED_TRACE(a + " against " + b);
  const auto sa = sceneOf(a), sb = sceneOf(b);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int i = 0; i < 500; ++i) {
    const double x = u(rng), y = u(rng), z = u(rng);
    ASSERT_NEAR(dist(*sa, x, y, z), dist(*sb, x, y, z), tol) << "at " << x << " " << y << " " << z;
  }
}

TEST(Shapes2d, ExtrudedAndRevolvedTheyAreTheSolids) {
  expectSameField("  circle: {radius: 0.6}\n  extrude: 1.4\n",
                  "  cylinder: {radius: 0.6, half_height: 0.7}\n", 1e-5);
  expectSameField("  rectangle: {width: 1.2, height: 0.8}\n  extrude: 0.6\n",
                  "  box: {size: [0.6, 0.4, 0.3]}\n", 1e-5);
  expectSameField(
      "  polygon: {points: [[-0.6, -0.4], [0.6, -0.4], [0.6, 0.4], [-0.6, 0.4]]}\n"
      "  extrude: 0.6\n",
      "  box: {size: [0.6, 0.4, 0.3]}\n", 1e-5);
  expectSameField("  circle: {radius: 0.25}\n  revolve: 1\n",
                  "  torus: {major_radius: 1, minor_radius: 0.25}\n", 1e-5);
  // In the node's frame: scaled with the node.
  expectSameField("  circle: {radius: 0.3}\n  extrude: 0.7\n  scale: 2\n",
                  "  cylinder: {radius: 0.6, half_height: 0.7}\n", 1e-5);
}

TEST(Shapes2d, APolygonWithAHoleIsItsRing) {
  const auto s = sceneOf(
      "  polygon:\n    contours:\n      - [[-1, -1], [1, -1], [1, 1], [-1, 1]]\n"
      "      - [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]]\n");
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int i = 0; i < 500; ++i) {
    const double x = u(rng), y = u(rng);
    const double m = std::max(std::abs(x), std::abs(y));
    const bool inside = m <= 1 && m >= 0.5;
    // The exact distance to the ring's boundary: to the outer square or the inner one.
    const double outer =
        std::hypot(std::max(std::abs(x) - 1, 0.0), std::max(std::abs(y) - 1, 0.0)) +
        std::min(m - 1, 0.0);
    const double inner =
        std::hypot(std::max(std::abs(x) - 0.5, 0.0), std::max(std::abs(y) - 0.5, 0.0)) +
        std::min(m - 0.5, 0.0);
    const double expected = std::max(outer, -inner);
    const double d = dist(*s, x, y, 0.3);
    ASSERT_EQ(d < 0, inside) << x << " " << y;
    ASSERT_NEAR(d, expected, 1e-5) << x << " " << y;
  }
}

TEST(Shapes2d, ExtrudedTextHasItsOutlinesAreaTimesItsThickness) {
  const std::vector<float> e = textEdges("Hi8", defaultFontPath(), 1.0f);
  ASSERT_GT(e.size(), 40u);
  double area = 0;  // the shoelace formula over the edges (TrueType winds outer contours
  for (size_t i = 0; i < e.size(); i += 4)  // clockwise, holes counter-clockwise)
    area += 0.5 * (double(e[i]) * e[i + 3] - double(e[i + 2]) * e[i + 1]);
  area = std::abs(area);
  const auto s = sceneOf("  text: {string: Hi8, size: 1}\n  extrude: 0.2\n");
  mesh::MeshOptions o;
  ASSERT_TRUE(mesh::sceneBounds(*s, o.bounds));
  o.voxel = 0.01;
  mesh::MemorySink sink;
  mesh::meshScene(*s, o, sink);
  EXPECT_NEAR(test::meshVolume(sink.mesh), area * 0.2, 0.02 * area * 0.2);
}

TEST(Shapes2d, BadOutlinesAndFontsAreNamed) {
  auto error = [](const std::string& object) {
    try {
      compileScene(parseScene("object:\n" + object, "<test>"));
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(error("  polygon: {points: [[0, 0], [1, 0]]}\n").find("at least three"),
            std::string::npos);
  EXPECT_NE(error("  polygon: {points: [[0, 0], [1, 0], [1, 1]], contours: []}\n").find("not both"),
            std::string::npos);
  EXPECT_NE(error("  text: {string: Hi, font: /no/such.ttf}\n").find("cannot open the font file"),
            std::string::npos);
  EXPECT_NE(error("  text: {string: [1]}\n").find("string"), std::string::npos);
  EXPECT_NE(error("  circle: {}\n  extrude: 0\n").find("extrude"), std::string::npos);
}

}  // namespace
}  // namespace rm
