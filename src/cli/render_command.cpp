// `raymarch render`: the dispatch between a still (render_still.cpp), a sequence
// (render_sequence.cpp) and a rank serving the cluster, and the helpers those share
// (render_args.h); `raymarch validate`. The options are in render_options.cpp.
#include "cli/render_command.h"

#include "cli/import_command.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "anim/frames.h"
#include "backends/backends.h"
#include "cli/exit_codes.h"
#include "cli/render_args.h"
#include "cli/resources.h"
#include "cli/signals.h"
#include "cli/stats_output.h"
#include "cluster/cluster_render.h"
#include "cluster/mpi_session.h"
#include "engine/job.h"
#include "engine/sequence.h"
#include "io/image_io.h"
#include "io/image_output.h"
#include "io/render_report.h"
#include "scene/overrides.h"
#include "scene/presets.h"
#include "scene/scene.h"

namespace rm::cli {

SceneEdit parseSet(const std::string& arg) {
  const size_t eq = arg.find('=');
  if (eq == std::string::npos || eq == 0)
    throw UsageError("--set '" + arg + "': expected KEY=VALUE, e.g. --set camera.fov=30");
  // Messages name the edit by its key and the start of its value (a value may be long, or hold
  // line breaks).
  std::string shown;
  for (char c : arg.substr(eq + 1, 61)) shown += c == '\n' ? std::string("\\n") : std::string(1, c);
  if (arg.size() - eq - 1 > 60) shown = shown.substr(0, 57) + "...";
  return {arg.substr(0, eq), arg.substr(eq + 1), "--set " + arg.substr(0, eq + 1) + shown};
}

int interruptedStatus() { return 128 + interruptSignal(); }

// The scene with the command line's changes (and a frame's, before them), through the engine's
// presets (scene/presets.h): --set and its shorthands, --width/--height, --scale, --preview,
// --alpha. The file (or standard input) is read once: every frame of a sequence parses the same
// text, even if the file changes while the sequence renders.
Scene readScene(const RenderArgs& a, const std::vector<SceneEdit>& frameEdits) {
  ScenePresets p;
  for (const std::string& s : a.set) p.user.push_back(parseSet(s));
  for (size_t i = 0; i < std::size(kShorthands); ++i)
    if (!a.shorthand[i].empty())
      p.user.push_back({kShorthands[i].key, a.shorthand[i],
                        std::string(kShorthands[i].option) + " " + a.shorthand[i]});
  if (a.passes) p.user.push_back({"render.passes", "true", "--passes"});
  if (!a.width.empty()) p.width = a.width;
  if (!a.height.empty()) p.height = a.height;
  p.scale = a.scale;
  p.preview = a.preview;
  p.alpha = a.alpha;
  if (!a.scene.empty() && !a.sceneText) {
    std::ostringstream ss;
    if (a.scene == "-") {
      ss << std::cin.rdbuf();
    } else {
      std::ifstream in(a.scene, std::ios::binary);
      if (!in) throw SceneError(a.scene, 0, 0, "cannot open the scene file");
      ss << in.rdbuf();
    }
    a.sceneText = ss.str();
  }
  SceneSource source;
  source.builtin = a.scene.empty();
  if (!source.builtin)
    source.text = *a.sceneText, source.file = a.scene == "-" ? "<stdin>" : a.scene;
  Scene scene = rm::readScene(source, p, frameEdits);
  reportImportNotes(scene, a.strict);
  return scene;
}

RenderCommand::RenderCommand() : args_(std::make_unique<RenderArgs>()) {}
RenderCommand::~RenderCommand() = default;

// Under mpirun (rank 0): the local renderer wrapped to render every job across the ranks. The
// ranks send the film's auxiliary fields only for outputs that write them (EXR).
// cluster: set to the cluster renderer when there is one.
std::unique_ptr<Renderer> clusterOr(std::unique_ptr<Renderer> local, const std::string& output,
                                    cluster::ClusterRenderer** cluster) {
  cluster::MpiSession* mpi = cluster::currentMpiSession();
  if (!mpi || mpi->size() < 2) return local;
  cluster::ClusterOptions o;
  o.auxiliary = io::imageFormatOf(output).value_or(io::ImageFormat::Png) == io::ImageFormat::Exr;
  auto r = std::make_unique<cluster::ClusterRenderer>(mpi->transport(), std::move(local), o);
  if (cluster) *cluster = r.get();
  return r;
}

// The backend --backend names, or the scalar one for --disable simd; the other --disable names
// go into the overrides.
Backend backendAndDisabled(const RenderArgs& a, SceneOverrides& o) {
  Backend backend = *parseBackend(a.backend);
  if (a.reference) o.disabledFeatures |= kFeatureAll;
  for (const std::string& name : a.disable) {
    if (name == kDisableSimd) backend = Backend::CpuScalar;
    for (const auto& f : kFeatureNames)
      if (name == f.name) o.disabledFeatures |= f.bit;
  }
  return backend;
}

int RenderCommand::run() {
  installEarlySignalHandlers();
  cluster::MpiSession* mpi = cluster::currentMpiSession();
  const bool onCluster = mpi && mpi->size() > 1;
  if (onCluster && mpi->rank() != 0) return serveCluster();
  if (!onCluster) return runLocal();
  // Rank 0 of a cluster render: however it ends, the other ranks are told to stop.
  struct StopWorkers {
    cluster::Transport& t;
    ~StopWorkers() {
      try {
        cluster::stopWorkers(t);
      } catch (...) {
      }
    }
  } stop{mpi->transport()};
  return runLocal();
}

// A rank other than 0: the tasks rank 0 sends (each job brings its compiled scene), until rank 0
// says stop. Rank 0 reads the scene and reports every mistake; this rank only renders.
int RenderCommand::serveCluster() {
  const RenderArgs& a = *args_;
  cluster::MpiSession& mpi = *cluster::currentMpiSession();
  SceneOverrides unused;
  const Backend backend = backendAndDisabled(a, unused);
  const RendererChoice choice = chooseRenderer(a, backend);
  const std::unique_ptr<Renderer> renderer = makeRenderer(choice.backend, choice.options);
  installSignalHandlers();
  if (!cluster::serveTasks(mpi.transport(), *renderer, 3600.0, &interruptFlag(),
                           frameHandler(a, *renderer, choice.decompose)))
    throw cluster::ClusterError("rank 0 sent nothing for an hour");
  // Also after a signal: this rank told rank 0, whose status is the job's (mpirun reports the
  // first rank to end with another status than 0).
  return kExitOk;
}

int nonFiniteStatus(const RenderArgs& a, uint64_t nonFinite) {
  if (nonFinite == 0) return kExitOk;
  std::fprintf(stderr, "raymarch: warning: %llu samples were not finite and were drawn black%s\n",
               static_cast<unsigned long long>(nonFinite),
               a.allowNonFinite ? "" : " (exit status 4; --allow-non-finite accepts them)");
  return a.allowNonFinite ? kExitOk : kExitNonFinite;
}

ProgressMode progressMode(const RenderArgs& a) {
  ProgressMode mode = a.progress == "bar"     ? ProgressMode::Bar
                      : a.progress == "json"  ? ProgressMode::Json
                      : a.progress == "plain" ? ProgressMode::Plain
                      : a.progress == "none"  ? ProgressMode::None
                                              : ProgressMode::Auto;
  if (a.quiet && a.progress == "auto") mode = ProgressMode::None;
  return mode;
}

// The backend's own defaults (backends.h), then what the options say.
RendererChoice chooseRenderer(const RenderArgs& a, Backend backend) {
  RendererChoice c;
  c.backend = resolveBackend(backend);
  c.options = defaultOptions(c.backend);
  c.options.threads = a.threads;
  if (a.given("--gpu-schedule")) c.options.gpu.schedule = *gpu::parseGpuSchedule(a.gpuSchedule);
  c.options.gpu.streams = a.gpuStreams;
  c.options.device = a.device;
  c.onGpu = rendersOnDevice(c.backend);
  schedule::DecomposeOptions& d = c.decompose;
  d = defaultDecomposition(c.backend, c.options);
  if (a.decompose != "auto") d.strategy = *schedule::parseStrategy(a.decompose);
  d.tileSize = a.tile;
  d.splitWays = a.split;
  d.uniformGrid = a.grid;
  return c;
}

// Passes (render.passes) are written to EXR.
void checkPasses(const RenderArgs& a, const RenderSettings& s, const std::string& image) {
  if (!s.passes) return;
  if (!a.quiet && io::imageFormatOf(image).value_or(io::ImageFormat::Png) != io::ImageFormat::Exr)
    std::fprintf(stderr,
                 "raymarch: note: render passes are written as EXR layers; '%s' is not an EXR "
                 "file, so it holds the beauty image only\n",
                 image.c_str());
}

bool enoughMemory(const RenderArgs& a, const RenderSettings& s, int films) {
  const uint64_t pixels = static_cast<uint64_t>(s.width) * static_cast<uint64_t>(s.height);
  const std::string image =
      anim::hasFramePattern(a.output) ? anim::framePath(a.output, 0) : a.output;
  const size_t perPixel = sizeof(FilmPixel) + (s.passes ? sizeof(PassPixel) : 0);
  const uint64_t film = pixels * perPixel * static_cast<uint64_t>(films);
  const uint64_t write =
      io::imageWriteBytes(s.width, s.height,
                          io::imageFormatOf(image).value_or(io::ImageFormat::Png), s.passes != 0) +
      (a.showSplits.empty() ? 0 : pixels * 3 * sizeof(float));
  const uint64_t program = uint64_t(64) << 20;  // the program, its threads and the scene
  const uint64_t need = film + write + program;
  std::optional<uint64_t> limit = availableMemory();
  if (!a.maxMemory.empty()) {
    limit = parseSize(a.maxMemory);
    if (!limit)
      throw UsageError("--max-memory " + a.maxMemory + ": expected a size such as 8G or 512M");
  }
  if (limit && need > *limit) {
    // Each part of the figure, so that the parts add up to it; a smaller image helps only when
    // the limit leaves room for the program.
    std::fprintf(stderr,
                 "raymarch: a %d x %d image needs about %s of memory (%s for the film%s at %zu "
                 "bytes a pixel, %s to write the image, about %s for the program), but %s %s; %s\n",
                 s.width, s.height, formatBytes(need).c_str(), formatBytes(film).c_str(),
                 films > 1 ? "s" : "", perPixel, formatBytes(write).c_str(),
                 formatBytes(program).c_str(), formatBytes(*limit).c_str(),
                 a.maxMemory.empty() ? "are available" : "is the --max-memory limit",
                 *limit > program      ? "render it smaller (--scale, --width)"
                 : a.maxMemory.empty() ? "free some memory"
                                       : "give --max-memory more than the program needs");
    return false;
  }
  return true;
}

io::ImageOptions imageOptions(const RenderArgs& a, const CompiledScene& scene,
                              const RenderStats& stats, int frame) {
  io::ImageOptions image = io::renderImageOptions(
      scene, stats, a.scene.empty() ? "<built-in default scene>" : a.scene, frame);
  image.bitDepth = a.bitDepth;
  image.alpha = a.alpha;
  image.halfColour = a.half;
  image.skyDepth = a.depthSky == "inf" ? INFINITY : std::strtof(a.depthSky.c_str(), nullptr);
  image.cancel = &interruptFlag();
  return image;
}

// Frame-parallel sequences: a rank renders a whole frame with its local renderer and writes the
// frame's file itself (the ranks share a file system, as on any cluster); the report is the
// frame's JSON statistics line.
cluster::FrameHandler frameHandler(const RenderArgs& a, Renderer& local,
                                   const schedule::DecomposeOptions& decompose) {
  return [&a, &local, decompose](const cluster::FrameMessage& f) {
    RenderJob job = wholeImageJob(f.scene, decompose);
    job.frame = f.frame;
    job.time = f.time;
    FilmRegion film = filmFor(job);
    RenderControl control;
    control.cancel = &interruptFlag();
    FrameStats fs;
    fs.frame = f.frame;
    fs.time = f.time;
    fs.render = local.render(job, film, control);
    cluster::FrameReport r;
    r.frame = f.frame;
    if (fs.render.cancelled) return r;  // not sent (the rank is being stopped)
    io::writeImage(anim::hasFramePattern(a.output) ? anim::framePath(a.output, f.frame) : a.output,
                   film, imageOptions(a, *f.scene, fs.render, f.frame));
    r.nonFinite = fs.render.counters.nonFinite;
    r.text = frameStatsJsonLine(fs, *f.scene);
    return r;
  };
}

int ValidateCommand::run() {
  std::vector<SceneEdit> edits;
  for (const std::string& s : set_) edits.push_back(parseSet(s));
  int bad = 0;
  for (const std::string& f : files_) {
    try {
      const Scene scene = loadScene(f, edits);
      compileScene(scene);
      if (strict_) reportImportNotes(scene, true);
      for (const std::string& n : scene.importNotes) std::fprintf(stderr, "note: %s\n", n.c_str());
      std::printf("%s: ok\n", f.c_str());
    } catch (const SceneError& e) {
      std::fprintf(stderr, "%s\n", e.what());
      ++bad;
    }
    std::fflush(stdout);
    std::fflush(stderr);
  }
  return bad ? kExitSceneError : kExitOk;
}

}  // namespace rm::cli
