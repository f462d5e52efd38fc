// The one interface every backend implements: render a job's tasks into a film and report what
// was measured. Implementations: the CPU scalar and packet renderers (src/backends/cpu); others
// plug in the same way (src/backends/backends.h makes them by name). Drivers never call a
// backend's own functions.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "engine/film.h"
#include "engine/job.h"
#include "engine/stats.h"

namespace rm {

struct RenderControl {
  // Called now and then, from one thread at a time, with the fraction of the job done.
  std::function<void(double)> progress;
  // When it becomes true the renderer takes no more tasks and returns (stats.cancelled).
  const std::atomic<bool>* cancel = nullptr;
  // Called with each finished task (its index in the job's task list) and its film, by renderers
  // that render tasks apart (the cluster's ranks); a checkpoint records them.
  std::function<void(int task, const FilmRegion& film)> taskDone;
};

// A render started by Renderer::submit(): wait() finishes it (the film is complete when it
// returns) and gives its statistics. Destroying it without wait() waits and discards the result.
class PendingRender {
 public:
  virtual ~PendingRender() = default;
  virtual RenderStats wait() = 0;
};

class Renderer {
 public:
  virtual ~Renderer() = default;
  // The backend's name, as --backend takes it.
  virtual const char* name() const = 0;
  // The workers it renders with.
  virtual int threads() const = 0;
  // Why this renderer cannot render `job` into `film`, as a sentence for the user (what to do
  // instead included), or nothing. The one place where a backend states a limit of its own: every
  // renderer's render() asks it through checkJob(), and drivers only format the answer.
  virtual std::optional<std::string> refuses(const RenderJob& job, const FilmRegion& film) const;

  // Renders the job (its tasks, or its region decomposed, see planTasks) and adds the samples to
  // `film`, which must hold the job's region.
  virtual RenderStats render(const RenderJob& job, FilmRegion& film,
                             const RenderControl& control = {}) = 0;

  // Asynchronous rendering, for pipelines of frames: submit() starts a job and returns at once
  // where the backend renders on its own (a GPU), so that the caller can prepare the next job or
  // deliver the previous one meanwhile; `film` must outlive the wait() (`control` is copied). At
  // most maxInFlight() jobs may be submitted and not yet waited for. The default renders in
  // submit().
  virtual int maxInFlight() const { return 1; }
  virtual std::unique_ptr<PendingRender> submit(const RenderJob& job, FilmRegion& film,
                                                const RenderControl& control = {});
};

// A job that the renderer cannot render (Renderer::refuses): "<backend>: <reason>".
class UnsupportedJob : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// validateJob(job, film), then the renderer's refuses(): throws UnsupportedJob with its reason.
// Every renderer calls it before any work.
void checkJob(const Renderer& renderer, const RenderJob& job, const FilmRegion& film);

}  // namespace rm
