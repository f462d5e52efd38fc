#include "engine/assets.h"

#include <cstdio>
#include <stdexcept>
#include <string>

namespace rm {

SceneAssets sceneAssets(const CompiledScene& scene) {
  SceneAssets a;
  if (scene.env.mapAsset != 0) {
    a.environment = assets::findTexels(scene.env.mapAsset);
    if (!a.environment) {
      char id[32];
      std::snprintf(id, sizeof id, "%016llx", static_cast<unsigned long long>(scene.env.mapAsset));
      throw std::invalid_argument(std::string("the scene's environment map (asset ") + id +
                                  ") is not loaded in this process");
    }
  }
  return a;
}

std::vector<uint64_t> assetIds(const CompiledScene& scene) {
  std::vector<uint64_t> ids;
  if (scene.env.mapAsset != 0) ids.push_back(scene.env.mapAsset);
  return ids;
}

void bindAssets(CompiledScene& scene, const float* environmentTexels) {
  scene.env.mapTexels = scene.env.mapAsset != 0 ? environmentTexels : nullptr;
}

std::shared_ptr<const CompiledScene> boundHere(std::shared_ptr<const CompiledScene> scene) {
  const SceneAssets a = sceneAssets(*scene);
  const float* texels = a.environment ? a.environment->values.data() : nullptr;
  if (scene->env.mapTexels == texels) return scene;
  auto bound = std::make_shared<CompiledScene>(*scene);
  bindAssets(*bound, texels);
  return bound;
}

}  // namespace rm
