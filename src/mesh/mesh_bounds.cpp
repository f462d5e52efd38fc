#include "mesh/mesh_bounds.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace rm::mesh {

BoundsFrom defaultBounds(const Scene& scene, Bounds& out) {
  if (sceneBounds(*compileScene(scene), out)) return BoundsFrom::Scene;
  // Each object of the top union alone (under the union's own transforms).
  bool any = false;
  const bool union_ = scene.root.kind == SceneNode::Kind::Combination && scene.root.op == Op::Union;
  for (const SceneNode& child : union_ ? scene.root.children : std::vector<SceneNode>{}) {
    Scene one = scene;
    one.root.children = {child};
    Bounds b;
    if (!sceneBounds(*compileScene(one), b)) continue;
    for (int i = 0; i < 3; ++i) {
      out.lo[i] = any ? std::min(out.lo[i], b.lo[i]) : b.lo[i];
      out.hi[i] = any ? std::max(out.hi[i], b.hi[i]) : b.hi[i];
    }
    any = true;
  }
  if (any) return BoundsFrom::Objects;
  // The view: a cube about the camera's target, as far across as the camera is from it.
  const CameraSpec& c = scene.camera;
  const Vec3f t = c.fromDirection ? c.position + c.forward * 2.0f : c.target;
  const Vec3f d = c.position - t;
  const double r = std::max(1e-3, double(std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z)));
  const double tc[3] = {t.x, t.y, t.z};
  for (int i = 0; i < 3; ++i) out.lo[i] = tc[i] - r, out.hi[i] = tc[i] + r;
  return BoundsFrom::View;
}

float defaultLevel(const CompiledScene& scene, double voxel) {
  return hasFractal(scene.program) ? static_cast<float>(0.5 * voxel) : 0.0f;
}

double voxelFor(const Bounds& b, int cells) {
  double longest = 0;
  for (int i = 0; i < 3; ++i) longest = std::max(longest, b.hi[i] - b.lo[i]);
  return longest / std::max(cells, 1);
}

}  // namespace rm::mesh
