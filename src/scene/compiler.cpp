// Scene tree -> flat Program: a postfix walk that emits point transforms around each subtree and
// folds n-ary combinations left to right. Shapes get their extra parameters (sdf/shape.h) filled
// by their prepare() hook, and the walk computes a sphere containing the whole scene (the scene
// bound: rays start where they enter it, whatever the features).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "scene/scene.h"
#include "sdf/shape_table.h"

namespace rm {
namespace {

constexpr double kPi = 3.14159265358979323846;

constexpr float kSunAngularRadius = 0.0047f;

// A sphere containing a subtree's surfaces, in the frame of its parent: more precisely one outside
// which the subtree's estimate is at least the distance to the sphere (so positive). The
// invariant holds for each shape (sdf/shape.h, boundingRadius) and every step below keeps it:
//   translate, rotate: rigid motions of point and sphere;
//   scale s: the estimate is s DE(p / s): centre and radius times s;
//   mirror: DE(p) = DE_child(fold(p)); zeroing the centre's mirrored coordinates c_m makes
//     |fold(p) - c| >= |p - c'| - |c_m|, so the radius grows by |c_m|;
//   bounded repeat: DE_child(p - k period) with |k_i| <= limit_i: the radius grows by
//     |limit * period|; unbounded repeat: unbounded;
//   union: min of the children, the sphere enclosing theirs; each smooth-union fold lowers the
//     minimum by at most k / 4 (Quilez's polynomial smooth minimum), so it grows by k / 4 per fold;
//   intersection (smooth too): >= every child's estimate: the smallest bounded child's sphere;
//   subtraction (smooth too): >= the first child's estimate: its sphere.
struct Ball {
  bool bounded = false;
  double c[3] = {0.0, 0.0, 0.0};
  double r = 0.0;
  // A flat shape's prism, endless along z: c and r bound its outline in the xy plane; bounded
  // once extruded or revolved (and not a bound of the scene until then).
  bool flat = false;
};

Ball enclosing(const Ball& a, const Ball& b) {
  if (!a.bounded || !b.bounded || a.flat != b.flat) return Ball{};
  const double d =
      std::sqrt((b.c[0] - a.c[0]) * (b.c[0] - a.c[0]) + (b.c[1] - a.c[1]) * (b.c[1] - a.c[1]) +
                (b.c[2] - a.c[2]) * (b.c[2] - a.c[2]));
  if (d + b.r <= a.r) return a;
  if (d + a.r <= b.r) return b;
  Ball e;
  e.bounded = true;
  e.r = 0.5 * (d + a.r + b.r);
  const double t = (e.r - a.r) / d;  // d > |a.r - b.r| >= 0 here
  for (int i = 0; i < 3; ++i) e.c[i] = a.c[i] + (b.c[i] - a.c[i]) * t;
  return e;
}

class Compiler {
 public:
  Compiler(const Scene& scene, Program& prog) : scene_(scene), prog_(prog) {}

