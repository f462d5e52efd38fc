// `raymarch render --frames`: the animation's frames through the engine's sequence driver (frame
// n + 1 compiled and split while frame n renders, by frame n's measured costs), one file each;
// finished files are skipped, so a sequence stopped at any moment resumes where it stopped. Under
// mpirun the frames are dealt to the ranks whole (each writes its own), or each rendered across
// them all.
#include <unistd.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "anim/frames.h"
#include "animator/animator.h"
#include "cli/contact_sheet.h"
#include "cli/exit_codes.h"
#include "cli/frame_selection.h"
#include "cli/outputs.h"
#include "cli/progress.h"
#include "cli/render_args.h"
#include "cli/render_command.h"
#include "cli/signals.h"
#include "cli/stats_output.h"
#include "cluster/cluster_render.h"
#include "cluster/mpi_session.h"
#include "engine/job.h"
#include "engine/sequence.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "io/image_output.h"
#include "io/video.h"
#include "scene/overrides.h"
#include "scene/presets.h"
#include "scene/scene.h"

namespace rm::cli {
namespace {

// Whether two output paths name one file (through links, "./" and the like).
bool sameFile(const std::string& a, const std::string& b) {
  std::error_code ec;
  auto canon = [&](const std::string& p) {
    return std::filesystem::weakly_canonical(std::filesystem::absolute(io::resolveOutput(p), ec),
                                             ec);
  };
  return canon(a) == canon(b);
}

// A --frames render, phase by phase (run() calls them in order).
class Sequence {
 public:
  explicit Sequence(const RenderArgs& args) : a(args) {}
  int run();

 private:
  bool readFrames();
  void checkOutputFiles();
  void checkOutputsAndFrames(const std::vector<OutputFile>& outputs);
  void findFramesLeft();
  bool startRenderer();
  void startFrames();
  bool renderFrames();
  void dealToRanks(const std::vector<int>& dealt);
  void onReport(const cluster::FrameReport& r);
  void onFrame(const FrameStats& fs, const FilmRegion& film);
  void writeStatsLine(const std::string& line);
  int writeSheetAndVideo();

  // Frame f's file ("" when only the contact sheet is written).
  std::string pathOf(int f) const {
    return sheetOnly                        ? std::string()
           : anim::hasFramePattern(pattern) ? anim::framePath(pattern, f)
                                            : pattern;
  }

