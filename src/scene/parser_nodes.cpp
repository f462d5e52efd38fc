// Scene nodes: shapes (their parameters read from the shape table), combinations, and the
// transforms of a node (translate, rotate, scale, mirror, repeat) and its shaping operators
// (circular array, twist, bend, elongate, offset, shell).
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/suggest.h"
#include "scene/parser_internal.h"
#include "scene/text_outline.h"

namespace rm::parsing {

SceneNode SceneParser::combinationOf(const YAML::Node& list, const std::string& what, Op op) {
  SceneNode c;
  c.kind = SceneNode::Kind::Combination;
  c.op = op;
  c.line = list.Mark().line + 1;
  c.column = list.Mark().column + 1;
  r_.plain(list, what);
  if (!list.IsSequence() || list.size() == 0)
    r_.fail(list, what + ": expected a non-empty list of nodes, got " + Reader::show(list));
  for (size_t i = 0; i < list.size(); ++i)
    c.children.push_back(node(list[i], what + "[" + std::to_string(i) + "]"));
  return c;
}

SceneNode SceneParser::node(const YAML::Node& n, const std::string& what) {
  if (++nodes_ > kMaxSceneNodes)
    r_.fail(n, shortPath(what) + ": the scene has more than " + std::to_string(kMaxSceneNodes) +
                   " nodes (counting every use of a YAML alias; a scene's program holds at most " +
                   std::to_string(Program::kMaxInstrs) + " instructions)");
  if (depth_ >= kMaxSceneDepth)
    r_.fail(n, shortPath(what) + ": nodes are nested more than " + std::to_string(kMaxSceneDepth) +
                   " deep (or a YAML alias refers to itself)");
  struct Nest {
    int& d;
    explicit Nest(int& depth) : d(++depth) {}
    ~Nest() { --d; }
  } nest(depth_);
  if (!n.IsMap())
    r_.fail(n, what + ": expected a node (a map such as {sphere: {radius: 1}}), got " +
                   Reader::show(n));
  static const std::vector<std::pair<std::string, Op>> kCombinations = {
      {"union", Op::Union},
      {"intersection", Op::Intersection},
      {"subtraction", Op::Subtraction},
      {"mix", Op::Mix}};
  MapReader m(r_, n, what);  // rejects a key given twice
  std::string kind;
  YAML::Node kindValue;
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string key = r_.key(it->first, what);
    bool isKind = findShape(key.c_str()) != nullptr;
    for (const auto& c : kCombinations) isKind = isKind || key == c.first;
    if (!isKind) continue;
    if (!kind.empty())
      r_.fail(it->first,
              what + ": a node has one kind, but both '" + kind + "' and '" + key + "' are given");
    kind = key;
    kindValue = it->second;
  }
  if (kind.empty()) {
    std::string list;
    std::vector<std::string> kinds;
    for (const auto& e : kShapeTable) kinds.emplace_back(e.name);
    for (const auto& c : kCombinations) kinds.push_back(c.first);
    for (const std::string& k : kinds) list += (list.empty() ? "" : ", ") + k;
    // A mistyped kind is one of the node's keys.
    std::string hint;
    if (n.IsMap())
      for (auto it = n.begin(); it != n.end() && hint.empty(); ++it)
        if (it->first.IsScalar()) hint = didYouMean(it->first.Scalar(), kinds);
    r_.fail(n, what + ": expected a node kind, one of: " + list + hint);
  }
  m.get(kind);
  SceneNode out;
  out.line = n.Mark().line + 1;
  out.column = n.Mark().column + 1;
  const std::string path = what + "." + kind;
  if (const ShapeEntry* shape = findShape(kind.c_str())) {
    out.kind = SceneNode::Kind::Shape;
    out.op = shape->op;
    const YAML::Node value =
        shape->op == Op::IterationProgram ? withFormula(*shape, kindValue, path) : kindValue;
    MapReader p(r_, value, path);
    for (int i = 0; i < shape->paramCount; ++i) param(p, shape->params[i], path, out.params);
    if (shape->op == Op::IterationProgram) out.extra = iterationProgram(p, path);
    if (shape->op == Op::Polygon) out.extra = polygonEdges(p, path);
    if (shape->op == Op::Text) out.extra = textOutline(p, path, out.params[0]);
    p.finish();
    const std::string problem = shape->check(out.params.data());
    if (!problem.empty()) r_.fail(kindValue, path + ": " + problem);
  } else {
    Op op = Op::Union;
    for (const auto& c : kCombinations)
      if (c.first == kind) op = c.second;
    const SceneNode c = combinationOf(kindValue, path, op);
    out.kind = c.kind;
    out.op = c.op;
    out.children = c.children;
    if (op == Op::Mix) {
      if (c.children.size() != 2)
        r_.fail(kindValue,
                path + ": expected two nodes to mix, got " + std::to_string(c.children.size()));
      if (auto v = m.get("amount")) out.amount = r_.number(*v, what + ".amount", 0.0f, 1.0f);
    } else if (auto v = m.get("blend")) {
      out.blend = r_.number(*v, what + ".blend", 0.0f);
    }
  }
  if (auto v = m.get("translate")) out.translate = r_.vec3(*v, what + ".translate");
  if (auto v = m.get("rotate")) out.rotate = rotation(*v, what + ".rotate");
  if (auto v = m.get("scale")) {
    if (v->IsSequence()) {
      const auto s = r_.vector(*v, what + ".scale", 3, 0.0f, kNoMax, true);
      if (s[0] == s[1] && s[1] == s[2])
        out.scale = s[0];
      else
        out.scaleAxes = std::array<float, 3>{s[0], s[1], s[2]};
    } else {
      out.scale = r_.number(*v, what + ".scale", 0.0f, kNoMax, true);
    }
  }
  if (auto v = m.get("mirror")) out.mirror = mirror(*v, what + ".mirror");
  if (auto v = m.get("repeat")) out.repeat = repeat(*v, what + ".repeat");
  if (auto v = m.get("circular_array"))
    out.circularArray = r_.integer(*v, what + ".circular_array", 1, 10000);
  if (auto v = m.get("twist")) out.twist = r_.number(*v, what + ".twist");
  if (auto v = m.get("bend")) out.bend = r_.number(*v, what + ".bend");
  if (auto v = m.get("elongate")) {
    const auto e = r_.vector(*v, what + ".elongate", 3, 0.0f, kNoMax, false);
    out.elongate = std::array<float, 3>{e[0], e[1], e[2]};
  }
  if (auto v = m.get("revolve")) out.revolve = r_.number(*v, what + ".revolve");
  if (auto v = m.get("extrude")) out.extrude = r_.number(*v, what + ".extrude", 0.0f, kNoMax, true);
  if (auto v = m.get("offset")) out.offset = r_.number(*v, what + ".offset");
  if (auto v = m.get("shell")) out.shell = r_.number(*v, what + ".shell", 0.0f, kNoMax, true);
  if (auto v = m.get("material")) out.material = materialRef(*v, what + ".material", *scene_);
  m.finish();
  return out;
}