  // Returns the distance-stack depth the subtree needs; `ball` receives its bound (above).
  int node(const SceneNode& n, int material, int pointDepth, Ball& ball) {
    if (n.material >= 0) material = n.material;
    const bool transformed = n.translate || n.rotate || n.scale || n.scaleAxes || n.mirror ||
                             n.repeat || n.circularArray || n.twist || n.bend || n.elongate ||
                             n.revolve;
    int twistParam = -1, bendParam = -1;
    if (transformed) {
      ++pointDepth;
      if (pointDepth > Program::kMaxStack) fail(n, "the scene nests transforms too deeply");
      emit(n, Op::PushPoint, 0, nullptr, 0);
      if (n.translate) {
        const float t[3] = {n.translate->x, n.translate->y, n.translate->z};
        emit(n, Op::Translate, 0, t, 3);
      }
      if (n.rotate) {
        // The point goes through the inverse rotation, the transpose.
        const auto& r = *n.rotate;
        const float inv[9] = {r[0], r[3], r[6], r[1], r[4], r[7], r[2], r[5], r[8]};
        emit(n, Op::Rotate, 0, inv, 9);
      }
      if (n.scale) emit(n, Op::Scale, 0, &*n.scale, 1);
      if (n.scaleAxes) {
        const auto& a = *n.scaleAxes;
        const float prm[4] = {a[0], a[1], a[2], std::min({a[0], a[1], a[2]})};
        emit(n, Op::ScaleAxes, 0, prm, 4);
      }
      if (n.mirror) emit(n, Op::Mirror, 0, n.mirror->data(), 3);
      if (n.repeat) emit(n, Op::Repeat, 0, n.repeat->data(), 6);
      if (n.circularArray) {
        const float prm[2] = {float(*n.circularArray), float(2 * kPi / *n.circularArray)};
        emit(n, Op::CircularArray, 0, prm, 2);
      }
      // The twist's and bend's bounds on their stretch are known once the object below is
      // compiled: filled in then.
      if (n.twist) {
        const float prm[2] = {float(*n.twist * kPi / 180), 1.0f};
        twistParam = prog_.numParams;
        emit(n, Op::Twist, 0, prm, 2);
      }
      if (n.bend) {
        const float prm[2] = {float(*n.bend * kPi / 180), 1.0f};
        bendParam = prog_.numParams;
        emit(n, Op::Bend, 0, prm, 2);
      }
      if (n.elongate) emit(n, Op::Elongate, 0, n.elongate->data(), 3);
      if (n.revolve) emit(n, Op::Revolve, 0, &*n.revolve, 1);
    }
    int depth;
    if (n.kind == SceneNode::Kind::Shape) {
      const ShapeEntry& shape = shapeEntry(n.op);
      // The parsed parameters, then the shape's extras, which its prepare() fills.
      std::vector<float> params = n.params;
      const long extras =
          shape.variableExtras ? static_cast<long>(n.extra.size()) : shape.extraParams;
      params.resize(params.size() + extras, 0.0f);
      std::copy(n.extra.begin(),
                n.extra.begin() + std::min<long>(static_cast<long>(n.extra.size()), extras),
                params.begin() + static_cast<long>(n.params.size()));
      shape.prepare(params.data(), prog_.features);
      emit(n, n.op, material, params.data(), static_cast<int>(params.size()));
      const float radius = shape.boundingRadius(params.data());
      ball = Ball{};
      if (shape.flatRadius) {
        ball.bounded = ball.flat = true;
        ball.r = shape.flatRadius(params.data());
      } else if (radius >= 0.0f && std::isfinite(radius)) {
        ball.bounded = true;
        ball.r = radius;
      }
      depth = 1;
    } else {
      depth = node(n.children[0], material, pointDepth, ball);
      const Op op = combinationOp(n);
      for (size_t i = 1; i < n.children.size(); ++i) {
        Ball child;
        const int d = 1 + node(n.children[i], material, pointDepth, child);
        if (d > depth) depth = d;
        if (op == Op::Mix)
          emit(n, op, 0, &n.amount, 1);
        else
          emit(n, op, 0, &n.blend, n.blend > 0.0f ? 1 : 0);
        ball = combine(n.op, ball, child);
        if (op == Op::SmoothUnion && ball.bounded) ball.r += 0.25 * n.blend;
      }
    }
    if (depth > Program::kMaxStack) fail(n, "the scene's combinations nest too deeply");
    if (n.revolve) {  // the outline at (|p.xy| - r, p.z): within the disc of its bound
      if (ball.bounded && ball.flat) {
        const double out = std::abs(*n.revolve) + std::abs(ball.c[0]) + ball.r,
                     up = std::abs(ball.c[1]) + ball.r;
        ball = Ball{};
        ball.bounded = true;
        ball.r = std::sqrt(out * out + up * up);
      } else {
        ball = Ball{};
      }
    }
    if (n.extrude) {
      const float half = 0.5f * *n.extrude;
      emit(n, Op::Extrude, 0, &half, 1);
      if (ball.bounded && ball.flat) {
        ball.flat = false;
        ball.r = std::sqrt(ball.r * ball.r + double(half) * half);
        ball.c[2] = 0.0;
      } else if (!ball.bounded) {
        ball = Ball{};
      }
    }
    if (n.offset) {
      emit(n, Op::Offset, 0, &*n.offset, 1);
      if (ball.bounded) ball.r += std::max(0.0, double(*n.offset));
    }
    if (n.shell) {
      emit(n, Op::Shell, 0, &*n.shell, 1);
      if (ball.bounded) ball.r += 0.5 * *n.shell;
    }
    if (transformed) {
      emit(n, Op::PopPoint, 0, nullptr, 0);
      stretchBounds(n, ball, twistParam, bendParam);
      transform(n, ball);
    }
    return depth;
  }

 private:
  static Ball combine(Op op, const Ball& a, const Ball& b) {
    switch (op) {
      case Op::Mix:  // between the two: within both's enclosing ball
        if (!a.bounded || !b.bounded) return Ball{};
        return enclosing(a, b);
      case Op::Union:
        return enclosing(a, b);
      case Op::Intersection:
        if (!a.bounded) return b;
        if (!b.bounded) return a;
        return b.r < a.r ? b : a;
      default:  // subtraction
        return a;
    }
  }

