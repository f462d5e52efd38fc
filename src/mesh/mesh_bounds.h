// The region a mesh of a scene covers when none is given: the box around the scene's bounding
// sphere; for a scene with something endless in it (a floor plane, a repetition without limit),
// the box around its bounded objects, so that the endless ones are cut to the same box.
#pragma once

#include "mesh/mesher.h"
#include "scene/scene.h"

namespace rm::mesh {

// False when nothing in the scene is bounded.
bool defaultBounds(const Scene& scene, Bounds& out);

// The voxel for `cells` cells along the bounds' longest side.
double voxelFor(const Bounds& b, int cells);

}  // namespace rm::mesh
