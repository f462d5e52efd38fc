// What a mesh of a scene covers when no bounds are given, and at which level: the box around the
// scene's bounding sphere; for a scene with something endless in it (a floor plane, a repetition
// without limit), the box around its bounded objects, so that the endless ones are cut to the
// same box; with nothing bounded at all (an endless fractal), the box the camera looks at.
#pragma once

#include "mesh/mesher.h"
#include "scene/scene.h"

namespace rm::mesh {

enum class BoundsFrom { Scene, Objects, View };

// The bounds (see above) and where they came from.
BoundsFrom defaultBounds(const Scene& scene, Bounds& out);

// The level meshed when none is given: 0 for shapes with signed distances; for a scene with a
// fractal, half a voxel, because escape-time estimates are distances to the set that many do not
// sign inside it (the Mandelbox's, the quaternion Julia's), so the zero level may not exist;
// half a voxel is the surface a renderer's hit threshold of that size would show.
float defaultLevel(const CompiledScene& scene, double voxel);

// The voxel for `cells` cells along the bounds' longest side.
double voxelFor(const Bounds& b, int cells);

}  // namespace rm::mesh
