// A still image as the engine renders it for every driver (the command line, Python, the
// explorer): the job's samples in one pass, or in progressive rounds of samples ([0, 1), [1, 2),
// [2, 4), ...; each a whole-image job, added into one film) so that an interrupted render still
// holds the rounds it finished; resumed from tasks finished earlier (a checkpoint's); each task
// finished now reported (to a checkpoint); cancelled through the control.
#pragma once

#include <functional>
#include <utility>
#include <vector>

#include "engine/renderer.h"

namespace rm {

struct StillOptions {
  bool progressive = false;  // rounds of samples (see progressiveByDefault)
  // After each finished round but the last: the samples per pixel done so far.
  std::function<void(int samples)> roundDone;
  // Resuming: the job's whole task list and the films of the tasks finished before (by index in
  // it); only the others are rendered. Empty: the renderer plans the job's tasks.
  std::vector<schedule::Task> tasks;
  std::vector<std::pair<int, FilmRegion>> finished;
  // Each task finished now, by its index in `tasks`, with its film (from renderers that report
  // tasks one by one: RenderControl::taskDone).
  std::function<void(int task, const FilmRegion& film)> taskDone;
};

struct StillResult {
  RenderStats stats;    // of the whole still (the rounds' times and counters added up)
  int samplesDone = 0;  // samples per pixel of the finished rounds (all of them when not cancelled)
  bool cancelled = false;
  bool nothingLeft = false;  // resumed with every task finished: nothing was rendered
};

// Whether a scene renders in rounds unless the driver says otherwise: path tracing with more
// than one sample per pixel (its noise falls with every round, so a partial image is useful).
bool progressiveByDefault(const CompiledScene& scene);

// Throws UnsupportedJob, saying why, when the still of `job` cannot be recorded in or resumed from
// a checkpoint of tasks (adaptive sampling): what renderStill throws with options.tasks or
// options.taskDone, for a driver to ask before it writes a checkpoint.
void refuseTaskCheckpoint(const RenderJob& job);

// Adds a round's statistics to the whole still's: times and counters add up, the rest (tasks,
// backend, device) is the last round's.
void addRound(RenderStats& total, const RenderStats& round);

// Renders the still of `job` into `film` (which must hold the job's region). Progressive rounds
// and resuming exclude each other (a checkpoint records tasks of one pass): resuming wins.
// Adaptive sampling (render.adaptive, engine/adaptive.h) renders in rounds too, progressive or
// not; it cannot resume or report tasks (its rounds are tasks chosen as it goes, which a
// checkpoint of one pass cannot record): with options.tasks or options.taskDone it throws
// UnsupportedJob saying so. With fewer samples than its min_samples every pixel gets them all.
StillResult renderStill(Renderer& renderer, RenderJob job, FilmRegion& film,
                        const StillOptions& options, const RenderControl& control = {});

}  // namespace rm
