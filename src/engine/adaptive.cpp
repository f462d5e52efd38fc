#include "engine/adaptive.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace rm {

AdaptiveBlocks::AdaptiveBlocks(const schedule::Rect& r) : region(r) {
  constexpr int k = kSize;
  x0 = r.x0 / k * k;
  y0 = r.y0 / k * k;
  columns = (r.x1 - x0 + k - 1) / k;
  rows = (r.y1 - y0 + k - 1) / k;
  active.assign(static_cast<size_t>(columns) * static_cast<size_t>(rows), 1);
}

schedule::Rect AdaptiveBlocks::block(int column, int row) const {
  const int bx = x0 + column * kSize, by = y0 + row * kSize;
  return {std::max(bx, region.x0), std::max(by, region.y0), std::min(bx + kSize, region.x1),
          std::min(by + kSize, region.y1)};
}

int AdaptiveBlocks::activeCount() const {
  return static_cast<int>(std::count(active.begin(), active.end(), 1));
}

bool adaptiveApplies(const RenderJob& job) {
  const RenderSettings& s = job.scene->settings;
  const SampleRange r = jobSamples(job);
  return s.adaptive != 0 && r.end - r.begin >= std::max(2, s.adaptiveMinSamples);
}

namespace {

// A mean colour channel as a display sees it, roughly: exposed, then compressed into [0, 1).
double displayed(double sum, float weight, float exposure) {
  const double x = std::max(0.0, sum / static_cast<double>(weight) * exposure);
  return x / (1.0 + x);
}

}  // namespace

double pixelError(const FilmPixel& first, const FilmPixel& second, float exposure) {
  if (!(first.weight > 0.0f) || !(second.weight > 0.0f)) return 0.0;
  double difference = 0.0, mean = 0.0;
  for (int c = 0; c < 3; ++c) {
    const double a = displayed(first.color[c], first.weight, exposure);
    const double b = displayed(second.color[c], second.weight, exposure);
    difference += std::fabs(a - b);
    mean += 0.5 * (a + b);
  }
  // |mean of all - mean of one half| is half the halves' difference; the floor keeps black
  // pixels (where both halves agree) from dividing by zero.
  return 0.5 * difference / std::sqrt(mean + 1e-4);
}

void retireConverged(AdaptiveBlocks& blocks, const FilmRegion& first, const FilmRegion& second,
                     float exposure, float noise) {
  for (int row = 0; row < blocks.rows; ++row)
    for (int column = 0; column < blocks.columns; ++column) {
      char& on = blocks.active[static_cast<size_t>(row) * blocks.columns + column];
      if (!on) continue;
      const schedule::Rect b = blocks.block(column, row);
      double sum = 0.0;
      for (int y = b.y0; y < b.y1; ++y)
        for (int x = b.x0; x < b.x1; ++x)
          sum += pixelError(first.at(x, y), second.at(x, y), exposure);
      if (sum / static_cast<double>(b.area()) < static_cast<double>(noise)) on = 0;
    }
}

std::vector<schedule::Task> activeTasks(const AdaptiveBlocks& blocks) {
  constexpr int kLongestRun = 8;  // blocks: long runs would leave few tasks for many workers
  std::vector<schedule::Task> out;
  for (int row = 0; row < blocks.rows; ++row)
    for (int column = 0; column < blocks.columns;) {
      const size_t i = static_cast<size_t>(row) * blocks.columns + column;
      if (!blocks.active[i]) {
        ++column;
        continue;
      }
      int end = column + 1;
      while (end < blocks.columns && end - column < kLongestRun && blocks.active[i + end - column])
        ++end;
      schedule::Rect r = blocks.block(column, row);
      r.x1 = blocks.block(end - 1, row).x1;
      out.push_back({r, static_cast<double>(r.area())});
      column = end;
    }
  return out;
}

