// What `raymarch render` was asked (RenderArgs) and the helpers its still path
// (render_still.cpp), its sequence path (render_sequence.cpp) and the cluster ranks
// (render_command.cpp) share. Internal to src/cli.
#pragma once

#include <cstdint>
#include <iterator>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "backends/backends.h"
#include "cli/progress.h"
#include "cluster/cluster_render.h"
#include "io/image_output.h"
#include "scene/overrides.h"
#include "scene/scene.h"
#include "schedule/decomposition.h"

namespace CLI {
class App;
}

namespace rm::cli {

// --disable simd predates --backend: it picks the scalar CPU renderer.
inline constexpr const char* kDisableSimd = "simd";

// The shorthand options and the scene keys they set.
struct Shorthand {
  const char* option;
  const char* key;
  const char* help;
  const char* type;  // what --help shows as its value
};
inline constexpr Shorthand kShorthands[] = {
    {"--spp", "render.spp", "Samples per pixel, for anti-aliasing and depth of field", "N"},
    {"--max-steps", "render.max_steps", "Maximum marching steps per ray", "N"},
    {"--seed", "render.seed", "Random seed (a decimal integer)", "N"},
    {"--exposure", "render.exposure", "Exposure multiplier (greater than 0, at most 1e6)", "FLOAT"},
};

struct RenderArgs {
  std::string scene;
  std::string output = "render.png";
  std::vector<std::string> set;
  std::string width, height;
  bool strict = false;  // Mandelbulber files: import notes are errors
  std::string shorthand[std::size(kShorthands)];
  double scale = 0.0;
  bool preview = false, alpha = false, quiet = false, stats = false, allowNonFinite = false;
  bool reference = false;  // --reference: every approximating optimisation off
  bool passes = false;
  bool half = false;              // EXR colour channels as 16-bit floats
  std::string depthSky = "1e10";  // EXR: the Z of the sky, a depth or "inf"
  std::string statsJson, showSplits, tileTimes, timeline;
  int threads = 0, bitDepth = 8;
  std::vector<std::string> disable;
  std::string backend = "auto";  // the GPU where one is present, else the CPU (docs say so)
  std::string decompose = "auto";
  int split = 4, tile = 16, grid = 8;
  std::string gpuSchedule = "streams";
  int gpuStreams = 8, device = 0;
  std::string progress = "auto";
  std::string maxMemory;
  std::string frames, chunk, video, contactSheet;
  std::string distribute = "auto";
  bool overwrite = false, resume = false, noCheckpoint = false;
  int contactEvery = 0;
  CLI::App* app = nullptr;
  // Whether the command line gave this option (not its default).
  bool given(const char* option) const;
  // The scene file's text, read once (standard input can be read only once, and a sequence reads
  // the scene for every frame).
  mutable std::optional<std::string> sceneText;
};

// The renderer, its options and the decomposition the command line asks for.
struct RendererChoice {
  Backend backend = Backend::Cpu;
  RendererOptions options;
  bool onGpu = false;
  schedule::DecomposeOptions decompose;
};

// --set KEY=VALUE as a scene edit; throws UsageError.
SceneEdit parseSet(const std::string& arg);

// The exit status of a render stopped by a signal: 128 + the signal.
int interruptedStatus();

// The scene with the command line's changes (and a frame's, before them).
Scene readScene(const RenderArgs& a, const std::vector<SceneEdit>& frameEdits = {});

// The backend --backend names, or the scalar one for --disable simd; the other --disable names
// go into the overrides.
Backend backendAndDisabled(const RenderArgs& a, SceneOverrides& o);

// The backend's own defaults (backends.h), then what the options say.
RendererChoice chooseRenderer(const RenderArgs& a, Backend backend);

// Under mpirun (rank 0): the local renderer wrapped to render every job across the ranks.
// cluster: set to the cluster renderer when there is one.
std::unique_ptr<Renderer> clusterOr(std::unique_ptr<Renderer> local, const std::string& output,
                                    cluster::ClusterRenderer** cluster = nullptr);

// A note when the scene has passes but `image` is not an EXR file.
void checkPasses(const RenderArgs& a, const RenderSettings& s, const std::string& image);

// Whether `films` films of the image and writing it fit the memory there is (or --max-memory);
// says why not.
bool enoughMemory(const RenderArgs& a, const RenderSettings& s, int films);

ProgressMode progressMode(const RenderArgs& a);

// The image file's options: metadata, bit depth, alpha, cancelled by a signal.
io::ImageOptions imageOptions(const RenderArgs& a, const CompiledScene& scene,
                              const RenderStats& stats, int frame);

// The exit status for a render with `nonFinite` non-finite samples (warned about).
int nonFiniteStatus(const RenderArgs& a, uint64_t nonFinite);

// Frame-parallel sequences: how a rank renders and writes a whole frame.
cluster::FrameHandler frameHandler(const RenderArgs& a, Renderer& local,
                                   const schedule::DecomposeOptions& decompose);

}  // namespace rm::cli
