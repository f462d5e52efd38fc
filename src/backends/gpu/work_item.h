// The GPU renderer's unit of work, shared by the CUDA kernels and the CPU emulation of the device
// (host_runtime.cpp): a work item is one 8 x 4 cell of an image-aligned grid (clipped to its task),
// rendered by one warp of 32 threads, one pixel each. A cell holds exactly two of the cone
// pre-pass's 4 x 4 blocks (render/sample.h, stage 2), so lanes 0 and 1 compute the two blocks'
// start distances and the warp shares them; then every lane runs the per-pixel pipeline call
// (render/pixel.h) for its pixel. Both backends run these functions, so the GPU path has no stage
// of its own.
#pragma once

#include <stdint.h>

#include "render/pixel.h"

namespace rm::gpu {

constexpr int kItemWidth = 8, kItemHeight = 4;  // one warp
constexpr int kItemLanes = kItemWidth * kItemHeight;
static_assert(kItemWidth == 2 * kConeBlock && kItemHeight == kConeBlock,
              "a work item holds two cone blocks side by side");

struct WorkItem {
  int32_t x0, y0, x1, y1;  // the pixels, in image coordinates, inside one 8 x 4 grid cell
  int32_t task;            // the task (sub-domain) it belongs to
};

// The cell's top-left pixel.
RM_HD inline int itemCellX(const WorkItem& it) { return it.x0 / kItemWidth * kItemWidth; }
RM_HD inline int itemCellY(const WorkItem& it) { return it.y0 / kItemHeight * kItemHeight; }

// The pixel of lane `lane` (0..31), and whether it is inside the item.
RM_HD inline bool itemPixel(const WorkItem& it, int lane, int& x, int& y) {
  x = itemCellX(it) + lane % kItemWidth;
  y = itemCellY(it) + lane / kItemWidth;
  return x >= it.x0 && x < it.x1 && y >= it.y0 && y < it.y1;
}

// Which of the cell's two cone blocks lane `lane`'s pixel is in.
RM_HD inline int itemConeOf(int lane) { return (lane % kItemWidth) / kConeBlock; }

// The start distance of cone block `cone` (0: left, 1: right) of the item's cell; 0 (and nothing
// evaluated) when no pixel of the item lies in that block.
RM_HD inline float itemConeStart(const CompiledScene& scene, const WorkItem& it, int cone,
                                 uint64_t& evals) {
  const int bx = itemCellX(it) + cone * kConeBlock;
  if (bx + kConeBlock <= it.x0 || bx >= it.x1) return 0.0f;
  return blockStart(scene, bx, itemCellY(it), evals);
}

// Index of pixel (x, y) in a film of the rectangle whose top-left pixel is (rx0, ry0) and whose
// rows are `pitch` pixels apart.
RM_HD inline size_t filmIndex(int x, int y, int rx0, int ry0, int pitch) {
  return static_cast<size_t>(y - ry0) * static_cast<size_t>(pitch) + static_cast<size_t>(x - rx0);
}

// Where a lane writes: the film of the job's region (and its pass film, or null), row pitch.
struct ItemFilm {
  FilmPixel* film;
  PassPixel* passes;
  int rx0, ry0, pitch;
};

// One lane's work once the cone starts are known: its pixel's samples [begin, end), written (not
// added) to its place in the film (and the pass film, where there is one).
RM_HD inline void renderItemLane(const CompiledScene& scene, const WorkItem& it, int lane,
                                 float start, int begin, int end, const ItemFilm& out,
                                 RayCounters& counters) {
  int x, y;
  if (!itemPixel(it, lane, x, y)) return;
  const size_t at = filmIndex(x, y, out.rx0, out.ry0, out.pitch);
  FilmPixel px = emptyFilmPixel();
  if (out.passes) {
    PassPixel pp = emptyPassPixel();
    renderPixelFrom(scene, x, y, begin, end, start, px, counters, &pp);
    out.passes[at] = pp;
  } else {
    renderPixelFrom(scene, x, y, begin, end, start, px, counters);
  }
  out.film[at] = px;
}

}  // namespace rm::gpu
