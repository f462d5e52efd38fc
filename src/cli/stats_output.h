// The command line's report of a render: the statistics as text (--stats) and JSON (--stats-json).
#pragma once

#include <string>

#include "cluster/cluster_render.h"
#include "engine/sequence.h"
#include "engine/stats.h"
#include "render/compiled_scene.h"

namespace rm::cli {

// io::statsJson, with a cluster render's per-rank figures (ranks; empty: a single process).
std::string statsJson(const RenderStats& stats, const CompiledScene& scene,
                      const std::vector<cluster::RankStats>& ranks = {});
void printRankStats(const std::vector<cluster::RankStats>& ranks);
// One compact JSON line for a frame of a sequence: the frame's number, time and pipeline figures
// (prepare, overlap, wait, whose costs split it) and the fields of statsJson.
std::string frameStatsJsonLine(const FrameStats& frame, const CompiledScene& scene);
void printStats(const RenderStats& stats, const CompiledScene& scene);

}  // namespace rm::cli
