// `raymarch render` of a still: read and compile the scene, check the outputs, choose the renderer
// and check the memory, render (across the ranks under mpirun, with a checkpoint), write the
// outputs.
#include <unistd.h>
#include <atomic>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "anim/frames.h"
#include "cli/exit_codes.h"
#include "cli/outputs.h"
#include "cli/progress.h"
#include "cli/render_args.h"
#include "cli/render_command.h"
#include "cli/schedule_output.h"
#include "cli/signals.h"
#include "cli/stats_output.h"
#include "cluster/checkpoint.h"
#include "cluster/cluster_render.h"
#include "cluster/mpi_session.h"
#include "engine/adaptive.h"
#include "engine/job.h"
#include "engine/still.h"
#include "engine/tasks.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "io/image_output.h"
#include "scene/overrides.h"
#include "scene/presets.h"
#include "scene/scene.h"

namespace rm::cli {
namespace {

// What a still's render leaves for the outputs.
struct StillRun {
  std::optional<cluster::CheckpointWriter> checkpoint;
  std::string checkpointFile;
  StillResult result;
  std::vector<cluster::RankStats> rankStats;
};

// Throws UsageError for options that need --frames, and for --frames' own mistakes.
void checkSequenceOptions(const RenderArgs& a, bool sequence) {
  if (sequence) return;
  for (const char* o : {"--video", "--overwrite", "--contact-sheet", "--contact-every", "--chunk"})
    if (a.given(o)) throw UsageError(std::string(o) + " is for frame sequences; give --frames too");
}

// Throws UsageError for --resume where it cannot be.
void checkResume(const RenderArgs& a) {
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
}

// 1. The scene, with the command line's changes, compiled; `backend` is the one asked for.
std::shared_ptr<const CompiledScene> compiledStill(const RenderArgs& a, Backend& backend) {
  Scene scene = readScene(a);
  SceneOverrides o;
  backend = backendAndDisabled(a, o);
  applyOverrides(scene, o);
  if (scene.animation && !a.quiet)
    std::fprintf(stderr,
                 "raymarch: note: the scene has an animation of %d frames; without --frames this "
                 "renders the scene as written (--frames 0-%d renders the animation)\n",
                 scene.animation->frames, scene.animation->frames - 1);
  std::shared_ptr<const CompiledScene> compiled = compileScene(scene);
  const RenderSettings& s = compiled->settings;
  if (s.adaptive && s.spp < s.adaptiveMinSamples && !a.quiet)
    std::fprintf(stderr,
                 "raymarch: note: render.adaptive starts with %d samples per pixel; with spp %d "
                 "every pixel gets all %d (uniform sampling)\n",
                 s.adaptiveMinSamples, s.spp, s.spp);
  return compiled;
}

// 2. The outputs, before spending time on the render.
void checkStillOutputs(const RenderArgs& a) {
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
}

// A still's checkpoint on a cluster: with --resume, the tasks an interrupted run finished go
// into `still` to be merged; then a checkpoint for the job's tasks, which records each task
// finished now.
void startCheckpoint(const RenderArgs& a, const RenderJob& job, bool auxiliary, int threads,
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
                   !loaded->ignoredBytes ? ""
                   : loaded->damaged
                       ? " (the file is damaged part way: the tasks recorded after the damage are "
                         "rendered again)"
                       : " (a torn last record was dropped)");
  }
  out.emplace(file, hash, still.tasks, loaded.has_value(), loaded ? loaded->validBytes : 0);
}

// The whole-image job; on a cluster, tasks for ranks: larger than a thread's tiles, most
// expensive first.
RenderJob stillJob(const RenderArgs& a, const std::shared_ptr<const CompiledScene>& compiled,
                   const RendererChoice& choice, bool onCluster) {
  schedule::DecomposeOptions decompose = choice.decompose;
  if (onCluster && a.decompose == "auto") {
    decompose.strategy = schedule::Strategy::Guided;
    if (!a.given("--tile")) decompose.tileSize = 128;
  }
  return wholeImageJob(compiled, decompose);
}

// How the still renders: in rounds (path tracing, not on a cluster); on a cluster, each finished
// task goes to a checkpoint beside the output, and --resume merges what an interrupted run
// finished and renders only the rest.
StillOptions stillOptions(const RenderArgs& a, const RenderJob& job, const Renderer& renderer,
                          cluster::ClusterRenderer* clusterRenderer, StillRun& run) {
  const bool onCluster = clusterRenderer != nullptr;
  StillOptions still;
  still.progressive = progressiveByDefault(*job.scene) && !onCluster;
  run.checkpointFile = cluster::checkpointPath(a.output);
  if (onCluster && a.output != "-" && !a.noCheckpoint) {
    refuseTaskCheckpoint(job);  // before the checkpoint's file is written
    startCheckpoint(a, job, clusterRenderer->options().auxiliary, renderer.threads(), still,
                    run.checkpoint);
  }
  if (run.checkpoint)
    still.taskDone = [&checkpoint = run.checkpoint](int task, const FilmRegion& f) {
      checkpoint->record(task, f);
    };
  return still;
}

