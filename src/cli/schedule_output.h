// What the CLI shows of a render's decomposition: the sub-domain borders over the image (the
// 2016 RAYMARCHING proposal's Figure 7), each task's time, estimate and worker as CSV (the data of
// its Figure 6), and a timeline of the workers.
#pragma once

#include <string>
#include <vector>

#include "engine/stats.h"

namespace rm::cli {

// Draws each task's border (1 pixel, inside the task) into interleaved display RGB.
void drawSplits(std::vector<float>& rgb, int width, int height,
                const std::vector<TaskRecord>& tasks);

// task,x0,y0,x1,y1,pixels,estimate,seconds,start,end,worker,evaluations
std::string taskTimesCsv(const std::vector<TaskRecord>& tasks);

// The names of a timeline's rows, a row per worker: "thread N" for the CPU renderers, "gpu" for
// the hybrid renderer's GPU row and a one-stream CUDA render, "stream N" for CUDA streams, "rank N"
// for the ranks of a cluster (`ranks`).
std::vector<std::string> timelineRowNames(const RenderStats& stats, bool ranks);

// A Gantt chart: one row per worker (the task's `worker`, named by `rows`), one box per task
// (neighbours in alternate shades), time to the right along an axis in seconds, a caption and a
// legend under it. Returns interleaved RGB of width x height.
std::vector<float> timelineImage(const std::vector<TaskRecord>& tasks,
                                 const std::vector<std::string>& rows, int width, int height);

}  // namespace rm::cli
