#include "mesh/mesh_bounds.h"

#include <algorithm>

namespace rm::mesh {

bool defaultBounds(const Scene& scene, Bounds& out) {
  if (sceneBounds(*compileScene(scene), out)) return true;
  if (scene.root.kind != SceneNode::Kind::Combination || scene.root.op != Op::Union) return false;
  // Each object of the top union alone (under the union's own transforms).
  bool any = false;
  for (const SceneNode& child : scene.root.children) {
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
  return any;
}

double voxelFor(const Bounds& b, int cells) {
  double longest = 0;
  for (int i = 0; i < 3; ++i) longest = std::max(longest, b.hi[i] - b.lo[i]);
  return longest / std::max(cells, 1);
}

}  // namespace rm::mesh