void SceneParser::param(MapReader& m, const ParamSpec& spec, const std::string& path,
                        std::vector<float>& out) {
  const std::string what = path + "." + spec.name;
  const bool excl = (spec.flags & kExclusiveMin) != 0;
  const int count = paramFloatCount(spec.type);
  auto v = m.get(spec.name);
  if (!v) {
    for (int i = 0; i < count; ++i) out.push_back(spec.def[i]);
    return;
  }
  if (spec.type == ParamType::Float) {
    out.push_back(r_.number(*v, what, spec.minValue, spec.maxValue, excl));
  } else if (spec.type == ParamType::Int) {
    out.push_back(static_cast<float>(
        r_.integer(*v, what, static_cast<int>(spec.minValue), static_cast<int>(spec.maxValue))));
  } else {
    const auto vec = r_.vector(*v, what, count, spec.minValue, spec.maxValue, excl);
    if ((spec.flags & kNonZero) &&
        std::all_of(vec.begin(), vec.end(), [](float x) { return x == 0.0f; }))
      r_.fail(*v, what + ": expected a non-zero vector");
    out.insert(out.end(), vec.begin(), vec.end());
  }
}

std::array<float, 9> SceneParser::rotation(const YAML::Node& n, const std::string& what) {
  auto axisAngle = [](Vec3f a, float deg) {
    const float t = deg * 3.14159265358979f / 180.0f, c = std::cos(t), s = std::sin(t), k = 1 - c;
    return std::array<float, 9>{
        c + a.x * a.x * k,       a.x * a.y * k - a.z * s, a.x * a.z * k + a.y * s,
        a.y * a.x * k + a.z * s, c + a.y * a.y * k,       a.y * a.z * k - a.x * s,
        a.z * a.x * k - a.y * s, a.z * a.y * k + a.x * s, c + a.z * a.z * k};
  };
  auto mul = [](const std::array<float, 9>& a, const std::array<float, 9>& b) {
    std::array<float, 9> r{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) r[3 * i + j] += a[3 * i + k] * b[3 * k + j];
    return r;
  };
  r_.plain(n, what);
  if (n.IsMap()) {
    const AxisAngle aa = parsing::axisAngle(r_, n, what);
    return axisAngle(aa.axis, aa.degrees);
  }
  if (!n.IsSequence())
    r_.fail(n, what + ": expected [x, y, z] angles in degrees or {axis, angle}, got " +
                   Reader::show(n));
  const Vec3f e = r_.vec3(n, what);
  // Rotate about x, then y, then z (fixed axes): R = Rz Ry Rx.
  return mul(axisAngle(Vec3f(0, 0, 1), e.z),
             mul(axisAngle(Vec3f(0, 1, 0), e.y), axisAngle(Vec3f(1, 0, 0), e.x)));
}