  // The node's modifiers, innermost (repeat) first: the object is the child repeated, mirrored,
  // scaled, rotated and translated.
  static void transform(const SceneNode& n, Ball& b) {
    if (!b.bounded) return;
    // A flat shape's prism stays one under a move, a uniform scale and a turn about z only.
    if (b.flat &&
        (n.rotate || n.mirror || n.repeat || n.twist || n.bend || n.elongate || n.scaleAxes)) {
      b = Ball{};
      return;
    }
    // The shaping operators, innermost first.
    if (n.elongate)
      b.r += std::sqrt(double((*n.elongate)[0]) * (*n.elongate)[0] +
                       double((*n.elongate)[1]) * (*n.elongate)[1] +
                       double((*n.elongate)[2]) * (*n.elongate)[2]);
    if (n.bend) {  // turned about the y axis through the origin
      b.r += std::sqrt(b.c[0] * b.c[0] + b.c[2] * b.c[2]);
      b.c[0] = b.c[2] = 0.0;
    }
    if (n.twist || n.circularArray) {  // turned about the z axis
      b.r += std::sqrt(b.c[0] * b.c[0] + b.c[1] * b.c[1]);
      b.c[0] = b.c[1] = 0.0;
    }
    if (n.repeat) {
      const auto& rep = *n.repeat;
      double grow2 = 0.0;
      for (int i = 0; i < 3; ++i) {
        if (rep[i] <= 0.0f) continue;
        if (rep[3 + i] < 0.0f) {
          b = Ball{};
          return;
        }
        const double e = double(rep[i]) * rep[3 + i];
        grow2 += e * e;
      }
      b.r += std::sqrt(grow2);
    }
    if (n.mirror) {
      double grow2 = 0.0;
      for (int i = 0; i < 3; ++i)
        if ((*n.mirror)[i] != 0.0f) {
          grow2 += b.c[i] * b.c[i];
          b.c[i] = 0.0;
        }
      b.r += std::sqrt(grow2);
    }
    if (n.scale) {
      for (double& v : b.c) v *= *n.scale;
      b.r *= *n.scale;
    }
    if (n.scaleAxes) {
      const auto& s = *n.scaleAxes;
      for (int i = 0; i < 3; ++i) b.c[i] *= s[i];
      b.r *= std::max({s[0], s[1], s[2]});
    }
    if (n.rotate) {
      const auto& m = *n.rotate;
      const double x = b.c[0], y = b.c[1], z = b.c[2];
      for (int i = 0; i < 3; ++i) b.c[i] = m[3 * i] * x + m[3 * i + 1] * y + m[3 * i + 2] * z;
    }
    if (n.translate) {
      b.c[0] += n.translate->x;
      b.c[1] += n.translate->y;
      b.c[2] += n.translate->z;
    }
  }

  // A twist or bend turns points at distance r from its axis by k r per unit: the distance
  // below it is divided by 1 + k r at the object's farthest (its bound), a bound on the stretch.
  void stretchBounds(const SceneNode& n, const Ball& inner, int twistParam, int bendParam) {
    if (twistParam < 0 && bendParam < 0) return;
    if (!inner.bounded)
      fail(n, std::string(n.twist ? "twist" : "bend") +
                  ": the object twisted or bent must be bounded (no plane or endless repetition)");
    Ball b = inner;
    if (n.elongate)
      b.r += std::sqrt(double((*n.elongate)[0]) * (*n.elongate)[0] +
                       double((*n.elongate)[1]) * (*n.elongate)[1] +
                       double((*n.elongate)[2]) * (*n.elongate)[2]);
    const double reach = std::sqrt(b.c[0] * b.c[0] + b.c[1] * b.c[1] + b.c[2] * b.c[2]) + b.r;
    if (bendParam >= 0) {
      prog_.params[bendParam + 1] =
          static_cast<float>(1.0 / (1.0 + std::abs(prog_.params[bendParam]) * reach));
    }
    if (twistParam >= 0) {
      prog_.params[twistParam + 1] =
          static_cast<float>(1.0 / (1.0 + std::abs(prog_.params[twistParam]) * reach));
    }
  }

  static Op combinationOp(const SceneNode& n) {
    if (n.op == Op::Mix) return Op::Mix;
    const bool smooth = n.blend > 0.0f;
    switch (n.op) {
      case Op::Union:
        return smooth ? Op::SmoothUnion : Op::Union;
      case Op::Intersection:
        return smooth ? Op::SmoothIntersection : Op::Intersection;
      default:
        return smooth ? Op::SmoothSubtraction : Op::Subtraction;
    }
  }

  void emit(const SceneNode& n, Op op, int material, const float* params, int count) {
    if (prog_.numInstrs >= Program::kMaxInstrs)
      fail(n, "the scene has too many nodes (at most " + std::to_string(Program::kMaxInstrs) +
                  " instructions)");
    if (prog_.numParams + count > Program::kMaxParams) fail(n, "the scene has too many parameters");
    Instr& in = prog_.code[prog_.numInstrs++];
    in.op = op;
    in.material = static_cast<uint16_t>(material);
    in.param = static_cast<uint32_t>(prog_.numParams);
    if (count > 0) std::memcpy(prog_.params + prog_.numParams, params, sizeof(float) * count);
    prog_.numParams += count;
  }

