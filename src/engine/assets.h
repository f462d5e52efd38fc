// The assets a job's scene refers to (assets/texture_store.h): resolved by content id from this
// process's store, and bound into a copy of the scene where a renderer keeps its own copy of the
// texels (a GPU's device memory, a cluster worker's received copy). The compiler binds the host's
// copy, so a scene compiled in this process renders on the CPU as it is.
#pragma once

#include <memory>
#include <vector>

#include "assets/texture_store.h"
#include "render/compiled_scene.h"

namespace rm {

struct SceneAssets {
  std::shared_ptr<const assets::Texels> environment;  // null: no environment map
};

// The scene's assets from the store. Throws std::invalid_argument naming the asset when one is not
// kept in this process (a scene from another process whose assets did not come with it).
SceneAssets sceneAssets(const CompiledScene& scene);

// The ids of the assets the scene refers to (none: empty).
std::vector<uint64_t> assetIds(const CompiledScene& scene);

// Makes `scene` read its environment map from `texels` (host or device memory; ignored without a
// map).
void bindAssets(CompiledScene& scene, const float* environmentTexels);

// The scene bound to this process's copies of its assets: `scene` itself when it already is,
// else a bound copy. Throws like sceneAssets.
std::shared_ptr<const CompiledScene> boundHere(std::shared_ptr<const CompiledScene> scene);

}  // namespace rm