namespace {

int64_t activePixels(const AdaptiveBlocks& blocks) {
  int64_t n = 0;
  for (int row = 0; row < blocks.rows; ++row)
    for (int column = 0; column < blocks.columns; ++column)
      if (blocks.active[static_cast<size_t>(row) * blocks.columns + column])
        n += blocks.block(column, row).area();
  return n;
}

// The rounds of one adaptive still, each a job into a film of its own, and the progress over all
// of them: pixel samples done over the most the session may still render.
struct Session {
  Renderer& renderer;
  const RenderJob& job;
  const RenderControl& control;
  StillResult out;
  double workDone = 0.0, workBound = 1.0;

  // Samples [begin, end) of `tasks` (empty: the job's own) into `part`, a new film; false when
  // cancelled (`part` then holds the tasks that finished).
  bool render(int begin, int end, std::vector<schedule::Task> tasks, int64_t pixels,
              FilmRegion& part) {
    RenderJob round = job;
    round.samples = {begin, end};
    if (!tasks.empty()) round.tasks = std::move(tasks);
    part = filmFor(round);
    RenderControl c;
    c.cancel = control.cancel;
    const double work = static_cast<double>(pixels) * (end - begin);
    const double before = workDone, bound = workBound;
    if (control.progress)
      c.progress = [this, work, before, bound](double f) {
        control.progress(std::min(1.0, (before + f * work) / bound));
      };
    const RenderStats r = renderer.render(round, part, c);
    addRound(out.stats, r);
    workDone += work;
    out.cancelled = r.cancelled;
    return !r.cancelled;
  }
};

AdaptiveSummary summaryOf(const FilmRegion& film, int rounds, float noise) {
  AdaptiveSummary s;
  s.rounds = rounds;
  s.noise = noise;
  s.fewest = std::numeric_limits<int>::max();
  double sum = 0.0;
  const schedule::Rect& r = film.rect();
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) {
      const int w = static_cast<int>(film.at(x, y).weight);
      sum += w;
      s.fewest = std::min(s.fewest, w);
      s.most = std::max(s.most, w);
    }
  s.meanSamples = r.area() > 0 ? sum / static_cast<double>(r.area()) : 0.0;
  if (r.area() == 0) s.fewest = 0;
  return s;
}

}  // namespace

StillResult renderAdaptive(Renderer& renderer, const RenderJob& job, FilmRegion& film,
                           const StillOptions& options, const RenderControl& control) {
  const RenderSettings& s = job.scene->settings;
  const SampleRange all = jobSamples(job);
  const int total = all.end - all.begin, first = std::max(2, s.adaptiveMinSamples);
  AdaptiveBlocks blocks(jobRegion(job));
  Session session{renderer, job, control, {}};
  const int64_t pixels = blocks.region.area();
  session.workBound = static_cast<double>(pixels) * total;
  // The first samples as two halves, whose difference is the first error estimate.
  FilmRegion sum, half;
  bool ok = session.render(all.begin, all.begin + first / 2, {}, pixels, sum) &&
            session.render(all.begin + first / 2, all.begin + first, {}, pixels, half);
  if (ok) retireConverged(blocks, sum, half, s.exposure, s.adaptiveNoise);
  if (half.width() > 0) sum.merge(half);
  int n = first, rounds = ok ? 1 : 0;
  while (ok && n < total && blocks.activeCount() > 0) {
    if (options.roundDone) options.roundDone(n);
    const int count = std::min(n, total - n);
    const int64_t active = activePixels(blocks);
    session.workBound = session.workDone + static_cast<double>(active) * (total - n);
    FilmRegion part;
    ok = session.render(all.begin + n, all.begin + n + count, activeTasks(blocks), active, part);
    // Only a round of as many samples as before is an independent estimate of the same error;
    // a shorter one is the last anyway.
    if (ok && count == n) retireConverged(blocks, sum, part, s.exposure, s.adaptiveNoise);
    sum.merge(part);
    if (!ok) break;
    n += count;
    ++rounds;
  }
  film.merge(sum);
  StillResult out = std::move(session.out);
  out.samplesDone = out.cancelled ? (rounds > 0 ? n : 0) : total;
  out.stats.adaptive = summaryOf(sum, rounds, s.adaptiveNoise);
  return out;
}

}  // namespace rm