std::array<float, 3> SceneParser::mirror(const YAML::Node& n, const std::string& what) {
  std::array<float, 3> flags{0, 0, 0};
  auto axis = [&](const YAML::Node& a) {
    const std::string s = r_.word(a, what, {"x", "y", "z"});
    flags[s[0] - 'x'] = 1.0f;
  };
  r_.plain(n, what);
  if (n.IsSequence()) {
    if (n.size() == 0) r_.fail(n, what + ": expected at least one axis (x, y or z)");
    for (size_t i = 0; i < n.size(); ++i) axis(n[i]);
  } else {
    axis(n);
  }
  return flags;
}

std::array<float, 6> SceneParser::repeat(const YAML::Node& n, const std::string& what) {
  MapReader m(r_, n, what);
  auto period = m.get("period");
  if (!period)
    r_.fail(n, what + ": expected a 'period' [x, y, z] (0 = no repetition on that axis)");
  const Vec3f p = r_.vec3(*period, what + ".period", 0.0f);
  if (p.x == 0.0f && p.y == 0.0f && p.z == 0.0f)
    r_.fail(*period, what + ".period: expected at least one axis with a period above 0");
  std::array<float, 6> out{p.x, p.y, p.z, -1.0f, -1.0f, -1.0f};
  if (auto l = m.get("limit")) {
    r_.plain(*l, what + ".limit");
    if (!l->IsSequence() || l->size() != 3)
      r_.fail(*l, what + ".limit: expected a list of 3 integers (copies on each side), got " +
                      Reader::show(*l));
    for (int i = 0; i < 3; ++i)
      out[3 + i] = static_cast<float>(
          r_.integer((*l)[i], what + ".limit[" + std::to_string(i) + "]", 0, 1000000));
  }
  m.finish();
  return out;
}

