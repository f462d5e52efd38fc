#include "cli/frame_selection.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "anim/frames.h"
#include "cli/exit_codes.h"

namespace rm::cli {
namespace {

std::string frameRange(const std::vector<int>& frames) {
  return frames.size() == 1
             ? "frame " + std::to_string(frames.front())
             : "frames " + std::to_string(frames.front()) + "-" + std::to_string(frames.back());
}

}  // namespace

std::vector<int> framesToRender(const std::string& spec, const std::string& chunk, int count,
                                const std::string& output, bool quiet) {
  try {
    if (!anim::isChunkSpec(spec)) {
      if (!chunk.empty())
        throw UsageError("--chunk " + chunk +
                         " is for --frames chunk:K (a chunk of K frames); --frames " + spec +
                         " names its frames itself");
      return anim::parseFrameSpec(spec, count);
    }
    const int size = anim::parseChunkSize(spec);
    if (!anim::hasFramePattern(output))
      throw UsageError("-o " + output + ": --frames " + spec +
                       " needs a file name pattern with the frame number, e.g. "
                       "frames/bulb_%04d.png (every chunk writes its own frames)");
    anim::checkFramePattern(output);
    int index = 0;
    std::string from;
    if (!chunk.empty()) {
      index = anim::chunkIndexFromOption(chunk);
      from = "--chunk " + chunk;
    } else {
      index = anim::chunkIndexFromSlurm(spec, std::getenv("SLURM_ARRAY_TASK_ID"));
      from = "SLURM_ARRAY_TASK_ID " + std::to_string(index);
      // Task IDs are chunk numbers: an array that starts above 0 leaves the first chunks out.
      const char* minText = std::getenv("SLURM_ARRAY_TASK_MIN");
      const std::optional<int> first = minText ? anim::parseChunkIndex(minText) : std::nullopt;
      if (first && *first > 0 && !quiet) {
        const int missed = std::min(*first, anim::chunkCount(size, count));  // chunks 0 .. missed-1
        std::string chunks = missed == 1 ? "chunk 0" : "chunks 0-";
        if (missed > 1) chunks += std::to_string(missed - 1);
        std::vector<int> frames;  // of the chunks missed: their first and last
        frames.push_back(0);
        frames.push_back(static_cast<int>(std::min<int64_t>(int64_t{missed} * size, count)) - 1);
        if (frames.back() == 0) frames.pop_back();
        std::fprintf(stderr,
                     "raymarch: note: this job array's task IDs start at %d "
                     "(SLURM_ARRAY_TASK_MIN) and each task renders the chunk of its ID, so no "
                     "task of it renders %s (%s); an array numbered from 1 needs "
                     "--chunk $((SLURM_ARRAY_TASK_ID - 1))\n",
                     *first, chunks.c_str(), frameRange(frames).c_str());
      }
    }
    const std::vector<int> frames = anim::chunkFrames(index, size, count);
    const int chunks = anim::chunkCount(size, count);
    if (!quiet) {
      if (frames.empty())
        std::fprintf(stderr,
                     "raymarch: --frames %s: chunk %d (%s): the animation's %d frames make %d "
                     "chunk%s (0-%d), so this chunk is past its end; nothing to render\n",
                     spec.c_str(), index, from.c_str(), count, chunks, chunks == 1 ? "" : "s",
                     chunks - 1);
      else
        std::fprintf(stderr, "raymarch: --frames %s: chunk %d of chunks 0-%d (%s): %s\n",
                     spec.c_str(), index, chunks - 1, from.c_str(), frameRange(frames).c_str());
    }
    return frames;
  } catch (const anim::FrameSpecError& e) {
    throw UsageError(e.what());
  }
}

}  // namespace rm::cli