// An interrupted still: the image of the rounds finished when there are some, else nothing.
int interrupted(const RenderArgs& a, const CompiledScene& scene, const FilmRegion& film,
                const StillResult& result, bool progressive, const std::string& checkpointFile) {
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

// 5. The render, with progress; an exit status when it was interrupted.
std::optional<int> render(const RenderArgs& a, Renderer& renderer,
                          cluster::ClusterRenderer* clusterRenderer, const RenderJob& job,
                          FilmRegion& film, StillOptions& still, StillRun& run) {
  const RenderSettings& s = job.scene->settings;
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
  try {
    run.result = renderStill(renderer, job, film, still, control);
  } catch (const cluster::ClusterError& e) {
    if (run.checkpoint)
      throw cluster::ClusterError(std::string(e.what()) + "; the finished tasks are in '" +
                                  run.checkpointFile +
                                  "': the same command with --resume renders the rest");
    throw;
  }
  if (clusterRenderer) run.rankStats = clusterRenderer->lastRanks();
  if (interruptFlag()) {
    if (mode == ProgressMode::Bar) std::fputc('\n', stderr);
    return interrupted(a, *job.scene, film, run.result, still.progressive || adaptiveApplies(job),
                       run.checkpoint ? run.checkpointFile : "");
  }
  progress.finish();
  return std::nullopt;
}

// The side outputs after the image: the splits, the timeline, the task times, the statistics.
void writeSideOutputs(const RenderArgs& a, const CompiledScene& compiled, const FilmRegion& film,
                      const StillRun& run, const std::atomic<bool>* cancel) {
  const RenderStats& stats = run.result.stats;
  if (!a.showSplits.empty()) {
    std::vector<float> rgb = film.displayRgb(displayOf(compiled.settings));
    drawSplits(rgb, film.width(), film.height(), stats.tasks);
    io::writePng(a.showSplits, film.width(), film.height(), rgb, 8, cancel);
  }
  if (!a.timeline.empty()) {
    const int w = 1200, h = 80 + 60 * stats.threads;
    const std::vector<std::string> rows = timelineRowNames(stats, !run.rankStats.empty());
    io::writePng(a.timeline, w, h, timelineImage(stats.tasks, rows, w, h), 8, cancel);
  }
  if (!a.tileTimes.empty()) io::writeTextFile(a.tileTimes, taskTimesCsv(stats.tasks), cancel);
  if (a.stats) printStats(stats, compiled);
  if (a.stats && !run.rankStats.empty()) printRankStats(run.rankStats);
  if (!a.statsJson.empty()) {
    const std::string json = statsJson(stats, compiled, run.rankStats);
    if (a.statsJson == "-") {
      io::checkCancel(cancel);
      io::writeAll(STDOUT_FILENO, json.data(), json.size());
    } else {
      io::writeTextFile(a.statsJson, json, cancel);
    }
  }
}

// 6. The outputs. Every write checks for a signal up to the moment its file is put in place; one
// that comes after the image is in place stops the side outputs that follow.
int writeOutputs(const RenderArgs& a, const CompiledScene& compiled, const FilmRegion& film,
                 StillRun& run) {
  const io::ImageOptions image = imageOptions(a, compiled, run.result.stats, -1);
  const std::atomic<bool>* cancel = &interruptFlag();
  bool imageWritten = false;
  try {
    io::writeImage(a.output, film, image);
    imageWritten = true;
    if (run.checkpoint) run.checkpoint->remove();
    writeSideOutputs(a, compiled, film, run, cancel);
  } catch (const io::Interrupted&) {
    if (imageWritten)
      std::fprintf(stderr, "raymarch: interrupted; %s was written, the other outputs were not\n",
                   a.output == "-" ? "the image" : ("'" + a.output + "'").c_str());
    else
      std::fprintf(stderr, "raymarch: interrupted; the image was not written\n");
    return interruptedStatus();
  }
  if (!a.quiet && a.output != "-") std::fprintf(stderr, "wrote %s\n", a.output.c_str());
  return nonFiniteStatus(a, run.result.stats.counters.nonFinite);
}

}  // namespace

int RenderCommand::runLocal() {
  const RenderArgs& a = *args_;
  checkSequenceOptions(a, !a.frames.empty());
  checkResume(a);
  if (!a.frames.empty()) return runSequence();
  // 1. The scene.
  Backend backend = Backend::Cpu;
  const std::shared_ptr<const CompiledScene> compiled = compiledStill(a, backend);
  const RenderSettings& s = compiled->settings;
  // 2. The outputs, before spending time on the render.
  checkStillOutputs(a);
  // 3. The renderer (a missing GPU is reported before anything else is spent).
  const RendererChoice choice = chooseRenderer(a, backend);
  cluster::ClusterRenderer* clusterRenderer = nullptr;
  const std::unique_ptr<Renderer> renderer =
      clusterOr(makeRenderer(choice.backend, choice.options), a.output, &clusterRenderer);
  checkPasses(a, s, a.output);
  // 4. Memory: the film and what writing needs (and the GPU's host copy), against what there is.
  if (!enoughMemory(a, s, choice.onGpu ? 2 : 1)) return kExitResources;
  // 5. The render (across the ranks under mpirun).
  const RenderJob job = stillJob(a, compiled, choice, clusterRenderer != nullptr);
  FilmRegion film = filmFor(job);
  StillRun run;
  StillOptions still = stillOptions(a, job, *renderer, clusterRenderer, run);
  if (const std::optional<int> status =
          render(a, *renderer, clusterRenderer, job, film, still, run))
    return *status;
  // 6. The outputs.
  return writeOutputs(a, *compiled, film, run);
}

}  // namespace rm::cli
