#include "cli/render_command.h"

#include <unistd.h>
#include <CLI/CLI.hpp>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "anim/frames.h"
#include "animator/animator.h"
#include "backends/backends.h"
#include "cli/contact_sheet.h"
#include "cli/exit_codes.h"
#include "cli/frame_selection.h"
#include "cli/outputs.h"
#include "cli/progress.h"
#include "cli/resources.h"
#include "cli/schedule_output.h"
#include "cli/signals.h"
#include "cli/stats_output.h"
#include "cluster/checkpoint.h"
#include "cluster/cluster_render.h"
#include "cluster/mpi_session.h"
#include "engine/job.h"
#include "engine/sequence.h"
#include "engine/still.h"
#include "engine/tasks.h"
#include "io/image_io.h"
#include "io/image_output.h"
#include "io/render_report.h"
#include "io/video.h"
#include "scene/overrides.h"
#include "scene/presets.h"
#include "scene/scene.h"

namespace rm::cli {
namespace {

// --disable simd predates --backend: it picks the scalar CPU renderer.
constexpr const char* kDisableSimd = "simd";

// The shorthand options and the scene keys they set.
struct Shorthand {
  const char* option;
  const char* key;
  const char* help;
};
constexpr Shorthand kShorthands[] = {
    {"--spp", "render.spp", "Samples per pixel, for anti-aliasing and depth of field"},
    {"--max-steps", "render.max_steps", "Maximum marching steps per ray"},
    {"--seed", "render.seed", "Random seed (a decimal integer)"},
    {"--exposure", "render.exposure", "Exposure multiplier (greater than 0, at most 1e6)"},
};

SceneEdit parseSet(const std::string& arg) {
  const size_t eq = arg.find('=');
  if (eq == std::string::npos || eq == 0)
    throw UsageError("--set '" + arg + "': expected KEY=VALUE, e.g. --set camera.fov=30");
  return {arg.substr(0, eq), arg.substr(eq + 1), "--set " + arg};
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

int interruptedStatus() { return 128 + interruptSignal(); }

}  // namespace

struct RenderArgs {
  std::string scene;
  std::string output = "render.png";
  std::vector<std::string> set;
  std::string width, height;
  std::string shorthand[std::size(kShorthands)];
  double scale = 0.0;
  bool preview = false, alpha = false, quiet = false, stats = false, allowNonFinite = false;
  bool passes = false;
  std::string statsJson, showSplits, tileTimes, timeline;
  int threads = 0, bitDepth = 8;
  std::vector<std::string> disable;
  std::string backend = "cpu";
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
  // The scene file's text, read once (standard input can be read only once, and a sequence reads
  // the scene for every frame).
  mutable std::optional<std::string> sceneText;
};

// The scene with the command line's changes (and a frame's, before them), through the engine's
// presets (scene/presets.h): --set and its shorthands, --width/--height, --scale, --preview,
// --alpha. The file (or standard input) is read once: every frame of a sequence parses the same
// text, even if the file changes while the sequence renders.
Scene readScene(const RenderArgs& a, const std::vector<SceneEdit>& frameEdits = {}) {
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
  return rm::readScene(source, p, frameEdits);
}

RenderCommand::RenderCommand() : args_(std::make_unique<RenderArgs>()) {}
RenderCommand::~RenderCommand() = default;

CLI::App* RenderCommand::add(CLI::App& parent) {
  RenderArgs& a = *args_;
  CLI::App* cmd = parent.add_subcommand(
      "render",
      "Render a scene file (or the built-in default) to a PNG or OpenEXR image, or its animation "
      "(--frames) to numbered images and a video");
  a.app = cmd;
  cmd->add_option("scene", a.scene,
                  "Scene file (YAML); '-' reads standard input; omitted: the built-in Mandelbulb");
  cmd->add_option("-o,--output", a.output,
                  "Output image: NAME.png, NAME.exr (float, with depth, normal, steps and "
                  "iteration channels and metadata) or '-' (PNG to standard output)")
      ->capture_default_str();
  cmd->add_option("--frames", a.frames,
                  "Render the scene's animation: frames 0-99, 0-99:5 (every 5th), 1,5,10-20 or "
                  "all; -o then takes a pattern such as frames/bulb_%04d.png. Frames whose file "
                  "exists are skipped, so an interrupted sequence resumes (see --overwrite). "
                  "chunk:K: one chunk of K frames, for a Slurm job array (see --chunk)")
      ->type_name("SPEC");
  cmd->add_option("--chunk", a.chunk,
                  "With --frames chunk:K: render chunk I, frames I*K to I*K+K-1 (default: I is "
                  "the Slurm array task's SLURM_ARRAY_TASK_ID)")
      ->type_name("I");
  cmd->add_flag("--resume", a.resume,
                "Under mpirun: finish an interrupted still from its checkpoint (OUTPUT.ckpt, "
                "written as tasks finish), rendering only the tasks it lacks");
  cmd->add_option(
         "--distribute", a.distribute,
         "Under mpirun, a sequence's frames: frames (each rank renders and writes whole "
         "frames, dealt as ranks become free), tiles (every frame across all the "
         "ranks), or auto: frames, the last few (fewer than the ranks) each across all the "
         "ranks")
      ->check(CLI::IsMember({"auto", "frames", "tiles"}))
      ->capture_default_str();
  cmd->add_flag("--no-checkpoint", a.noCheckpoint,
                "Under mpirun: keep no checkpoint of a still (a little faster; a killed job "
                "starts over)");
  cmd->add_flag("--overwrite", a.overwrite,
                "With --frames: render every frame again, also those whose file exists");
  cmd->add_option("--video", a.video,
                  "With --frames: also encode the frames (PNG) into a video, FILE.mp4, .webm or "
                  ".gif, at the animation's fps (needs ffmpeg)")
      ->type_name("FILE");
  cmd->add_option("--contact-sheet", a.contactSheet,
                  "With --frames: also write a PNG of thumbnails of every Nth frame (at most 16; "
                  "--contact-every N). --frames with --preview and -o without a frame number "
                  "writes only the sheet, at preview quality")
      ->type_name("FILE");
  cmd->add_option("--contact-every", a.contactEvery,
                  "Contact sheet: every Nth frame (default: at most 16 thumbnails)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--set", a.set,
                  "Change a scene value, KEY=VALUE, by its path in the scene file: camera.fov=30, "
                  "object.mandelbulb.power=9, lights[0].intensity=2, camera.position=[0,-3,1]. "
                  "Repeatable; read by the same rules as the file")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);  // one KEY=VALUE each: CLI11 would split a value starting '['
  cmd->add_option("--width", a.width,
                  "Image width in pixels (render.width); alone, the height follows the scene's "
                  "aspect ratio");
  cmd->add_option("--height", a.height,
                  "Image height in pixels (render.height); alone, the width follows the aspect");
  cmd->add_option(
         "--scale", a.scale,
         "Multiply the image size by this (after --width/--height), e.g. 0.25 for a preview")
      ->check(CLI::Range(1e-4, 64.0));
  for (size_t i = 0; i < std::size(kShorthands); ++i)
    cmd->add_option(kShorthands[i].option, a.shorthand[i],
                    std::string(kShorthands[i].help) + " (" + kShorthands[i].key + ")");
  cmd->add_flag("--preview", a.preview,
                "Quick look: 1 sample per pixel and a 4 times coarser surface threshold (fewer "
                "marching steps); combine with --scale");
  cmd->add_option("--threads", a.threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  std::vector<std::string> backendNames;
  std::string backendHelp = "Renderer:";
  for (const BackendInfo& b : backends()) {
    backendNames.push_back(b.name);
    backendHelp += std::string(" ") + b.name + " (" + b.description + ")";
  }
  cmd->add_option("--backend", a.backend, backendHelp)
      ->check(CLI::IsMember(backendNames))
      ->capture_default_str();
  cmd->add_option("--bit-depth", a.bitDepth, "PNG bits per channel: 8 or 16")
      ->check(CLI::IsMember({8, 16}))
      ->capture_default_str();
  cmd->add_flag("--passes", a.passes,
                "Also render the passes for compositing (render.passes: diffuse, specular, ...) "
                "as layers of an EXR output");
  cmd->add_flag("--alpha", a.alpha,
                "Transparency: the sky is left out (rendered black); PNG gets an alpha channel "
                "(the fraction of each pixel's samples that hit a surface) and straight colour, "
                "EXR premultiplied colour");
  std::vector<std::string> featureNames;
  for (const auto& f : kFeatureNames) featureNames.push_back(f.name);
  featureNames.push_back(kDisableSimd);
  cmd->add_option("--disable", a.disable,
                  "Switch optimisations off, to measure them: comma-separated, from " +
                      io::featureList(kFeatureAll) +
                      "; simd: render one pixel at a time (the cpu-scalar backend)")
      ->delimiter(',')
      ->check(CLI::IsMember(featureNames));
  cmd->add_option("--decompose", a.decompose,
                  "How the image is split into tasks: uniform (a --grid x --grid grid, as the "
                  "2016 RAYMARCHING proposal's 64 sub-domains), recursive (the proposal's "
                  "cost-estimate splitting, threshold T0/64), dynamic (small tiles from a "
                  "queue), guided (tiles, most expensive estimate first), or auto: dynamic on "
                  "the CPU, uniform for --gpu-schedule streams, dynamic for persistent, guided "
                  "for hybrid")
      ->check(CLI::IsMember({"auto", "uniform", "recursive", "dynamic", "guided"}))
      ->capture_default_str();
  cmd->add_option("--grid", a.grid, "Uniform decomposition: N x N sub-domains")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("--gpu-schedule", a.gpuSchedule,
                  "How the GPU renderer launches its work: streams (the 2016 RAYMARCHING "
                  "proposal's design: one launch per sub-domain on --gpu-streams streams), "
                  "persistent (resident warps taking 8x4-pixel items from a global counter), "
                  "whole (one launch over the image)")
      ->check(CLI::IsMember({"streams", "persistent", "whole"}))
      ->capture_default_str();
  cmd->add_option("--gpu-streams", a.gpuStreams, "Streams of the streams schedule")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--device", a.device, "The CUDA device to render on (see raymarch info)")
      ->check(CLI::Range(0, 63))
      ->capture_default_str();
  cmd->add_option("--split", a.split, "Recursive decomposition: split into 2 or 4")
      ->check(CLI::IsMember({2, 4}))
      ->capture_default_str();
  cmd->add_option("--tile", a.tile, "Tile edge in pixels for the dynamic and guided strategies")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  cmd->add_option("--show-splits", a.showSplits,
                  "Also write the image with the task borders drawn over it (PNG)");
  cmd->add_option("--tile-times", a.tileTimes,
                  "Write each task's rectangle, estimate, time, start, end and worker (CSV)");
  cmd->add_option("--timeline", a.timeline, "Write a timeline of the workers' tasks (PNG)");
  cmd->add_option("--progress", a.progress,
                  "Progress: bar, json (one JSON line per update: fraction, elapsed, eta, "
                  "pixels_per_second, samples), none, or auto (a bar on a terminal), on stderr; "
                  "or plain, 'Progress: N%' lines for render farms, on stdout (on stderr when the "
                  "image or statistics go there)")
      ->check(CLI::IsMember({"auto", "bar", "json", "plain", "none"}))
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", a.quiet, "No progress bar or messages (errors are still printed)");
  cmd->add_flag("--stats", a.stats,
                "Print render time, pixels/s, rays, estimator evaluations and steps per pixel");
  cmd->add_option("--stats-json", a.statsJson,
                  "Write the statistics as JSON to this file ('-': standard output)");
  cmd->add_flag("--allow-non-finite", a.allowNonFinite,
                "Exit with 0 even if some samples were not finite (they are drawn black either "
                "way; without this flag the exit status is 4)");
  cmd->add_option("--max-memory", a.maxMemory,
                  "Refuse renders that need more memory than this (e.g. 8G, 512M; default: what "
                  "the system has available)");
  cmd->footer(std::string("Options that set scene values (--width, --spp, ...) are shorthands of "
                          "--set and follow the scene file's rules (docs/scene-format.md).\n") +
              kExitCodesHelp);
  return cmd;
}

namespace {

// The renderer, its options and the decomposition the command line asks for.
struct RendererChoice {
  Backend backend = Backend::Cpu;
  RendererOptions options;
  bool onGpu = false;
  schedule::DecomposeOptions decompose;
};

}  // namespace

// Under mpirun (rank 0): the local renderer wrapped to render every job across the ranks. The
// ranks send the film's auxiliary fields only for outputs that write them (EXR).
// cluster: set to the cluster renderer when there is one.
static std::unique_ptr<Renderer> clusterOr(std::unique_ptr<Renderer> local,
                                           const std::string& output,
                                           cluster::ClusterRenderer** cluster = nullptr) {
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
static Backend backendAndDisabled(const RenderArgs& a, SceneOverrides& o) {
  Backend backend = *parseBackend(a.backend);
  for (const std::string& name : a.disable) {
    if (name == kDisableSimd) backend = Backend::CpuScalar;
    for (const auto& f : kFeatureNames)
      if (name == f.name) o.disabledFeatures |= f.bit;
  }
  return backend;
}

static int nonFiniteStatus(const RenderArgs& a, uint64_t nonFinite);
static cluster::FrameHandler frameHandler(const RenderArgs& a, Renderer& local,
                                          const schedule::DecomposeOptions& decompose);
static ProgressMode progressMode(const RenderArgs& a);
static RendererChoice chooseRenderer(const RenderArgs& a, Backend backend);
static bool enoughMemory(const RenderArgs& a, const RenderSettings& s, int films);
static void checkPasses(const RenderArgs& a, const RenderSettings& s, const std::string& image);
static io::ImageOptions imageOptions(const RenderArgs& a, const CompiledScene& scene,
                                     const RenderStats& stats, int frame);

// Throws UsageError for options that need --frames, and for --frames' own mistakes.
static void checkSequenceOptions(const CLI::App& app, bool sequence) {
  if (sequence) return;
  for (const char* o : {"--video", "--overwrite", "--contact-sheet", "--contact-every", "--chunk"})
    if (app.count(o) > 0)
      throw UsageError(std::string(o) + " is for frame sequences; give --frames too");
}

int RenderCommand::run() {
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
  return kExitOk;
}

// A still's checkpoint on a cluster: with --resume, the tasks an interrupted run finished go
// into `still` to be merged; then a checkpoint for the job's tasks, which records each task
// finished now.
static void startCheckpoint(const RenderArgs& a, const RenderJob& job, bool auxiliary, int threads,
                            StillOptions& still, std::optional<cluster::CheckpointWriter>& out) {
  const RenderSettings& s = job.scene->settings;
  const std::string file = cluster::checkpointPath(a.output);
  const uint64_t hash = cluster::jobHash(job, auxiliary);
  std::optional<cluster::LoadedCheckpoint> loaded;
  if (a.resume) {
    std::string why;
    loaded = cluster::loadCheckpoint(file, hash, s.width, s.height, &why);
    if (!loaded && !a.quiet)
      std::fprintf(stderr, "raymarch: nothing to resume (%s); rendering all of it\n", why.c_str());
  }
  still.tasks = loaded ? loaded->tasks : planTasks(job, threads);
  if (loaded) {
    still.finished = std::move(loaded->done);
    if (!a.quiet)
      std::fprintf(stderr, "raymarch: resuming: %zu of %zu tasks are in '%s'%s\n",
                   still.finished.size(), still.tasks.size(), file.c_str(),
                   loaded->ignoredBytes ? " (a torn last record was dropped)" : "");
  }
  out.emplace(file, hash, still.tasks, loaded.has_value(), loaded ? loaded->validBytes : 0);
}

// An interrupted still: the image of the rounds finished when there are some, else nothing.
static int interrupted(const RenderArgs& a, const CompiledScene& scene, const FilmRegion& film,
                       const StillResult& result, bool progressive,
                       const std::string& checkpointFile) {
  const int spp = scene.settings.spp;
  if (progressive && result.samplesDone > 0) {
    io::ImageOptions image = imageOptions(a, scene, result.stats, -1);
    image.cancel = nullptr;  // the image of the finished rounds is written whatever comes now
    io::writeImage(a.output, film, image);
    std::fprintf(stderr,
                 "raymarch: interrupted after %d of %d samples per pixel (some pixels have more); "
                 "the image so far was written to %s\n",
                 result.samplesDone, spp,
                 a.output == "-" ? "standard output" : ("'" + a.output + "'").c_str());
    return interruptedStatus();
  }
  std::fprintf(stderr, "raymarch: interrupted; nothing was written%s\n",
               checkpointFile.empty() ? ""
                                      : ("; the finished tasks are in '" + checkpointFile +
                                         "' (the same command with --resume renders the rest)")
                                            .c_str());
  return interruptedStatus();
}

int RenderCommand::runLocal() {
  const RenderArgs& a = *args_;
  checkSequenceOptions(*a.app, !a.frames.empty());
  if (a.resume && a.noCheckpoint)
    throw UsageError("--resume and --no-checkpoint: a resumed still needs its checkpoint");
  if (a.resume && !a.frames.empty())
    throw UsageError(
        "--resume is for stills: a sequence resumes by itself (frames whose file "
        "exists are skipped)");
  if (a.resume && !(cluster::currentMpiSession() && cluster::currentMpiSession()->size() > 1))
    throw UsageError(
        "--resume is for stills rendered under mpirun, which keep a checkpoint; a "
        "single-process still renders whole");
  if (!a.frames.empty()) return runSequence();
  // 1. The scene.
  Scene scene = readScene(a);
  SceneOverrides o;
  const Backend backend = backendAndDisabled(a, o);
  applyOverrides(scene, o);
  if (scene.animation && !a.quiet)
    std::fprintf(stderr,
                 "raymarch: note: the scene has an animation of %d frames; without --frames this "
                 "renders the scene as written (--frames 0-%d renders the animation)\n",
                 scene.animation->frames, scene.animation->frames - 1);
  const std::shared_ptr<const CompiledScene> compiled = compileScene(scene);
  const RenderSettings& s = compiled->settings;

  // 2. The outputs, before spending time on the render.
  checkOutputs({{"--output", a.output},
                {"--stats-json", a.statsJson},
                {"--tile-times", a.tileTimes},
                {"--show-splits", a.showSplits},
                {"--timeline", a.timeline}},
               a.scene);
  if (a.output == "-" && ::isatty(STDOUT_FILENO))
    throw io::FileError("-o -: standard output is a terminal; redirect it to a file or a program");
  if (anim::hasFramePattern(a.output) && !a.quiet)
    std::fprintf(stderr,
                 "raymarch: note: -o %s looks like a frame pattern, but without --frames one "
                 "image is written to that name\n",
                 a.output.c_str());

  // 3. The renderer (a missing GPU is reported before anything else is spent).
  const RendererChoice choice = chooseRenderer(a, backend);
  cluster::ClusterRenderer* clusterRenderer = nullptr;
  const std::unique_ptr<Renderer> renderer =
      clusterOr(makeRenderer(choice.backend, choice.options), a.output, &clusterRenderer);

  checkPasses(a, s, a.output);

  // 4. Memory: the film and what writing needs (and the GPU's host copy), against what there is.
  if (!enoughMemory(a, s, choice.onGpu ? 2 : 1)) return kExitResources;

  // 5. The render (across the ranks under mpirun).
  const bool onCluster = clusterRenderer != nullptr;
  schedule::DecomposeOptions decompose = choice.decompose;
  if (onCluster && a.decompose == "auto") {
    // Tasks for ranks: larger than a thread's tiles, most expensive first.
    decompose.strategy = schedule::Strategy::Guided;
    if (a.app->count("--tile") == 0) decompose.tileSize = 128;
  }
  RenderJob job = wholeImageJob(compiled, decompose);
  FilmRegion film = filmFor(job);
  // On a cluster, each finished task goes to a checkpoint beside the output; --resume merges
  // what an interrupted run finished and renders only the rest.
  StillOptions still;
  still.progressive = progressiveByDefault(*compiled) && !onCluster;
  std::optional<cluster::CheckpointWriter> checkpoint;
  const std::string checkpointFile = cluster::checkpointPath(a.output);
  if (onCluster && a.output != "-" && !a.noCheckpoint)
    startCheckpoint(a, job, clusterRenderer->options().auxiliary, renderer->threads(), still,
                    checkpoint);
  if (checkpoint)
    still.taskDone = [&checkpoint](int task, const FilmRegion& f) { checkpoint->record(task, f); };
  const ProgressMode mode = progressMode(a);
  const int64_t pixels = static_cast<int64_t>(s.width) * s.height;
  Progress progress(mode, pixels, pixels * s.spp, a.output == "-" || a.statsJson == "-");
  installSignalHandlers();
  RenderControl control;
  control.progress = [&progress](double f) { progress.update(f); };
  control.cancel = &interruptFlag();
  still.roundDone = [&](int done) {
    if (mode == ProgressMode::None && !a.quiet)
      std::fprintf(stderr, "raymarch: %d of %d samples per pixel\n", done, s.spp);
  };
  StillResult result;
  try {
    result = renderStill(*renderer, job, film, still, control);
  } catch (const cluster::ClusterError& e) {
    if (checkpoint)
      throw cluster::ClusterError(std::string(e.what()) + "; the finished tasks are in '" +
                                  checkpointFile +
                                  "': the same command with --resume renders the rest");
    throw;
  }
  const RenderStats& stats = result.stats;
  std::vector<cluster::RankStats> rankStats;
  if (clusterRenderer) rankStats = clusterRenderer->lastRanks();
  if (interruptFlag()) {
    if (mode == ProgressMode::Bar) std::fputc('\n', stderr);
    return interrupted(a, *compiled, film, result, still.progressive,
                       checkpoint ? checkpointFile : "");
  }
  progress.finish();

  // 6. The outputs.
  const io::ImageOptions image = imageOptions(a, *compiled, stats, -1);
  // Every write checks for a signal up to the moment its file is put in place; one that comes
  // after the image is in place stops the side outputs that follow.
  const std::atomic<bool>* cancel = &interruptFlag();
  bool imageWritten = false;
  try {
    io::writeImage(a.output, film, image);
    imageWritten = true;
    if (checkpoint) checkpoint->remove();
    if (!a.showSplits.empty()) {
      std::vector<float> rgb = film.displayRgb(displayOf(s));
      drawSplits(rgb, film.width(), film.height(), stats.tasks);
      io::writePng(a.showSplits, film.width(), film.height(), rgb, 8, cancel);
    }
    if (!a.timeline.empty()) {
      const int w = 1200, h = 60 + 60 * stats.threads;
      io::writePng(a.timeline, w, h, timelineImage(stats.tasks, stats.threads, w, h), 8, cancel);
    }
    if (!a.tileTimes.empty()) io::writeTextFile(a.tileTimes, taskTimesCsv(stats.tasks), cancel);
    if (a.stats) printStats(stats, *compiled);
    if (a.stats && !rankStats.empty()) printRankStats(rankStats);
    if (!a.statsJson.empty()) {
      const std::string json = statsJson(stats, *compiled, rankStats);
      if (a.statsJson == "-") {
        io::checkCancel(cancel);
        io::writeAll(STDOUT_FILENO, json.data(), json.size());
      } else {
        io::writeTextFile(a.statsJson, json, cancel);
      }
    }
  } catch (const io::Interrupted&) {
    if (imageWritten)
      std::fprintf(stderr, "raymarch: interrupted; %s was written, the other outputs were not\n",
                   a.output == "-" ? "the image" : ("'" + a.output + "'").c_str());
    else
      std::fprintf(stderr, "raymarch: interrupted; the image was not written\n");
    return interruptedStatus();
  }
  if (!a.quiet && a.output != "-") std::fprintf(stderr, "wrote %s\n", a.output.c_str());
  return nonFiniteStatus(a, stats.counters.nonFinite);
}

static int nonFiniteStatus(const RenderArgs& a, uint64_t nonFinite) {
  if (nonFinite == 0) return kExitOk;
  std::fprintf(stderr, "raymarch: warning: %llu samples were not finite and were drawn black%s\n",
               static_cast<unsigned long long>(nonFinite),
               a.allowNonFinite ? "" : " (exit status 4; --allow-non-finite accepts them)");
  return a.allowNonFinite ? kExitOk : kExitNonFinite;
}

static ProgressMode progressMode(const RenderArgs& a) {
  ProgressMode mode = a.progress == "bar"     ? ProgressMode::Bar
                      : a.progress == "json"  ? ProgressMode::Json
                      : a.progress == "plain" ? ProgressMode::Plain
                      : a.progress == "none"  ? ProgressMode::None
                                              : ProgressMode::Auto;
  if (a.quiet && a.progress == "auto") mode = ProgressMode::None;
  return mode;
}

// The backend's own defaults (backends.h), then what the options say.
static RendererChoice chooseRenderer(const RenderArgs& a, Backend backend) {
  RendererChoice c;
  c.backend = resolveBackend(backend);
  c.options = defaultOptions(c.backend);
  c.options.threads = a.threads;
  if (a.app->count("--gpu-schedule") > 0)
    c.options.gpu.schedule = *gpu::parseGpuSchedule(a.gpuSchedule);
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
static void checkPasses(const RenderArgs& a, const RenderSettings& s, const std::string& image) {
  if (!s.passes) return;
  if (!a.quiet && io::imageFormatOf(image).value_or(io::ImageFormat::Png) != io::ImageFormat::Exr)
    std::fprintf(stderr,
                 "raymarch: note: render passes are written as EXR layers; '%s' is not an EXR "
                 "file, so it holds the beauty image only\n",
                 image.c_str());
}

static bool enoughMemory(const RenderArgs& a, const RenderSettings& s, int films) {
  const uint64_t pixels = static_cast<uint64_t>(s.width) * static_cast<uint64_t>(s.height);
  const std::string image =
      anim::hasFramePattern(a.output) ? anim::framePath(a.output, 0) : a.output;
  const size_t perPixel = sizeof(FilmPixel) + (s.passes ? sizeof(PassPixel) : 0);
  const uint64_t need =
      pixels * perPixel * static_cast<uint64_t>(films) +
      io::imageWriteBytes(s.width, s.height,
                          io::imageFormatOf(image).value_or(io::ImageFormat::Png), s.passes != 0) +
      (a.showSplits.empty() ? 0 : pixels * 3 * sizeof(float)) + (uint64_t(64) << 20);
  std::optional<uint64_t> limit = availableMemory();
  if (!a.maxMemory.empty()) {
    limit = parseSize(a.maxMemory);
    if (!limit)
      throw UsageError("--max-memory " + a.maxMemory + ": expected a size such as 8G or 512M");
  }
  if (limit && need > *limit) {
    std::fprintf(stderr,
                 "raymarch: a %d x %d image needs about %s of memory (the film keeps %zu bytes a "
                 "pixel), but %s %s; render it smaller (--scale, --width)\n",
                 s.width, s.height, formatBytes(need).c_str(), perPixel,
                 formatBytes(*limit).c_str(),
                 a.maxMemory.empty() ? "are available" : "is the --max-memory limit");
    return false;
  }
  return true;
}

static io::ImageOptions imageOptions(const RenderArgs& a, const CompiledScene& scene,
                                     const RenderStats& stats, int frame) {
  io::ImageOptions image = io::renderImageOptions(
      scene, stats, a.scene.empty() ? "<built-in default scene>" : a.scene, frame);
  image.bitDepth = a.bitDepth;
  image.alpha = a.alpha;
  image.cancel = &interruptFlag();
  return image;
}

// Frame-parallel sequences: a rank renders a whole frame with its local renderer and writes the
// frame's file itself (the ranks share a file system, as on any cluster); the report is the
// frame's JSON statistics line.
static cluster::FrameHandler frameHandler(const RenderArgs& a, Renderer& local,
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

// Whether two output paths name one file (through links, "./" and the like).
static bool sameFile(const std::string& a, const std::string& b) {
  std::error_code ec;
  auto canon = [&](const std::string& p) {
    return std::filesystem::weakly_canonical(std::filesystem::absolute(io::resolveOutput(p), ec),
                                             ec);
  };
  return canon(a) == canon(b);
}

// --frames: the animation's frames through the engine's sequence driver (frame n + 1 compiled and
// split while frame n renders, by frame n's measured costs), one file each; finished files are
// skipped, so a sequence stopped at any moment resumes where it stopped.
int RenderCommand::runSequence() {
  RenderArgs a = *args_;  // a copy: a contact sheet changes the size
  if (a.output == "-")
    throw UsageError(
        "-o -: a frame sequence is written to files; give a pattern such as "
        "frames/bulb_%04d.png");
  // 1. The animation, and the frames it asks for.
  SceneOverrides o;
  const Backend backend = backendAndDisabled(a, o);
  Scene base = readScene(a);
  if (!base.animation)
    throw UsageError(
        "--frames: " +
        (a.scene.empty() ? std::string("the built-in default scene") : "'" + a.scene + "'") +
        " has no animation section (see docs/scene-format.md, \"animation\")");
  std::vector<int> frames =
      framesToRender(a.frames, a.chunk, base.animation->frames, a.output, a.quiet);
  if (frames.empty()) return kExitOk;  // a chunk past the end (said)
  // A contact sheet of every Nth frame at preview quality: --preview, several frames, and an
  // output without a frame number.
  const bool sheetOnly = a.preview && frames.size() > 1 && !anim::hasFramePattern(a.output);
  std::vector<size_t> picks;
  if (sheetOnly) {
    picks = contactSheetPicks(frames.size(), a.contactEvery);
    std::vector<int> picked;
    for (size_t i : picks) picked.push_back(frames[i]);
    frames = picked;
    if (a.scale <= 0.0 && a.width.empty() && a.height.empty() && base.settings.width > 320)
      a.scale = 320.0 / base.settings.width;
    base = readScene(a);
  } else if (frames.size() > 1 || anim::hasFramePattern(a.output)) {
    try {
      anim::checkFramePattern(a.output);
    } catch (const anim::FrameSpecError& e) {
      throw UsageError(e.what());
    }
  }
  anim::Animator animator(base, [&a, &o](const std::vector<SceneEdit>& edits) {
    Scene s = readScene(a, edits);
    applyOverrides(s, o);
    return s;
  });
  const std::string pattern = a.output;
  auto pathOf = [&](int f) {
    return sheetOnly                        ? std::string()
           : anim::hasFramePattern(pattern) ? anim::framePath(pattern, f)
                                            : pattern;
  };

  // 2. The outputs, before spending time on the render.
  std::vector<OutputFile> outputs = {{"--stats-json", a.statsJson},
                                     {"--video", a.video},
                                     {"--contact-sheet", sheetOnly ? a.output : a.contactSheet}};
  if (!sheetOnly) outputs.insert(outputs.begin(), {"--output", pathOf(frames.front())});
  // A pattern's directory (frames/ of frames/bulb_%04d.png) is made when missing.
  if (!sheetOnly && anim::hasFramePattern(pattern)) {
    const std::filesystem::path dir = std::filesystem::path(pattern).parent_path();
    std::error_code ec;
    if (!dir.empty() && !std::filesystem::exists(dir, ec)) {
      std::filesystem::create_directories(dir, ec);
      if (ec)
        throw io::FileError("cannot make the directory '" + dir.string() + "' for -o " + pattern +
                            ": " + ec.message());
    }
  }
  checkOutputs(outputs, a.scene);
  for (const char* opt : {"--tile-times", "--show-splits", "--timeline"})
    if (a.app->count(opt) > 0)
      throw UsageError(std::string(opt) +
                       " is for single images; a sequence's per-frame "
                       "statistics go to --stats-json (one JSON line a frame)");
  // No side output may be one of the frames (which a later run would take for finished).
  if (!sheetOnly && anim::hasFramePattern(pattern))
    for (int f : frames)
      for (const auto& [opt, path] :
           {std::pair<const char*, const std::string&>{"--video", a.video},
            {"--contact-sheet", a.contactSheet},
            {"--stats-json", a.statsJson}})
        if (!path.empty() && path != "-" && sameFile(path, pathOf(f)))
          throw io::FileError("cannot write '" + path + "' (" + opt + "): it is frame " +
                              std::to_string(f) + "'s file; give it a name of its own");
  if (!a.video.empty()) {
    io::checkVideoOutput(a.video);
    if (sheetOnly || io::imageFormatOf(pattern) != io::ImageFormat::Png)
      throw UsageError("--video is encoded from PNG frames; give -o a .png pattern");
  }
  // Every frame's values are checked before the first renders.
  animator.check(frames);

  // 3. What is left to do: a frame whose file exists is finished (files are written atomically).
  // (Without a frame number in -o every run writes its one file: nothing to resume.)
  const bool resumable = !sheetOnly && !a.overwrite && anim::hasFramePattern(pattern);
  const std::vector<int> todo = framesLeft(
      frames, [&](int f) { return resumable && ::access(pathOf(f).c_str(), F_OK) == 0; });
  const size_t skipped = frames.size() - todo.size();
  if (!a.quiet && skipped > 0)
    std::fprintf(stderr,
                 "raymarch: %zu of %zu frames are already rendered and are skipped (--overwrite "
                 "renders them again)\n",
                 skipped, frames.size());

  // 4. The renderer and memory.
  const RendererChoice choice = chooseRenderer(a, backend);
  const std::unique_ptr<Renderer> renderer =
      clusterOr(makeRenderer(choice.backend, choice.options), a.output);
  const std::shared_ptr<const CompiledScene> first = animator.compiledAt(frames.front());
  checkPasses(a, first->settings,
              sheetOnly ? std::string("the contact sheet") : pathOf(frames.front()));
  if (!enoughMemory(a, first->settings,
                    (choice.onGpu ? 2 : 1) * std::max(1, renderer->maxInFlight())))
    return kExitResources;

  // 5. The frames.
  std::optional<ContactSheet> sheet;
  std::map<int, size_t> sheetSlot;  // frame -> slot
  if (sheetOnly || !a.contactSheet.empty()) {
    if (!sheetOnly) picks = contactSheetPicks(frames.size(), a.contactEvery);
    sheet.emplace(static_cast<int>(picks.size()), first->settings.width, first->settings.height);
    for (size_t i = 0; i < picks.size(); ++i)
      sheetSlot[sheetOnly ? frames[i] : frames[picks[i]]] = i;
  }
  const ProgressMode mode = progressMode(a);
  const int64_t pixels = static_cast<int64_t>(first->settings.width) * first->settings.height;
  const int64_t n = static_cast<int64_t>(todo.size());
  Progress progress(mode, pixels * n, pixels * first->settings.spp * n, a.statsJson == "-");
  installSignalHandlers();
  const std::atomic<bool>* cancel = &interruptFlag();
  std::mutex scenesMutex;
  std::map<int, std::shared_ptr<const CompiledScene>> scenes;  // compiled, not yet written

  SequenceSpec spec;
  spec.frames = todo;
  spec.fps = animator.fps();
  spec.base = wholeImageJob(first, choice.decompose);
  spec.sceneAt = [&](int f, double) {
    std::shared_ptr<const CompiledScene> c = animator.compiledAt(f);
    std::lock_guard<std::mutex> lock(scenesMutex);
    scenes[f] = c;
    return c;
  };
  std::string statsLines;
  size_t done = 0;
  uint64_t nonFinite = 0;
  bool interrupted = false;
  RenderControl control;
  control.cancel = cancel;
  control.progress = [&](double f) {
    const size_t k = std::min(todo.size() - 1, static_cast<size_t>(f * static_cast<double>(n)));
    if (!todo.empty()) progress.setFrame(todo[k], static_cast<int>(k + 1), static_cast<int>(n));
    progress.update(f);
  };
  cluster::MpiSession* mpi = cluster::currentMpiSession();
  const bool frameParallel =
      mpi && mpi->size() > 1 && !sheetOnly &&
      (a.distribute == "frames" ||
       (a.distribute == "auto" && todo.size() >= static_cast<size_t>(mpi->size())));
  // With auto, the last frames, fewer than the ranks, are rendered each across all the ranks.
  std::vector<int> dealt = frameParallel ? todo : std::vector<int>{}, tail;
  if (frameParallel && a.distribute == "auto") {
    const size_t k = todo.size() % static_cast<size_t>(mpi->size());
    tail.assign(todo.end() - static_cast<long>(k), todo.end());
    dealt.resize(todo.size() - k);
  }
  try {
    if (!dealt.empty()) {
      Renderer& local = static_cast<cluster::ClusterRenderer&>(*renderer).local();
      cluster::dealFrames(
          mpi->transport(), dealt,
          [&](int f) {
            cluster::FrameMessage m;
            m.frame = f;
            m.time = f / animator.fps();
            m.scene = animator.compiledAt(f);
            return m;
          },
          local, frameHandler(a, local, choice.decompose),
          [&](const cluster::FrameReport& r) {
            ++done;
            nonFinite += r.nonFinite;
            if (!a.statsJson.empty()) {
              if (a.statsJson == "-") {
                io::writeAll(STDOUT_FILENO, r.text.data(), r.text.size());
              } else {
                statsLines += r.text;
                io::writeTextFile(a.statsJson, statsLines, cancel);
              }
            }
            progress.setFrame(r.frame, static_cast<int>(done), static_cast<int>(n));
            progress.update(static_cast<double>(done) / static_cast<double>(n));
            if (!a.quiet && mode != ProgressMode::Bar)
              std::fprintf(stderr, "wrote %s (%zu/%zu, rank %d)\n", pathOf(r.frame).c_str(), done,
                           todo.size(), r.rank);
          },
          {}, cancel);
    }
    spec.frames = frameParallel ? tail : todo;
    if (!spec.frames.empty())
      renderSequence(
          *renderer, spec,
          [&](const FrameStats& fs, const FilmRegion& film) {
            std::shared_ptr<const CompiledScene> scene;
            {
              std::lock_guard<std::mutex> lock(scenesMutex);
              scene = scenes[fs.frame];
              scenes.erase(fs.frame);
            }
            const RenderSettings& s = scene->settings;
            if (sheet && sheetSlot.count(fs.frame))
              sheet->add(static_cast<int>(sheetSlot[fs.frame]), film.displayRgb(displayOf(s)),
                         film.width(), film.height());
            if (!sheetOnly)
              io::writeImage(pathOf(fs.frame), film, imageOptions(a, *scene, fs.render, fs.frame));
            ++done;
            nonFinite += fs.render.counters.nonFinite;
            if (!a.statsJson.empty()) {
              const std::string line = frameStatsJsonLine(fs, *scene);
              if (a.statsJson == "-") {
                io::writeAll(STDOUT_FILENO, line.data(), line.size());
              } else {
                statsLines += line;
                io::writeTextFile(a.statsJson, statsLines, cancel);
              }
            }
            if (a.stats) printStats(fs.render, *scene);
            if (!a.quiet && mode != ProgressMode::Bar && !sheetOnly)
              std::fprintf(stderr, "wrote %s (%zu/%zu)\n", pathOf(fs.frame).c_str(), done,
                           todo.size());
          },
          control);
  } catch (const io::Interrupted&) {
    interrupted = true;
  }
  if (interrupted || interruptFlag()) {
    if (mode == ProgressMode::Bar) std::fputc('\n', stderr);
    std::fprintf(stderr,
                 "raymarch: interrupted after %zu of %zu frames; the finished frames are in "
                 "place, and the same command renders the rest\n",
                 done, todo.size());
    return interruptedStatus();
  }
  progress.finish();

  // 6. The contact sheet and the video, from every frame asked for (also those skipped).
  try {
    if (sheet) {
      if (!sheetOnly)
        for (const auto& [f, slot] : sheetSlot)
          if ((frameParallel || std::find(todo.begin(), todo.end(), f) == todo.end()) &&
              io::imageFormatOf(pathOf(f)) == io::ImageFormat::Png) {
            const io::Image img = io::readPng(pathOf(f));
            sheet->add(static_cast<int>(slot), img.rgb, img.width, img.height);
          }
      const std::string path = sheetOnly ? a.output : a.contactSheet;
      sheet->write(path, cancel);
      if (!a.quiet)
        std::fprintf(stderr, "wrote %s (a contact sheet of %zu frames)\n", path.c_str(),
                     picks.size());
    }
    if (!a.video.empty()) {
      std::vector<std::string> files;
      for (int f : frames) files.push_back(pathOf(f));
      io::writeVideo(a.video, files, animator.fps(), cancel);
      if (!a.quiet)
        std::fprintf(stderr, "wrote %s (%zu frames at %s frames a second)\n", a.video.c_str(),
                     files.size(), number(animator.fps()).c_str());
    }
  } catch (const io::Interrupted&) {
    std::fprintf(stderr, "raymarch: interrupted; the frames are in place, the %s was not written\n",
                 sheet && a.video.empty() ? "contact sheet" : "video");
    return interruptedStatus();
  }
  return nonFiniteStatus(a, nonFinite);
}

struct ValidateCommand::Args {
  std::vector<std::string> files;
  std::vector<std::string> set;
};

ValidateCommand::ValidateCommand() : args_(std::make_unique<Args>()) {}
ValidateCommand::~ValidateCommand() = default;

CLI::App* ValidateCommand::add(CLI::App& parent) {
  CLI::App* cmd = parent.add_subcommand("validate", "Check scene files without rendering");
  cmd->add_option("scenes", args_->files, "Scene files ('-': standard input)")->required();
  cmd->add_option("--set", args_->set, "Change a scene value first, as render --set does")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);  // one KEY=VALUE each: CLI11 would split a value starting '['
  cmd->footer(kExitCodesHelp);
  return cmd;
}

int ValidateCommand::run() {
  std::vector<SceneEdit> edits;
  for (const std::string& s : args_->set) edits.push_back(parseSet(s));
  int bad = 0;
  for (const std::string& f : args_->files) {
    try {
      compileScene(loadScene(f, edits));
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
