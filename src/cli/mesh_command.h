// `raymarch mesh SCENE -o OUT.{stl,ply,obj,glb,3mf}`: the scene's surface as a triangle mesh
// (src/mesh), with a progress bar, Ctrl-C and --max-memory as for renders.
#pragma once

#include <memory>
#include <string>

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace rm::cli {

struct RenderArgs;

class MeshCommand {
 public:
  MeshCommand();
  ~MeshCommand();
  CLI::App* add(CLI::App& app);
  int run();

 private:
  std::unique_ptr<RenderArgs> scene_;  // the scene, --set and --strict, read as render reads them
  std::string output_, bounds_, voxel_, maxMemory_, progress_ = "auto";
  int resolution_ = 256, threads_ = 0;
  float level_ = 0.0f, sharp_ = 0.0f;
  bool colors_ = false, noNormals_ = false, dense_ = false, quiet_ = false;
  CLI::Option* levelOption_ = nullptr;
};

}  // namespace rm::cli
