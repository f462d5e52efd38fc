// The messages of a cluster render, as bytes: rank 0's queue sends tasks (a rectangle of the
// image), workers send back the task's film with the task's counters and times, or an error.
// Decoding checks every size, so a malformed message is an error, never a bad read.
//
// A film travels packed, losslessly: each of FilmPixel's fields is a column coded in the
// smallest form that gives back its exact bits (one value for the whole task, bytes or 16-bit
// integers for counts, floats for sums that are exact in float, else the field's own type), and
// the auxiliary fields (steps, depth, normal, iterations and the sample they are from) are left
// out of jobs whose outputs do not use them (a PNG), whose workers also collapse each pixel's
// samples to the mean a PNG shows (FilmRegion::collapseSamples). A pixel for a PNG is then at most
// 16 bytes at any sample count (13 where coverage is 0 or 1 everywhere, less where the sky is one
// colour) rather than FilmPixel's 64.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "assets/texture_store.h"
#include "engine/film.h"
#include "engine/job.h"
#include "render/counters.h"
#include "schedule/decomposition.h"

namespace rm::cluster {

enum Tag : int {
  kTagTask = 1,          // queue -> worker: render this task
  kTagStop = 2,          // queue -> worker: no more tasks
  kTagResult = 3,        // worker -> queue: a task's film
  kTagError = 4,         // worker -> queue: the worker failed (text)
  kTagHeartbeat = 5,     // worker -> queue: still here (every kHeartbeatSeconds while serving)
  kTagJob = 6,           // queue -> worker: the scene and samples of the tasks that follow
  kTagFrame = 7,         // queue -> worker: render and write this whole frame (frame-parallel)
  kTagFrameDone = 8,     // worker -> queue: the frame is written (its report)
  kTagAbandon = 9,       // queue -> worker: the job ended early (a signal, a rank failed)
  kTagInterrupted = 10,  // worker -> queue: a signal stopped this rank (its task was dropped)
};

constexpr double kHeartbeatSeconds = 1.0;

// A job as the workers need it: its compiled scene (the plain bytes every backend reads), the
// samples to render and the tile size a worker splits each task into for its threads, and the
// texels of the scene's assets that the receiving rank does not have yet (rank 0 sends each asset
// to a rank once, assets/texture_store.h; a worker keeps them by content id for the later jobs).
// Decoding keeps the texels and binds the scene to this rank's copies (engine/assets.h): an
// asset neither sent nor kept is an error.
struct JobMessage {
  int32_t job = 0;
  SampleRange samples;
  int32_t tileSize = 16;
  bool auxiliary = true;  // results carry the whole film (see above; false: for a PNG)
  bool passes = false;    // results carry the pass film (render.passes)
  std::shared_ptr<const CompiledScene> scene;
  std::vector<std::shared_ptr<const assets::Texels>> texels;
};

struct TaskMessage {
  int32_t job = 0;
  int32_t id = 0;  // index in the job's task list
  schedule::Rect rect{0, 0, 0, 0};
  double estimate = 0.0;
};

struct ResultHead {
  int32_t job = 0;
  int32_t id = 0;
  double start = 0.0, end = 0.0;  // seconds on the worker, from its first task's arrival
  RayCounters counters{};
  schedule::Rect rect{0, 0, 0, 0};  // the task's
};

struct ResultMessage {
  int32_t job = 0;
  int32_t id = 0;
  double start = 0.0, end = 0.0;
  RayCounters counters{};
  FilmRegion film;  // the task's rectangle
};

// The most one message carries (MPI counts bytes in an int).
constexpr uint64_t kMaxMessageBytes = 0x7fffffff;

// What the protocol cannot send of a job's scene (its assets too large for one message), or
// nothing.
std::optional<std::string> protocolRefuses(const CompiledScene& scene);

std::vector<uint8_t> encodeJob(const JobMessage& j);
// Throws ClusterError when the bytes are not a job (a rank of another build sends another size).
JobMessage decodeJob(const std::vector<uint8_t>& bytes);

// Frame-parallel sequences: a whole frame for one rank, which renders it and writes its file.
struct FrameMessage {
  int32_t frame = 0;
  double time = 0.0;
  std::shared_ptr<const CompiledScene> scene;
  std::vector<std::shared_ptr<const assets::Texels>> texels;  // as JobMessage's
};
// What the rank says when the frame is written: free text (its statistics line) and the count of
// non-finite samples.
struct FrameReport {
  int32_t frame = 0;
  int32_t rank = 0;
  uint64_t nonFinite = 0;
  std::string text;
};
std::vector<uint8_t> encodeFrame(const FrameMessage& f);
FrameMessage decodeFrame(const std::vector<uint8_t>& bytes);
std::vector<uint8_t> encodeFrameReport(const FrameReport& r);
FrameReport decodeFrameReport(const std::vector<uint8_t>& bytes);

std::vector<uint8_t> encodeTask(const TaskMessage& t);
// Throws ClusterError when the bytes are not a task.
TaskMessage decodeTask(const std::vector<uint8_t>& bytes);

// auxiliary: false leaves the auxiliary fields out (they decode as an empty pixel's). A film with
// passes carries its pass film too, packed the same way.
std::vector<uint8_t> encodeResult(const ResultMessage& r, bool auxiliary = true);
// The head of a result for an image of imageWidth x imageHeight; throws ClusterError when the
// bytes are not a result (every column's size is checked), or its rectangle is not inside the
// image.
ResultHead decodeResultHead(const std::vector<uint8_t>& bytes, int imageWidth, int imageHeight);
// Adds a result's pixels into `film` (FilmRegion::merge), which must contain its rectangle, with
// no film of its own in between. Throws like decodeResultHead.
ResultHead mergeResult(const std::vector<uint8_t>& bytes, FilmRegion& film);
// The result with its film rebuilt.
ResultMessage decodeResult(const std::vector<uint8_t>& bytes, int imageWidth, int imageHeight);

}  // namespace rm::cluster