  RenderArgs a;  // a copy: a contact sheet changes the size
  SceneOverrides o;
  Backend backend = Backend::Cpu;
  Scene base;
  std::vector<int> frames;  // asked for
  std::vector<int> todo;    // of those, not rendered yet
  bool sheetOnly = false;
  std::vector<size_t> picks;
  std::optional<anim::Animator> animator;
  std::string pattern;
  RendererChoice choice;
  std::unique_ptr<Renderer> renderer;
  std::shared_ptr<const CompiledScene> first;
  std::optional<ContactSheet> sheet;
  std::map<int, size_t> sheetSlot;  // frame -> slot
  ProgressMode mode = ProgressMode::Auto;
  std::optional<Progress> progress;
  const std::atomic<bool>* cancel = nullptr;
  std::mutex scenesMutex;
  std::map<int, std::shared_ptr<const CompiledScene>> scenes;  // compiled, not yet written
  std::string statsLines;
  size_t done = 0;
  uint64_t nonFinite = 0;
  cluster::MpiSession* mpi = nullptr;
  bool frameParallel = false;
};

int Sequence::run() {
  if (a.output == "-")
    throw UsageError(
        "-o -: a frame sequence is written to files; give a pattern such as "
        "frames/bulb_%04d.png");
  // 1. The animation, and the frames it asks for.
  if (!readFrames()) return kExitOk;  // a chunk past the end (said)
  // 2. The outputs, before spending time on the render.
  checkOutputFiles();
  // 3. What is left to do.
  findFramesLeft();
  // 4. The renderer and memory.
  if (!startRenderer()) return kExitResources;
  // 5. The frames.
  startFrames();
  if (!renderFrames()) return interruptedStatus();
  progress->finish();
  // 6. The contact sheet and the video, from every frame asked for (also those skipped).
  return writeSheetAndVideo();
}

// The animation and its frames; false when there are none to render.
bool Sequence::readFrames() {
  backend = backendAndDisabled(a, o);
  base = readScene(a);
  if (!base.animation)
    throw UsageError(
        "--frames: " +
        (a.scene.empty() ? std::string("the built-in default scene") : "'" + a.scene + "'") +
        " has no animation section (see docs/scene-format.md, \"animation\")");
  frames = framesToRender(a.frames, a.chunk, base.animation->frames, a.output, a.quiet);
  if (frames.empty()) return false;
  // A contact sheet of every Nth frame at preview quality: --preview, several frames, and an
  // output without a frame number.
  sheetOnly = a.preview && frames.size() > 1 && !anim::hasFramePattern(a.output);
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
  animator.emplace(base, [this](const std::vector<SceneEdit>& edits) {
    Scene s = readScene(a, edits);
    applyOverrides(s, o);
    return s;
  });
  pattern = a.output;
  return true;
}

// Every output can be written, none is one of the frames, and every frame's values are good.
void Sequence::checkOutputFiles() {
  std::vector<OutputFile> outputs = {{"--stats-json", a.statsJson},
                                     {"--video", a.video},
                                     {"--contact-sheet", sheetOnly ? a.output : a.contactSheet}};
  if (!sheetOnly) outputs.insert(outputs.begin(), {"--output", pathOf(frames.front())});
  // A pattern's directory (frames/ of frames/bulb_%04d.png) is made when missing, and removed
  // again (what of it this run made, where still empty) when a check below refuses the render.
  std::vector<std::filesystem::path> made;  // innermost first
  if (!sheetOnly && anim::hasFramePattern(pattern)) {
    const std::filesystem::path dir = std::filesystem::path(pattern).parent_path();
    std::error_code ec;
    for (std::filesystem::path p = dir; !p.empty() && !std::filesystem::exists(p, ec);
         p = p.parent_path())
      made.push_back(p);
    if (!made.empty()) {
      std::filesystem::create_directories(dir, ec);
      if (ec)
        throw io::FileError("cannot make the directory '" + dir.string() + "' for -o " + pattern +
                            ": " + ec.message());
    }
  }
  try {
    checkOutputsAndFrames(outputs);
  } catch (...) {
    std::error_code ec;
    for (const std::filesystem::path& d : made) std::filesystem::remove(d, ec);  // empty only
    throw;
  }
}

// The checks of checkOutputFiles once the directory of the frames is there.
void Sequence::checkOutputsAndFrames(const std::vector<OutputFile>& outputs) {
  checkOutputs(outputs, a.scene);
  for (const char* opt : {"--tile-times", "--show-splits", "--timeline"})
    if (a.given(opt))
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
  // Every frame's values are checked before the first renders (about half a millisecond a
  // frame: a long sequence says so rather than print nothing for minutes).
  if (!a.quiet && frames.size() >= 10000)
    std::fprintf(stderr,
                 "raymarch: checking the animation's values at each of %zu frames before the "
                 "first renders (about %.0f s)\n",
                 frames.size(), 0.0005 * static_cast<double>(frames.size()));
  animator->check(frames);
}

// A frame whose file exists is finished (files are written atomically). (Without a frame number
// in -o every run writes its one file: nothing to resume.)
void Sequence::findFramesLeft() {
  const bool resumable = !sheetOnly && !a.overwrite && anim::hasFramePattern(pattern);
  // A frame's file is finished when it is whole, of this render's size and names its frame: one
  // cut short, damaged, or another frame's is said and rendered again.
  todo = framesLeft(frames, [&](int f) {
    const std::string path = pathOf(f);
    if (!resumable || ::access(path.c_str(), F_OK) != 0) return false;
    const std::string problem =
        io::frameFileProblem(path, base.settings.width, base.settings.height, f);
    if (problem.empty()) return true;
    if (!a.quiet)
      std::fprintf(stderr,
                   "raymarch: frame %d's file '%s' is not a finished frame (%s); "
                   "rendering it again\n",
                   f, path.c_str(), problem.c_str());
    return false;
  });
  const size_t skipped = frames.size() - todo.size();
  if (!a.quiet && skipped > 0)
    std::fprintf(stderr,
                 "raymarch: %zu of %zu frames are already rendered and are skipped (--overwrite "
                 "renders them again)\n",
                 skipped, frames.size());
}

// The renderer (across the ranks under mpirun); false when the frames do not fit the memory.
bool Sequence::startRenderer() {
  choice = chooseRenderer(a, backend);
  renderer = clusterOr(makeRenderer(choice.backend, choice.options), a.output);
  first = animator->compiledAt(frames.front());
  checkPasses(a, first->settings,
              sheetOnly ? std::string("the contact sheet") : pathOf(frames.front()));
  return enoughMemory(a, first->settings,
                      (choice.onGpu ? 2 : 1) * std::max(1, renderer->maxInFlight()));
}

// The contact sheet's slots, the progress and the signal handlers.
void Sequence::startFrames() {
  if (sheetOnly || !a.contactSheet.empty()) {
    if (!sheetOnly) picks = contactSheetPicks(frames.size(), a.contactEvery);
    sheet.emplace(static_cast<int>(picks.size()), first->settings.width, first->settings.height);
    for (size_t i = 0; i < picks.size(); ++i)
      sheetSlot[sheetOnly ? frames[i] : frames[picks[i]]] = i;
  }
  mode = progressMode(a);
  const int64_t pixels = static_cast<int64_t>(first->settings.width) * first->settings.height;
  const int64_t n = static_cast<int64_t>(todo.size());
  progress.emplace(mode, pixels * n, pixels * first->settings.spp * n, a.statsJson == "-");
  installSignalHandlers();
  cancel = &interruptFlag();
}

// The frames left: under mpirun dealt to the ranks whole (or each across all of them), else
// through the sequence driver. False when interrupted (said).
bool Sequence::renderFrames() {
  SequenceSpec spec;
  spec.frames = todo;
  spec.fps = animator->fps();
  spec.base = wholeImageJob(first, choice.decompose);
  spec.sceneAt = [&](int f, double) {
    std::shared_ptr<const CompiledScene> c = animator->compiledAt(f);
    std::lock_guard<std::mutex> lock(scenesMutex);
    scenes[f] = c;
    return c;
  };
  bool interrupted = false;
  const int64_t n = static_cast<int64_t>(todo.size());
  RenderControl control;
  control.cancel = cancel;
  control.progress = [&](double f) {
    const size_t k = std::min(todo.size() - 1, static_cast<size_t>(f * static_cast<double>(n)));
    if (!todo.empty()) progress->setFrame(todo[k], static_cast<int>(k + 1), static_cast<int>(n));
    progress->update(f);
  };
  mpi = cluster::currentMpiSession();
  frameParallel = mpi && mpi->size() > 1 && !sheetOnly &&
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
    if (!dealt.empty()) dealToRanks(dealt);
    spec.frames = frameParallel ? tail : todo;
    if (!spec.frames.empty())
      renderSequence(
          *renderer, spec,
          [this](const FrameStats& fs, const FilmRegion& film) { onFrame(fs, film); }, control);
  } catch (const io::Interrupted&) {
    interrupted = true;
  }
  if (!interrupted && !interruptFlag()) return true;
  if (mode == ProgressMode::Bar) std::fputc('\n', stderr);
  std::fprintf(stderr,
               "raymarch: interrupted after %zu of %zu frames; the finished frames are in "
               "place, and the same command renders the rest\n",
               done, todo.size());
  return false;
}

// Frame-parallel: each rank renders and writes whole frames, dealt as ranks become free.
void Sequence::dealToRanks(const std::vector<int>& dealt) {
  Renderer& local = static_cast<cluster::ClusterRenderer&>(*renderer).local();
  cluster::dealFrames(
      mpi->transport(), dealt,
      [&](int f) {
        cluster::FrameMessage m;
        m.frame = f;
        m.time = f / animator->fps();
        m.scene = animator->compiledAt(f);
        return m;
      },
      local, frameHandler(a, local, choice.decompose),
      [this](const cluster::FrameReport& r) { onReport(r); }, {}, cancel);
}

// A frame a rank wrote: its JSON line, the progress and the message.
void Sequence::onReport(const cluster::FrameReport& r) {
  const int64_t n = static_cast<int64_t>(todo.size());
  ++done;
  nonFinite += r.nonFinite;
  if (!a.statsJson.empty()) writeStatsLine(r.text);
  progress->setFrame(r.frame, static_cast<int>(done), static_cast<int>(n));
  progress->update(static_cast<double>(done) / static_cast<double>(n));
  if (!a.quiet && mode != ProgressMode::Bar)
    std::fprintf(stderr, "wrote %s (%zu/%zu, rank %d)\n", pathOf(r.frame).c_str(), done,
                 todo.size(), r.rank);
}

// A frame rendered here: its thumbnail, its file, its JSON line, its statistics and the message.
void Sequence::onFrame(const FrameStats& fs, const FilmRegion& film) {
  std::shared_ptr<const CompiledScene> scene;
  {
    std::lock_guard<std::mutex> lock(scenesMutex);
    scene = scenes[fs.frame];
    scenes.erase(fs.frame);
  }
  const RenderSettings& s = scene->settings;
  if (sheet && sheetSlot.count(fs.frame))
    sheet->add(static_cast<int>(sheetSlot[fs.frame]), film.displayRgb(displayOf(s)), film.width(),
               film.height(), fs.frame);
  if (!sheetOnly)
    io::writeImage(pathOf(fs.frame), film, imageOptions(a, *scene, fs.render, fs.frame));
  ++done;
  nonFinite += fs.render.counters.nonFinite;
  if (!a.statsJson.empty()) writeStatsLine(frameStatsJsonLine(fs, *scene));
  if (a.stats) printStats(fs.render, *scene);
  if (!a.quiet && mode != ProgressMode::Bar && !sheetOnly)
    std::fprintf(stderr, "wrote %s (%zu/%zu)\n", pathOf(fs.frame).c_str(), done, todo.size());
}

// A frame's JSON line: to standard output, or the file of every line so far written anew.
void Sequence::writeStatsLine(const std::string& line) {
  if (a.statsJson == "-") {
    io::writeAll(STDOUT_FILENO, line.data(), line.size());
  } else {
    statsLines += line;
    io::writeTextFile(a.statsJson, statsLines, cancel);
  }
}

int Sequence::writeSheetAndVideo() {
  try {
    if (sheet) {
      if (!sheetOnly)
        for (const auto& [f, slot] : sheetSlot)
          if ((frameParallel || std::find(todo.begin(), todo.end(), f) == todo.end()) &&
              io::imageFormatOf(pathOf(f)) == io::ImageFormat::Png) {
            const io::Image img = io::readPng(pathOf(f));
            sheet->add(static_cast<int>(slot), img.rgb, img.width, img.height, f);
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
      // Progress while ffmpeg encodes: a line a second at most, and one when every frame is in.
      auto last = std::chrono::steady_clock::now();
      auto progress = [&](size_t sent, size_t total) {
        const auto now = std::chrono::steady_clock::now();
        if (a.quiet || (sent < total && now - last < std::chrono::seconds(1))) return;
        last = now;
        std::fprintf(stderr, "encoding %s: %zu of %zu frames%s\n", a.video.c_str(), sent, total,
                     sent == total ? " (ffmpeg is finishing the file)" : "");
      };
      io::writeVideo(a.video, files, animator->fps(), cancel, progress);
      if (!a.quiet)
        std::fprintf(stderr, "wrote %s (%zu frames at %s frames a second)\n", a.video.c_str(),
                     files.size(), sceneNumber(animator->fps()).c_str());
    }
  } catch (const io::Interrupted&) {
    std::fprintf(stderr, "raymarch: interrupted; the frames are in place, the %s was not written\n",
                 sheet && a.video.empty() ? "contact sheet" : "video");
    return interruptedStatus();
  }
  return nonFiniteStatus(a, nonFinite);
}

}  // namespace

int RenderCommand::runSequence() {
  Sequence sequence(*args_);
  return sequence.run();
}

}  // namespace rm::cli
