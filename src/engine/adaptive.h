// Adaptive sampling of a still (render.adaptive): samples go to the pixels whose noise estimate is
// high. Every pixel gets the scene's min_samples first, as two independent halves; then rounds
// double the samples ([n, 2n)) of the 8x8 blocks whose estimated error is still above the noise
// target, up to the scene's spp. A block's error comes from two independent estimates of its
// pixels (the first n samples and the next n, Dammertz et al. 2010, "A hierarchical automatic
// stopping condition for Monte Carlo global illumination"). The decisions are made here, from the
// merged films only, so they are the same for a seed on every backend, thread count and
// decomposition (a renderer only ever renders whole sample ranges of the tasks it is given).
#pragma once

#include <vector>

#include "engine/film.h"
#include "engine/still.h"
#include "schedule/decomposition.h"

namespace rm {

// The blocks adaptive sampling decides for: 8x8 pixels aligned to the image (not to the region or
// the user's decomposition), clipped to the region.
struct AdaptiveBlocks {
  static constexpr int kSize = 8;
  schedule::Rect region{0, 0, 0, 0};
  int x0 = 0, y0 = 0;  // the top-left block's corner (a multiple of kSize, at most the region's)
  int columns = 0, rows = 0;
  std::vector<char> active;  // by row, then column

  explicit AdaptiveBlocks(const schedule::Rect& r);
  schedule::Rect block(int column, int row) const;
  int activeCount() const;
};

// Whether the still of `job` samples adaptively: render.adaptive on and at least min_samples of
// samples to render (below that there is nothing to adapt, and every pixel gets them all).
bool adaptiveApplies(const RenderJob& job);

// The estimated relative error of a pixel's mean from two films of the same number of its samples
// (`first` and `second`, disjoint): the difference of their means, display-scaled (exposure, then
// x / (1 + x) so that highlights a tone map flattens do not dominate), over the square root of
// the mean (noise a viewer sees falls with brightness).
double pixelError(const FilmPixel& first, const FilmPixel& second, float exposure);

// Switches off each active block whose mean pixel error between `first` and `second` (films of
// the same samples per pixel of the active blocks) is below `noise`.
void retireConverged(AdaptiveBlocks& blocks, const FilmRegion& first, const FilmRegion& second,
                     float exposure, float noise);

// The active blocks as tasks: runs of up to 8 neighbouring blocks of a row.
std::vector<schedule::Task> activeTasks(const AdaptiveBlocks& blocks);

// renderStill's adaptive session (adaptiveApplies(job) is true; no tasks to resume).
StillResult renderAdaptive(Renderer& renderer, const RenderJob& job, FilmRegion& film,
                           const StillOptions& options, const RenderControl& control);

}  // namespace rm