// A polygon's outline: `points` (one contour, [x, y] each) or `contours` (a list of them), as
// edges after their count.
std::vector<float> SceneParser::polygonEdges(MapReader& m, const std::string& path) {
  std::vector<std::vector<std::array<float, 2>>> contours;
  auto contour = [&](const YAML::Node& n, const std::string& what) {
    r_.plain(n, what);
    if (!n.IsSequence() || n.size() < 3)
      r_.fail(n,
              what + ": expected a list of at least three [x, y] points, got " + Reader::show(n));
    std::vector<std::array<float, 2>> c;
    for (size_t i = 0; i < n.size(); ++i) {
      const auto v = r_.vector(n[i], what + "[" + std::to_string(i) + "]", 2);
      c.push_back({v[0], v[1]});
    }
    contours.push_back(std::move(c));
  };
  const auto points = m.get("points"), list = m.get("contours");
  if (points && list) r_.fail(*list, path + ": give points or contours, not both");
  if (points) contour(*points, path + ".points");
  if (list) {
    r_.plain(*list, path + ".contours");
    if (!list->IsSequence() || list->size() == 0)
      r_.fail(*list, path + ".contours: expected a list of point lists");
    for (size_t i = 0; i < list->size(); ++i)
      contour((*list)[i], path + ".contours[" + std::to_string(i) + "]");
  }
  if (!points && !list)  // the default: a regular hexagon of radius 0.5
    contours.push_back({{0.5f, 0.0f},
                        {0.25f, 0.4330127f},
                        {-0.25f, 0.4330127f},
                        {-0.5f, 0.0f},
                        {-0.25f, -0.4330127f},
                        {0.25f, -0.4330127f}});
  std::vector<float> e{0.0f};
  for (const auto& c : contours)
    for (size_t i = 0; i < c.size(); ++i) {
      const auto& a = c[i];
      const auto& b = c[(i + 1) % c.size()];
      e.insert(e.end(), {a[0], a[1], b[0], b[1]});
    }
  e[0] = static_cast<float>((e.size() - 1) / 4);
  if (e[0] > kMaxOutlineEdges)
    r_.fail(points ? *points : *list, path + ": the outline has " + std::to_string(int(e[0])) +
                                          " edges, more than " + std::to_string(kMaxOutlineEdges));
  return e;
}

// Text: `string` set in `font` (default DejaVu Sans; a path relative to the scene file's
// directory) at the size parsed already.
std::vector<float> SceneParser::textOutline(MapReader& m, const std::string& path, float size) {
  const auto str = m.get("string");
  if (str && (!str->IsScalar() || str->Scalar().empty()))
    r_.fail(*str, path + ".string: expected the text to write");
  const std::string text = str ? str->Scalar() : std::string("raymarch");
  if (text.size() > 200) r_.fail(*str, path + ".string: at most 200 characters");
  std::string font = defaultFontPath();
  YAML::Node at = str ? *str : m.node();
  if (const auto f = m.get("font")) {
    if (!f->IsScalar() || f->Scalar().empty()) r_.fail(*f, path + ".font: expected a font file");
    std::filesystem::path fp(f->Scalar());
    std::error_code ec;
    if (fp.is_relative() && std::filesystem::is_regular_file(r_.file(), ec))
      fp = std::filesystem::path(r_.file()).parent_path() / fp;
    font = fp.string();
    at = *f;
  }
  std::vector<float> edges;
  try {
    edges = textEdges(text, font, size);
  } catch (const TextOutlineError& e) {
    r_.fail(at, path + ": " + e.what());
  }
  const int n = static_cast<int>(edges.size() / 4);
  if (n > kMaxOutlineEdges)
    r_.fail(at, path + ": the text's outline has " + std::to_string(n) + " edges, more than " +
                    std::to_string(kMaxOutlineEdges) + " (write fewer letters)");
  edges.insert(edges.begin(), static_cast<float>(n));
  return edges;
}

}  // namespace rm::parsing
