// Rendering across the ranks of a cluster (the 2016 RAYMARCHING proposal's sub-domains over MPI):
// rank 0 keeps a dynamic task queue on a thread of its own, tasks from the job's decomposition
// (the proposal's recursive split, guided largest-first, uniform or tiles), a few in flight per
// rank to hide the network's latency; every rank (rank 0 too) renders the tasks it is sent with
// its local renderer and sends back the task's film, which rank 0 merges exactly into the image
// (FilmRegion::merge), so the image has the bytes of a single-process render. ClusterRenderer
// wraps it as one more Renderer, so stills and the sequence driver use it unchanged.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cluster/protocol.h"
#include "cluster/transport.h"
#include "engine/renderer.h"

namespace rm::cluster {

struct ClusterOptions {
  int inFlight = 3;              // tasks sent ahead to each rank
  double timeoutSeconds = 60.0;  // a rank with work that sends nothing for this long is lost
  bool rankZeroRenders = true;   // rank 0 renders tasks too (besides keeping the queue)
  int workerTile = 16;           // a worker splits each task into tiles of this size
  // Results carry the whole film (sums and the auxiliary fields: steps, depth, normal,
  // iterations). false, for outputs that show only colour and alpha (a PNG): each pixel travels
  // as its mean colour and coverage, <= 16 bytes at any sample count, and the PNG is the same;
  // the film then no longer adds up with other samples of its pixels (so a job of some of the
  // scene's samples, a round of adaptive sampling, travels uncollapsed).
  bool auxiliary = true;
};

struct RankStats {
  int rank = 0;
  std::string host;
  int tasks = 0;
  double busySeconds = 0.0;  // rendering its tasks
  // Rank 0's view: what the rank sent to the queue and what the queue sent it.
  uint64_t bytesSent = 0, messagesSent = 0, bytesReceived = 0, messagesReceived = 0;
};

struct ClusterStats {
  RenderStats render;  // tasks with worker = rank, the counters of every rank
  std::vector<RankStats> ranks;
};

// On rank 0: renders `job` across the cluster into `film` (which holds the job's region). Throws
// ClusterError naming the rank and host when a rank fails or stops answering (after
// options.timeoutSeconds). The other ranks keep serving (stopWorkers ends them).
ClusterStats renderOnCluster(Transport& t, Renderer& local, const RenderJob& job, FilmRegion& film,
                             const ClusterOptions& options, const RenderControl& control = {});

// On every other rank: renders the tasks rank 0 sends, each as a job for the task's rectangle
// with its job's scene and samples (split into tiles for the local threads), until rank 0 says
// stop. Returns false when rank 0 sent nothing for timeoutSeconds (it is gone).
// frames: renders and writes a whole frame (frame-parallel sequences), returning its report;
// without it, a frame message is an error.
using FrameHandler = std::function<FrameReport(const FrameMessage&)>;
bool serveTasks(Transport& t, Renderer& local, double timeoutSeconds,
                const std::atomic<bool>* cancel = nullptr, const FrameHandler& frames = {});

// On rank 0: a frame-parallel sequence. Deals `frames` to every rank (`inFlight` each, rank 0's
// own `local` handler on a thread of its own), prepare(frame) making each frame's message (on
// this thread, in order); onDone(report) on this thread as each frame is written. Throws
// ClusterError naming the rank when one fails or stops answering; stops when `cancel` is set.
void dealFrames(Transport& t, const std::vector<int>& frames,
                const std::function<FrameMessage(int)>& prepare, Renderer& local,
                const FrameHandler& handler, const std::function<void(const FrameReport&)>& onDone,
                const ClusterOptions& options, const std::atomic<bool>* cancel);

// On rank 0, at the end: tells every other rank to stop serving.
void stopWorkers(Transport& t);

// A Renderer (on rank 0) that renders each job across the cluster.
class ClusterRenderer : public Renderer {
 public:
  ClusterRenderer(Transport& t, std::unique_ptr<Renderer> local, ClusterOptions options = {});
  const char* name() const override { return name_.c_str(); }
  int threads() const override { return t_.size(); }
  // The local renderer's limits and the protocol's.
  std::optional<std::string> refuses(const RenderJob& job, const FilmRegion& film) const override;
  RenderStats render(const RenderJob& job, FilmRegion& film,
                     const RenderControl& control = {}) override;
  // The last job's per-rank figures.
  const std::vector<RankStats>& lastRanks() const { return ranks_; }
  ClusterOptions& options() { return options_; }
  Renderer& local() { return *local_; }

 private:
  Transport& t_;
  std::unique_ptr<Renderer> local_;
  ClusterOptions options_;
  std::string name_;
  std::vector<RankStats> ranks_;
};

}  // namespace rm::cluster
