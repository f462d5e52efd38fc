#include "engine/sequence.h"

#include <algorithm>
#include <chrono>
#include <deque>
#include <future>
#include <stdexcept>

#include "engine/adaptive.h"
#include "engine/tasks.h"

namespace rm {
namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

struct Prepared {
  RenderJob job;
  Clock::time_point start, end;
  int costsFrom = -1;
  bool decomposed = false;  // false: to be split by the previous frame's measured costs
};

// Compiles one frame and, unless it is to be split by the previous frame's measured costs
// (byMeasured; that split needs the previous frame finished, and is quick), decomposes it.
Prepared prepare(const SequenceSpec& spec, int frame, int threads, bool byMeasured) {
  Prepared p;
  p.start = Clock::now();
  const double time = static_cast<double>(frame) / spec.fps;
  p.job = spec.base;
  p.job.scene = spec.sceneAt(frame, time);
  if (!p.job.scene)
    throw std::invalid_argument("sequence: no scene for frame " + std::to_string(frame));
  p.job.frame = frame;
  p.job.time = time;
  p.job.tasks.clear();
  validateJob(p.job);
  if (adaptiveApplies(p.job))
    throw UnsupportedJob(
        "render.adaptive: adaptive sampling is for stills; a frame sequence samples every pixel "
        "alike (--set render.adaptive=false)");
  schedule::DecomposeOptions d = p.job.decompose;
  d.threads = threads;
  const schedule::Rect region = jobRegion(p.job);
  if (!schedule::usesCostEstimates(d.strategy)) {
    p.job.tasks = schedule::decompose(region, d, {});
    p.costsFrom = -2;
    p.decomposed = true;
  } else if (!byMeasured) {
    // Counted, not timed: the estimate may run beside a render, whose load would skew timings.
    const SampleRange s = jobSamples(p.job);
    p.job.tasks = schedule::decompose(
        region, d, sampledCostEstimator(*p.job.scene, s.end - s.begin, 4, /*timed=*/false));
    p.costsFrom = -1;
    p.decomposed = true;
  }
  p.end = Clock::now();
  return p;
}

}  // namespace

std::vector<int> sequenceFrames(const SequenceSpec& spec) {
  if (!spec.frames.empty()) return spec.frames;
  if (spec.step < 1) throw std::invalid_argument("sequence: the frame step must be at least 1");
  std::vector<int> frames;
  for (int f = spec.first; f <= spec.last; f += spec.step) frames.push_back(f);
  return frames;
}

std::vector<int> framesLeft(const std::vector<int>& frames,
                            const std::function<bool(int frame)>& finished) {
  std::vector<int> left;
  for (int f : frames)
    if (!finished(f)) left.push_back(f);
  return left;
}

