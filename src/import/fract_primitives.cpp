// Mandelbulber's primitives (the primitive_TYPE_N_* settings: boxes, spheres, planes, cylinders,
// tori and water beside the fractal) as scene nodes, combined with the fractal in their
// calculation order as Mandelbulber's cPrimitives::TotalDistance does (src/primitives.cpp,
// Mandelbulber 2.20): each by union, intersection or subtraction with all before it.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>

#include "import/fract_scene.h"

namespace rm::fract {

namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

using Matrix = std::array<std::array<double, 3>, 3>;

Matrix product(const Matrix& a, const Matrix& b) {
  Matrix c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) c[i][j] += a[i][k] * b[k][j];
  return c;
}

Matrix transpose(const Matrix& a) {
  Matrix t{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) t[i][j] = a[j][i];
  return t;
}

Vec3d times(const Matrix& a, const Vec3d& v) {
  return Vec3d(a[0][0] * v.x + a[0][1] * v.y + a[0][2] * v.z,
               a[1][0] * v.x + a[1][1] * v.y + a[1][2] * v.z,
               a[2][0] * v.x + a[2][1] * v.y + a[2][2] * v.z);
}

// Mandelbulber's SetRotation2: Rz(z) Ry(y) Rx(x), angles in degrees; a primitive's own
// coordinates are this times (point - position).
Matrix rotation2(const Vec3d& degrees) {
  const auto axis = [](int a, double angle) {
    const double c = std::cos(angle * kDegree), s = std::sin(angle * kDegree);
    Matrix r{};
    const int i = (a + 1) % 3, j = (a + 2) % 3;
    r[a][a] = 1.0;
    r[i][i] = c;
    r[j][j] = c;
    r[i][j] = -s;
    r[j][i] = s;
    return r;
  };
  return product(product(axis(2, degrees.z), axis(1, degrees.y)), axis(0, degrees.x));
}

// A rotation matrix as raymarch's `rotate: {axis, angle}` (by its quaternion), or "" for none.
std::string axisAngle(const Matrix& r) {
  double w, x, y, z;
  const double tr = r[0][0] + r[1][1] + r[2][2];
  if (tr > 0.0) {
    const double s = std::sqrt(tr + 1.0) * 2.0;
    w = 0.25 * s, x = (r[2][1] - r[1][2]) / s, y = (r[0][2] - r[2][0]) / s,
    z = (r[1][0] - r[0][1]) / s;
  } else if (r[0][0] > r[1][1] && r[0][0] > r[2][2]) {
    const double s = std::sqrt(1.0 + r[0][0] - r[1][1] - r[2][2]) * 2.0;
    w = (r[2][1] - r[1][2]) / s, x = 0.25 * s, y = (r[0][1] + r[1][0]) / s,
    z = (r[0][2] + r[2][0]) / s;
  } else if (r[1][1] > r[2][2]) {
    const double s = std::sqrt(1.0 + r[1][1] - r[0][0] - r[2][2]) * 2.0;
    w = (r[0][2] - r[2][0]) / s, x = (r[0][1] + r[1][0]) / s, y = 0.25 * s,
    z = (r[1][2] + r[2][1]) / s;
  } else {
    const double s = std::sqrt(1.0 + r[2][2] - r[0][0] - r[1][1]) * 2.0;
    w = (r[1][0] - r[0][1]) / s, x = (r[0][2] + r[2][0]) / s, y = (r[1][2] + r[2][1]) / s,
    z = 0.25 * s;
  }
  const double n = std::sqrt(x * x + y * y + z * z);
  const double angle = 2.0 * std::atan2(n, w) / kDegree;
  if (n < 1e-9 || std::abs(angle) < 1e-7) return "";
  const auto r9 = [](double v) { return std::round(v * 1e9) / 1e9; };
  return "{axis: " + vec(Vec3d(r9(x / n), r9(y / n), r9(z / n))) + ", angle: " + num(r9(angle)) +
         "}";
}

struct Found {
  std::string type;
  int order;
};

