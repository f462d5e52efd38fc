// Which frames to render and where each goes: frame specs ("0-99", "0-99:5", "1,5,10-20",
// "all"), chunks of a render farm's job array ("chunk:8") and printf-style output patterns
// ("frames/bulb_%04d.png").
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace rm::anim {

class FrameSpecError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The frames of a spec, in the order given, for an animation of `count` frames (0 .. count - 1).
// Items are separated by commas: N, A-B (A <= B), A-B:STEP (STEP >= 1), or "all". Throws
// FrameSpecError saying what is wrong: a bad number, a reversed range, a frame past the end, a
// frame listed twice.
std::vector<int> parseFrameSpec(const std::string& spec, int count);

// Chunks: "chunk:K" cuts the animation into chunks of K frames, numbered from 0; chunk i is frames
// [i K, (i + 1) K), the last one cut at the animation's end. A job array's task renders the chunk
// of its index (SLURM_ARRAY_TASK_ID, or --chunk).
//
// Whether a frame spec asks for a chunk (it starts with "chunk:").
bool isChunkSpec(const std::string& spec);
// K of "chunk:K" (at least 1). Throws FrameSpecError naming the spec ("--frames chunk:abc: ...").
int parseChunkSize(const std::string& spec);
// A chunk number, a whole number from 0 ("3"); nullopt for anything else.
std::optional<int> parseChunkIndex(const std::string& text);
// The chunk --chunk names. Throws FrameSpecError ("--chunk x: ...").
int chunkIndexFromOption(const std::string& text);
// The chunk index of a Slurm array task for `spec` (the --frames value, for messages): the value of
// SLURM_ARRAY_TASK_ID (taskId; null: not set). Task IDs are chunk numbers whatever the array's
// first ID, so that `--array=3,7` renders chunks 3 and 7. Throws FrameSpecError naming the
// variable when it is not set or not a chunk number.
int chunkIndexFromSlurm(const std::string& spec, const char* taskId);
// How many chunks of `size` frames an animation of `count` frames has (the last may be short).
int chunkCount(int size, int count);
// The frames of chunk `index` of `size` frames, in order, for an animation of `count` frames:
// empty for a chunk past the end.
std::vector<int> chunkFrames(int index, int size, int count);

// Whether a path holds a frame-number conversion (%d, %4d, %04d); "%%" is a literal percent.
bool hasFramePattern(const std::string& path);
// Throws FrameSpecError unless the path has exactly one %d-style conversion and no other.
void checkFramePattern(const std::string& path);
// The path for one frame: the conversion replaced by the frame number ("%%" by "%").
std::string framePath(const std::string& pattern, int frame);

}  // namespace rm::anim
