#include "engine/job.h"

#include <stdexcept>
#include <string>
#include <utility>

#include "engine/stats.h"

namespace rm {
RenderJob wholeImageJob(std::shared_ptr<const CompiledScene> scene,
                        const schedule::DecomposeOptions& decompose) {
  RenderJob job;
  job.scene = std::move(scene);
  job.decompose = decompose;
  return job;
}

schedule::Rect jobRegion(const RenderJob& job) {
  if (job.region.width() > 0 && job.region.height() > 0) return job.region;
  return {0, 0, job.scene->settings.width, job.scene->settings.height};
}

SampleRange jobSamples(const RenderJob& job) {
  return {job.samples.begin, job.samples.end < 0 ? job.scene->settings.spp : job.samples.end};
}

void validateJob(const RenderJob& job) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("render job: " + what); };
  if (!job.scene) fail("no scene");
  const RenderSettings& s = job.scene->settings;
  if (s.width < 1 || s.height < 1) fail("the image size must be at least 1x1");
  const schedule::Rect region = jobRegion(job);
  if (region.x0 < 0 || region.y0 < 0 || region.x1 > s.width || region.y1 > s.height)
    fail("the region " + schedule::describe(region) + " lies outside the " +
         std::to_string(s.width) + "x" + std::to_string(s.height) + " image");
  for (const schedule::Task& t : job.tasks)
    if (t.rect.x0 < region.x0 || t.rect.y0 < region.y0 || t.rect.x1 > region.x1 ||
        t.rect.y1 > region.y1 || t.rect.width() < 1 || t.rect.height() < 1)
      fail("the task " + schedule::describe(t.rect) + " is empty or outside the region " +
           schedule::describe(region));
  const SampleRange r = jobSamples(job);
  if (r.begin < 0 || r.end <= r.begin || r.end > s.spp)
    fail("the sample range [" + std::to_string(r.begin) + ", " + std::to_string(r.end) +
         ") is empty or outside the scene's " + std::to_string(s.spp) + " samples per pixel");
}

void validateJob(const RenderJob& job, const FilmRegion& film) {
  validateJob(job);
  if (film.imageWidth() != job.scene->settings.width ||
      film.imageHeight() != job.scene->settings.height || !film.contains(jobRegion(job)))
    throw std::invalid_argument("render job: the film of " + schedule::describe(film.rect()) +
                                " does not hold the job's region " +
                                schedule::describe(jobRegion(job)));
}

FilmRegion filmFor(const RenderJob& job) {
  FilmRegion film(job.scene->settings.width, job.scene->settings.height, jobRegion(job));
  if (job.scene->settings.passes) film.enablePasses();
  return film;
}

std::vector<schedule::Task> measuredTasks(const RenderStats& stats) {
  std::vector<schedule::Task> out;
  out.reserve(stats.tasks.size());
  for (const TaskRecord& t : stats.tasks)
    if (t.done) out.push_back({t.rect, t.end - t.start});
  return out;
}

}  // namespace rm