  [[noreturn]] void fail(const SceneNode& n, const std::string& what) const {
    throw SceneError(scene_.file, n.line, n.column, what);
  }

  const Scene& scene_;
  Program& prog_;
};

}  // namespace

std::unique_ptr<CompiledScene> compileScene(const Scene& scene) {
  auto frame = std::make_unique<CompiledScene>();
  std::memset(static_cast<void*>(frame.get()), 0, sizeof(CompiledScene));
  Program& prog = frame->program;
  if (scene.materials.size() > static_cast<size_t>(Program::kMaxMaterials))
    throw SceneError(scene.file, 1, 1,
                     "too many materials (at most " + std::to_string(Program::kMaxMaterials) + ")");
  prog.numMaterials = static_cast<int>(scene.materials.size());
  prog.features = scene.settings.features;
  prog.boundRadius = -1.0f;
  for (size_t i = 0; i < scene.materials.size(); ++i) prog.materials[i] = scene.materials[i];
  if (scene.paletteStops.size() > static_cast<size_t>(Program::kMaxPaletteStops))
    throw SceneError(scene.file, 1, 1,
                     "too many palette colours (at most " +
                         std::to_string(Program::kMaxPaletteStops) + " in a scene)");
  prog.numPaletteStops = static_cast<int32_t>(scene.paletteStops.size());
  std::copy(scene.paletteStops.begin(), scene.paletteStops.end(), prog.palette);
  Ball bound;
  Compiler(scene, prog).node(scene.root, 0, 0, bound);
  if (bound.bounded && !bound.flat) {
    // A little slack for float rounding of the points the estimate sees.
    const double slack =
        1e-5 * (bound.r + std::abs(bound.c[0]) + std::abs(bound.c[1]) + std::abs(bound.c[2])) +
        1e-6;
    for (int i = 0; i < 3; ++i) prog.boundCenter[i] = static_cast<float>(bound.c[i]);
    prog.boundRadius = static_cast<float>(bound.r + slack);
  }

  const CameraSpec& c = scene.camera;
  Camera& cam = frame->camera;
  cam.position = c.position;
  cam.forward = normalize(c.forward);
  cam.right = normalize(cross(cam.forward, c.up));
  cam.up = cross(cam.right, cam.forward);
  if (c.flipVertical) cam.up = -cam.up;  // the picture mirrored top to bottom
  cam.tanHalfFov = std::tan(c.fovDegrees * 0.5f * 3.14159265f / 180.0f);
  cam.aperture = c.aperture;
  cam.focusDistance = c.focusDistance;
  frame->motionBlur = 0;
  frame->shutterClose = cam;
  frame->reflective = 0;
  for (const Material& m : scene.materials)
    if (m.model == ShadingModel::Pbr || m.reflection > 0.0f) frame->reflective = 1;

  frame->settings = scene.settings;
  frame->env = scene.env;
  frame->env.mapAsset = 0;
  frame->env.mapTexels = nullptr;
  if (scene.environmentMap) {
    // By content id, bound to this process's copy (renderers elsewhere bind their own).
    const assets::EnvironmentMap& map = *scene.environmentMap;
    frame->env.mapAsset = map.texels->id;
    frame->env.mapTexels = map.rgb();
    frame->env.mapWidth = map.width;
    frame->env.mapHeight = map.height;
    std::memcpy(frame->env.mapIrradiance, map.irradiance, sizeof map.irradiance);
  }
  if (scene.settings.integrator == Integrator::Path) {
    // Paths find the light that the ambient term and its occlusion stand for in the direct mode.
    frame->reflective = 1;
    frame->env.ambient = Vec3f(0.0f);
    frame->env.aoStrength = 0.0f;
  }
  if (scene.lights.size() > static_cast<size_t>(CompiledScene::kMaxLights))
    throw SceneError(scene.file, 1, 1,
                     "too many lights (at most " + std::to_string(CompiledScene::kMaxLights) + ")");
  frame->numLights = static_cast<int>(scene.lights.size());
  for (size_t i = 0; i < scene.lights.size(); ++i) {
    Light& l = frame->lights[i];
    l = scene.lights[i];
    l.angularRadius =
        l.shadows == ShadowMode::Soft ? std::atan(1.0f / l.softness) : kSunAngularRadius;
  }
  frame->env.fogSunDirection = Vec3f(0.0f, 0.0f, 1.0f);
  frame->env.fogSunColor = Vec3f(0.0f);
  for (const Light& l : scene.lights)
    if (l.type == LightType::Directional) {
      frame->env.fogSunDirection = l.vector;
      frame->env.fogSunColor = l.radiance * scene.fogSun;
      break;
    }
  return frame;
}

}  // namespace rm
