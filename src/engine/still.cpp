#include "engine/still.h"

#include <algorithm>

#include "engine/adaptive.h"

namespace rm {

void addRound(RenderStats& total, const RenderStats& round) {
  const double seconds = total.seconds + round.seconds;
  const double decompose = total.decomposeSeconds + round.decomposeSeconds;
  RayCounters counters = total.counters;
  counters.add(round.counters);
  total = round;
  total.seconds = seconds;
  total.decomposeSeconds = decompose;
  total.counters = counters;
}

namespace {

StillResult renderInRounds(Renderer& renderer, const RenderJob& job, FilmRegion& film,
                           const StillOptions& options, const RenderControl& control) {
  const SampleRange all = jobSamples(job);
  const int total = all.end - all.begin;
  StillResult out;
  while (out.samplesDone < total) {
    const int count = std::max(1, std::min(out.samplesDone, total - out.samplesDone));
    RenderJob round = job;
    round.samples = {all.begin + out.samplesDone, all.begin + out.samplesDone + count};
    FilmRegion part = filmFor(round);
    RenderControl c;
    c.cancel = control.cancel;
    const int before = out.samplesDone;
    if (control.progress)
      c.progress = [&](double f) { control.progress((before + f * count) / total); };
    const RenderStats r = renderer.render(round, part, c);
    film.merge(part);  // a cancelled round keeps the tasks it finished
    addRound(out.stats, r);
    if (r.cancelled) {
      out.cancelled = true;
      break;
    }
    out.samplesDone += count;
    if (out.samplesDone < total && options.roundDone) options.roundDone(out.samplesDone);
  }
  return out;
}

}  // namespace

void refuseTaskCheckpoint(const RenderJob& job) {
  if (adaptiveApplies(job))
    throw UnsupportedJob(
        "render.adaptive: adaptive sampling chooses its tasks round by round, which a task "
        "checkpoint cannot record or resume; render without the checkpoint (--no-checkpoint) or "
        "with render.adaptive: false");
}

bool progressiveByDefault(const CompiledScene& scene) {
  return scene.settings.integrator == Integrator::Path && scene.settings.spp > 1;
}

StillResult renderStill(Renderer& renderer, RenderJob job, FilmRegion& film,
                        const StillOptions& options, const RenderControl& control) {
  const bool resuming = !options.tasks.empty();
  if (adaptiveApplies(job)) {
    if (resuming || options.taskDone) refuseTaskCheckpoint(job);
    return renderAdaptive(renderer, job, film, options, control);
  }
  if (options.progressive && !resuming)
    return renderInRounds(renderer, job, film, options, control);
  RenderControl c = control;
  if (resuming) {
    std::vector<bool> done(options.tasks.size(), false);
    for (const auto& [task, taskFilm] : options.finished) {
      film.merge(taskFilm);
      done.at(static_cast<size_t>(task)) = true;
    }
    std::vector<int> original;  // the index in options.tasks of each task left
    job.tasks.clear();
    for (size_t i = 0; i < options.tasks.size(); ++i)
      if (!done[i]) {
        original.push_back(static_cast<int>(i));
        job.tasks.push_back(options.tasks[i]);
      }
    if (job.tasks.empty()) {
      StillResult out;
      out.nothingLeft = true;
      out.samplesDone = jobSamples(job).end - jobSamples(job).begin;
      return out;
    }
    if (options.taskDone)
      c.taskDone = [&options, original](int task, const FilmRegion& f) {
        options.taskDone(original[static_cast<size_t>(task)], f);
      };
  } else if (options.taskDone) {
    c.taskDone = options.taskDone;
  }
  StillResult out;
  out.stats = renderer.render(job, film, c);
  out.cancelled = out.stats.cancelled;
  if (!out.cancelled) out.samplesDone = jobSamples(job).end - jobSamples(job).begin;
  return out;
}

}  // namespace rm