// The shape's node line, for the primitive's type; "" for one raymarch cannot draw.
std::string shapeOf(SectionValues& m, const std::string& name, const std::string& type) {
  const auto key = [&](const char* k) { return name + "_" + k; };
  // A size Mandelbulber would draw nothing with (zero, negative) leaves the primitive out.
  bool ok = true;
  const auto size = [&](const char* k, double def) {
    const double v = m.number(key(k), def);
    if (!(v > 0.0)) {
      m.approximate(key(k), "must be above 0: the primitive is left out");
      ok = false;
    }
    return v;
  };
  std::string shape;
  if (type == "sphere") {
    shape = "sphere: {radius: " + num(size("radius", 1.0)) + "}";
  } else if (type == "box") {
    // Mandelbulber's rounding is added around the box; raymarch's is kept inside it.
    const Vec3d s = m.vec3(key("size"), Vec3d(1.0));
    if (!(s.x > 0.0 && s.y > 0.0 && s.z > 0.0)) {
      m.approximate(key("size"), "must be above 0: the primitive is left out");
      ok = false;
    }
    const double round = std::max(0.0, m.number(key("rounding"), 0.0));
    const double rounding = round < 1e-9 ? 0.0 : round;
    const auto half = [&](double v) { return std::round((v / 2.0 + rounding) * 1e9) / 1e9; };
    shape = "box: {size: " + vec(Vec3d(half(s.x), half(s.y), half(s.z))) +
            (rounding > 0.0 ? ", rounding: " + num(rounding) : std::string()) + "}";
  } else if (type == "cylinder") {
    if (!m.flag(key("caps"), true)) m.approximate(key("caps"), "drawn with its caps, solid");
    const double radius = size("radius", 1.0);
    shape = "cylinder: {radius: " + num(radius) +
            ", half_height: " + num(size("height", 1.0) / 2.0) + "}";
  } else if (type == "torus") {
    if (m.number(key("radius_lpow"), 0.0) != 0.0 || m.number(key("tube_radius_lpow"), 0.0) != 0.0)
      m.approximate(key("radius_lpow"), "drawn round (the powers of its radii are left out)");
    const double radius = size("radius", 1.0);
    shape = "torus: {major_radius: " + num(radius) +
            ", minor_radius: " + num(size("tube_radius", 0.2)) + "}";
  } else if (type == "plane" || type == "water") {
    if (type == "water") m.approximate(key("enabled"), "drawn as a flat plane, without its waves");
    shape = "plane: {normal: [0, 0, 1], offset: 0}";
  }
  return ok ? shape : std::string();
}

}  // namespace

std::vector<PrimitiveNode> readPrimitives(SectionValues& m) {
  std::map<std::string, Found> found;
  for (const std::string& k : m.unread()) {
    if (k.rfind("primitive_", 0) != 0) continue;
    const size_t a = k.find('_', 10), b = a == std::string::npos ? a : k.find('_', a + 1);
    if (b == std::string::npos) continue;
    const std::string index = k.substr(a + 1, b - a - 1);
    if (index.empty() || !std::all_of(index.begin(), index.end(), ::isdigit)) continue;
    found.emplace(k.substr(0, b), Found{k.substr(10, a - 10), 0});
  }
  std::vector<std::pair<std::string, Found>> list(found.begin(), found.end());
  for (auto& [name, f] : list) f.order = m.integer(name + "_calculation_order", 1);
  std::stable_sort(list.begin(), list.end(),
                   [](const auto& a, const auto& b) { return a.second.order < b.second.order; });
  const Vec3d allPosition = m.vec3("all_primitives_position", Vec3d(0.0));
  const Matrix all = rotation2(m.vec3("all_primitives_rotation", Vec3d(0.0)));
  static const char* kOps[] = {"intersection", "union", "subtraction", "subtraction"};
  std::vector<PrimitiveNode> nodes;
  for (auto& [name, f] : list) {
    std::set<std::string> keys;
    for (const std::string& k : m.unread())
      if (k.rfind(name + "_", 0) == 0) keys.insert(k);
    const int line = m.line(name + "_enabled");
    if (!m.flag(name + "_enabled", false)) {
      for (const std::string& k : keys) m.skip(k);
      continue;
    }
    static const std::set<std::string> kShapes = {"sphere", "box",   "cylinder",
                                                  "torus",  "plane", "water"};
    if (!kShapes.count(f.type)) {
      m.ignore(name + "_enabled", "'" + f.type + "' is not a primitive raymarch can draw");
      for (const std::string& k : keys) m.skip(k);
      continue;
    }
    const std::string shape = shapeOf(m, name, f.type);
    if (shape.empty()) {
      for (const std::string& k : keys) m.skip(k);
      continue;
    }
    const int op = std::clamp(m.integer(name + "_boolean_operator", 1), 0, 3);
    if (m.flag(name + "_empty", false))
      m.approximate(name + "_empty", "drawn solid, not as a hollow shell");
    if (m.integer(name + "_material_id", 1) != 1)
      m.approximate(name + "_material_id", "drawn with the fractal's material");
    PrimitiveNode node{kOps[op], op == 3, {shape}, line};
    const Vec3d position = m.vec3(name + "_position", Vec3d(0.0));
    const Matrix own = rotation2(m.vec3(name + "_rotation", Vec3d(0.0)));
    // Mandelbulber evaluates own (all (p - allPosition) - position); the node's rotation is the
    // inverse of own all, its translation allPosition + all^T position.
    const std::string rotate = axisAngle(transpose(product(own, all)));
    const Vec3d t = times(transpose(all), position);
    const Vec3d translate(allPosition.x + t.x, allPosition.y + t.y, allPosition.z + t.z);
    const Vec3d repeat = m.vec3(name + "_repeat", Vec3d(0.0));
    if (repeat.x > 0.0 || repeat.y > 0.0 || repeat.z > 0.0)
      node.lines.push_back(
          "repeat: {period: " +
          vec(Vec3d(std::max(0.0, repeat.x), std::max(0.0, repeat.y), std::max(0.0, repeat.z))) +
          "}");
    if (!rotate.empty()) node.lines.push_back("rotate: " + rotate);
    if (translate.x != 0.0 || translate.y != 0.0 || translate.z != 0.0)
      node.lines.push_back("translate: " + vec(translate));
    nodes.push_back(node);
  }
  m.skip("all_primitives_position");
  m.skip("all_primitives_rotation");
  return nodes;
}

}  // namespace rm::fract