std::vector<FrameStats> renderSequence(
    Renderer& renderer, const SequenceSpec& spec,
    const std::function<void(const FrameStats&, const FilmRegion&)>& onFrame,
    const RenderControl& control) {
  if (!spec.sceneAt) throw std::invalid_argument("sequence: no sceneAt hook");
  if (!(spec.fps > 0.0)) throw std::invalid_argument("sequence: fps must be positive");
  const std::vector<int> frames = sequenceFrames(spec);
  const int n = static_cast<int>(frames.size());
  const int threads = renderer.threads();
  // Frames given to the renderer before the oldest is waited for.
  const int depth = spec.pipelined ? std::max(1, renderer.maxInFlight()) : 1;
  const Clock::time_point t0 = Clock::now();
  auto now = [&] { return seconds(t0, Clock::now()); };

  std::vector<FrameStats> out;
  std::vector<schedule::Task> measured;  // the latest finished frame's tasks, measured times
  int measuredFrame = -1;
  Clock::time_point renderStart{}, renderEnd{};  // the previous frame's render

  struct InFlight {
    FrameStats stats;
    std::unique_ptr<FilmRegion> film;
    std::unique_ptr<RenderControl> control;
    Clock::time_point submitted;
    std::unique_ptr<PendingRender> pending;  // last: destroyed (waited for) before film, control
  };
  std::deque<InFlight> inFlight;
  bool stopped = false;

  // Waits for the oldest frame in flight and delivers it (unless cancelled).
  auto finishOldest = [&] {
    InFlight f = std::move(inFlight.front());
    inFlight.pop_front();
    const double deliverStart = now();
    f.stats.render = f.pending->wait();
    f.pending.reset();
    renderStart = f.submitted;
    renderEnd = Clock::now();
    f.stats.finished = now();
    if (f.stats.render.cancelled || (control.cancel && control.cancel->load())) {
      stopped = true;
      return;
    }
    measured = measuredTasks(f.stats.render);
    measuredFrame = f.stats.frame;
    if (onFrame) onFrame(f.stats, *f.film);
    f.stats.delivered = now();
    // This frame's delivery against the render of the frame submitted after it (if any).
    if (!inFlight.empty())
      f.stats.deliverOverlapSeconds = std::max(
          0.0, f.stats.delivered - std::max(deliverStart, inFlight.front().stats.submitted));
    out.push_back(f.stats);
  };

  // Frame k is split by measured costs when some frame will have finished before it is submitted.
  auto launch = [&](int k) {
    return std::async(spec.pipelined ? std::launch::async : std::launch::deferred, prepare,
                      std::cref(spec), frames[k], threads, spec.reuseMeasuredCosts && k >= depth);
  };
  std::future<Prepared> next;
  if (n > 0) next = launch(0);
  for (int k = 0; k < n && !stopped; ++k) {
    const Clock::time_point waitStart = Clock::now();
    Prepared cur = next.get();
    double splitSeconds = 0.0;
    if (!cur.decomposed) {
      const Clock::time_point s0 = Clock::now();
      schedule::DecomposeOptions d = cur.job.decompose;
      d.threads = threads;
      cur.job.tasks =
          schedule::decompose(jobRegion(cur.job), d, schedule::estimatorFromMeasured(measured));
      cur.costsFrom = measuredFrame;
      splitSeconds = seconds(s0, Clock::now());
    }
    InFlight f;
    FrameStats& fs = f.stats;
    fs.frame = cur.job.frame;
    fs.time = cur.job.time;
    fs.costsFrom = cur.costsFrom;
    fs.prepareSeconds = seconds(cur.start, cur.end) + splitSeconds;
    fs.waitSeconds = spec.pipelined ? seconds(waitStart, Clock::now()) : 0.0;
    if (k > 0 && renderEnd > renderStart)
      fs.overlapSeconds =
          std::max(0.0, seconds(std::max(cur.start, renderStart), std::min(cur.end, renderEnd)));
    // The next frame is compiled (and, without measured costs, decomposed) while this renders.
    if (k + 1 < n && spec.pipelined) next = launch(k + 1);

    f.control = std::make_unique<RenderControl>();
    f.control->cancel = control.cancel;
    if (control.progress)
      f.control->progress = [&control, k, n](double p) { control.progress((k + p) / n); };
    f.film = std::make_unique<FilmRegion>(filmFor(cur.job));
    f.submitted = Clock::now();
    fs.submitted = now();
    fs.inFlight = static_cast<int>(inFlight.size()) + 1;
    f.pending = renderer.submit(cur.job, *f.film, *f.control);
    inFlight.push_back(std::move(f));
    while (!inFlight.empty() && !stopped &&
           (static_cast<int>(inFlight.size()) >= depth || k + 1 == n))
      finishOldest();
    if (k + 1 < n && !spec.pipelined) next = launch(k + 1);
  }
  // After a cancel: the frames still in flight stop and are dropped.
  while (!inFlight.empty()) {
    try {
      inFlight.front().pending->wait();
    } catch (...) {
      inFlight.clear();
      throw;
    }
    inFlight.pop_front();
  }
  return out;
}

}  // namespace rm
