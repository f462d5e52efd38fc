#include "cluster/cluster_render.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <deque>
#include <map>
#include <stdexcept>
#include <thread>

#include "cluster/protocol.h"
#include "engine/assets.h"
#include "engine/job.h"
#include "engine/tasks.h"

namespace rm::cluster {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::vector<uint8_t> textBytes(const std::string& s) { return {s.begin(), s.end()}; }

// Throws when a rank with work outstanding has sent nothing for `timeout` seconds.
void checkForLostRanks(const Transport& t, const std::vector<int>& ranks,
                       const std::vector<int>& outstanding,
                       const std::vector<Clock::time_point>& lastHeard, double timeout,
                       const char* doing) {
  for (int r : ranks)
    if (outstanding[static_cast<size_t>(r)] > 0 &&
        std::chrono::duration<double>(Clock::now() - lastHeard[static_cast<size_t>(r)]).count() >
            timeout)
      throw ClusterError("rank " + std::to_string(r) + " on " + t.host(r) + " sent nothing for " +
                         std::to_string(static_cast<int>(timeout)) + " s while " + doing +
                         "; it is lost (the job stops)");
}

// The texels of `assets` that rank `to` has not been sent yet (this rank has its own).
std::vector<std::shared_ptr<const assets::Texels>> texelsFor(Transport& t, int to,
                                                             const SceneAssets& assets) {
  std::vector<std::shared_ptr<const assets::Texels>> out;
  if (to == t.rank()) return out;
  if (assets.environment && t.firstSend(to, assets.environment->id))
    out.push_back(assets.environment);
  return out;
}

// A worker stopped by a signal. When the same signal reached rank 0 (Ctrl-C or scancel reach
// every rank, in no set order), it is rank 0's interruption: true, once rank 0 has seen it
// within half a second. Otherwise a signal to that rank alone, which ends the job naming it.
bool interruptedHere(const Transport& t, int rank, const std::atomic<bool>* cancel) {
  const Clock::time_point t0 = Clock::now();
  while (cancel && since(t0) < 0.5) {
    if (cancel->load()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  throw ClusterError("rank " + std::to_string(rank) + " on " + t.host(rank) +
                     ": was stopped by a signal");
}

// The rank a message to rank 0 came from, after the checks both of rank 0's loops make: a rank of
// the job, and a worker's error report raised as the error naming its rank and host.
int senderOf(const Transport& t, const Message& m, int ranks) {
  const int r = m.source;
  if (r < 0 || r >= ranks) throw ClusterError("a message from rank " + std::to_string(r));
  if (m.tag == kTagError)
    throw ClusterError("rank " + std::to_string(r) + " on " + t.host(r) + ": " +
                       std::string(m.data.begin(), m.data.end()));
  return r;
}

}  // namespace

bool serveTasks(Transport& t, Renderer& local, double timeout, const std::atomic<bool>* cancel,
                const FrameHandler& frames) {
  // On a rank other than 0, a watcher thread while serving: a heartbeat every kHeartbeatSeconds,
  // so that rank 0 tells a long task from a lost rank, and the task in hand stopped within a
  // tenth of a second of a signal to this rank or of rank 0 abandoning the job. (Rank 0's own
  // worker is stopped by rank 0 itself, through `cancel`.)
  std::atomic<bool> stopTask{false};
  std::atomic<bool> finished{false};
  std::thread watcher;
  if (t.rank() != 0)
    watcher = std::thread([&] {
      Clock::time_point beat = Clock::now();
      while (!finished) {
        if (t.receive({kTagAbandon}, 0.1) || (cancel && cancel->load())) stopTask = true;
        if (since(beat) >= kHeartbeatSeconds) {
          t.send(0, kTagHeartbeat, {});
          beat = Clock::now();
        }
      }
    });
  struct Join {
    std::atomic<bool>& f;
    std::thread& w;
    ~Join() {
      f = true;
      if (w.joinable()) w.join();
    }
  } join{finished, watcher};
  const std::atomic<bool>* taskCancel = t.rank() != 0 ? &stopTask : cancel;
  // The jobs announced, by number, each with its arrival time (task times are from it). A task
  // may overtake its job (messages of different tags keep no order), so it waits for it.
  struct KnownJob {
    RenderJob job;
    Clock::time_point arrived;
    bool auxiliary = true;
    bool passes = false;
  };
  std::map<int, KnownJob> jobs;
  std::deque<std::pair<int, TaskMessage>> waiting;  // (source, task) whose job has not come
  bool failed = false;  // after an error: only waits for rank 0's stop (draining what it sends)
  // A signal to this rank alone (kill, a node's shutdown): rank 0 is told, so that it ends the job
  // and keeps its checkpoint, instead of waiting for ever for the tasks this rank dropped.
  auto dropInterrupted = [&] {
    if (t.rank() != 0) {
      t.send(0, kTagInterrupted, {});
      failed = true;
    }
  };
  for (;;) {
    std::optional<std::pair<int, TaskMessage>> ready;
    for (auto it = waiting.begin(); it != waiting.end(); ++it)
      if (jobs.count(it->second.job)) {
        ready = *it;
        waiting.erase(it);
        break;
      }
    try {
      if (!ready) {
        std::optional<Message> m = t.receive({kTagJob, kTagTask, kTagFrame, kTagStop}, timeout);
        if (!m) return false;
        if (m->tag == kTagStop) return true;
        if (failed) continue;
        if (m->tag == kTagFrame) {
          if (!frames) throw ClusterError("a frame, but this rank renders no frames");
          FrameReport r = frames(decodeFrame(m->data));
          if (cancel && cancel->load()) {
            dropInterrupted();
            continue;
          }
          r.rank = t.rank();
          t.send(m->source, kTagFrameDone, encodeFrameReport(r));
          continue;
        }
        if (m->tag == kTagJob) {
          const JobMessage j = decodeJob(m->data);
          schedule::DecomposeOptions d;
          d.tileSize = j.tileSize;
          RenderJob job = wholeImageJob(j.scene, d);
          job.samples = j.samples;
          jobs[j.job] = {std::move(job), Clock::now(), j.auxiliary, j.passes};
          while (jobs.size() > 4) jobs.erase(jobs.begin());  // older jobs are done or dropped
          continue;
        }
        const TaskMessage task = decodeTask(m->data);
        if (!jobs.count(task.job)) {
          if (jobs.size() && task.job < jobs.begin()->first) continue;  // of a job long gone
          waiting.push_back({m->source, task});
          continue;
        }
        ready = std::make_pair(m->source, task);
      }
      const auto& [source, task] = *ready;
      const KnownJob& known = jobs.at(task.job);
      const Clock::time_point t0 = known.arrived;
      RenderJob job = known.job;
      job.region = task.rect;
      job.tasks.clear();
      ResultMessage r;
      r.job = task.job;
      r.id = task.id;
      // The film rank 0 merges into keeps passes or not: this one does the same.
      r.film = FilmRegion(job.scene->settings.width, job.scene->settings.height, task.rect);
      if (known.passes) r.film.enablePasses();
      r.start = since(t0);
      RenderControl control;
      control.cancel = taskCancel;
      const RenderStats s = local.render(job, r.film, control);
      // A cancelled task's film is partial: it must never reach the image or a checkpoint.
      if (s.cancelled || (taskCancel && taskCancel->load())) {
        if (cancel && cancel->load()) dropInterrupted();
        continue;
      }
      r.end = since(t0);
      r.counters = s.counters;
      // For a PNG, each pixel as its mean when all its samples are in this task: <= 16 bytes a
      // pixel at any sample count, and the same image. Not a round of a still's samples (adaptive
      // sampling), whose films add up with the other rounds'.
      const SampleRange samples = jobSamples(job);
      if (!known.auxiliary && samples.end - samples.begin > 1 && samples.begin == 0 &&
          samples.end == job.scene->settings.spp)
        r.film.collapseSamples();
      t.send(source, kTagResult, encodeResult(r, known.auxiliary));
    } catch (const std::exception& e) {
      t.send(0, kTagError, textBytes(e.what()));
      failed = true;
    }
  }
}

std::optional<std::string> clusterRefuses(const Renderer& local, const RenderJob& job,
                                          const FilmRegion& film) {
  if (std::optional<std::string> why = local.refuses(job, film)) return why;
  return protocolRefuses(*job.scene);
}

ClusterStats renderOnCluster(Transport& t, Renderer& local, const RenderJob& job, FilmRegion& film,
                             const ClusterOptions& o, const RenderControl& control) {
  validateJob(job, film);
  if (std::optional<std::string> why = clusterRefuses(local, job, film))
    throw UnsupportedJob(std::string("mpi+") + local.name() + ": " + *why);
  const SceneAssets assets = sceneAssets(*job.scene);
  const Clock::time_point t0 = Clock::now();
  ClusterStats out;
  RenderStats& stats = out.render;
  stats.backend = std::string("mpi+") + local.name();
  stats.workerKind = "ranks";
  stats.threads = t.size();
  static std::atomic<int> jobCounter{0};
  const int jobId = ++jobCounter;
  std::vector<schedule::Task> tasks = planTasks(job, local.threads());
  stats.decomposeSeconds = since(t0);
  const Clock::time_point r0 = Clock::now();
  stats.tasks.resize(tasks.size());
  for (size_t i = 0; i < tasks.size(); ++i) {
    stats.tasks[i].rect = tasks[i].rect;
    stats.tasks[i].estimate = tasks[i].estimate;
  }
  const int n = t.size();
  out.ranks.resize(static_cast<size_t>(n));
  for (int r = 0; r < n; ++r) {
    out.ranks[static_cast<size_t>(r)].rank = r;
    out.ranks[static_cast<size_t>(r)].host = t.host(r);
  }
  std::vector<double> firstSent(static_cast<size_t>(n), -1.0);  // when a rank got its first task
  std::vector<int> outstanding(static_cast<size_t>(n), 0);
  std::vector<Clock::time_point> lastHeard(static_cast<size_t>(n), Clock::now());
  std::vector<int> workers;
  for (int r = 0; r < n; ++r)
    if (r != 0 || o.rankZeroRenders || n == 1) workers.push_back(r);

  // The job to every worker, then rank 0's own worker on a thread of its own (the queue runs
  // here).
  {
    JobMessage jm;
    jm.job = jobId;
    jm.samples = job.samples;
    jm.tileSize = o.workerTile;
    jm.auxiliary = o.auxiliary;
    jm.passes = film.hasPasses();
    jm.scene = job.scene;
    const std::vector<uint8_t> plain = encodeJob(jm);
    for (int r : workers) {
      // A rank gets the scene's texels with the first job that needs them.
      jm.texels = texelsFor(t, r, assets);
      std::vector<uint8_t> bytes = jm.texels.empty() ? plain : encodeJob(jm);
      out.ranks[static_cast<size_t>(r)].bytesReceived += bytes.size();
      ++out.ranks[static_cast<size_t>(r)].messagesReceived;
      t.send(r, kTagJob, std::move(bytes));
    }
  }
  // Rank 0's own worker stops its task when the job ends early: on a signal to rank 0 (seen here
  // within a quarter of a second) or when another rank fails.
  std::atomic<bool> localCancel{false};
  std::thread localWorker;
  const bool localWorks = std::find(workers.begin(), workers.end(), 0) != workers.end();
  if (localWorks) localWorker = std::thread([&] { serveTasks(t, local, 1e9, &localCancel); });

  // Tasks go out most expensive first (by their estimates; a stable order for equal ones), so the
  // last to finish are small ones: the ranks end together.
  std::vector<size_t> order(tasks.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return tasks[a].estimate > tasks[b].estimate; });
  size_t sent = 0, done = 0;
  auto sendTask = [&](int r) {
    if (sent >= tasks.size()) return;
    const size_t next = order[sent++];
    const TaskMessage m{jobId, static_cast<int32_t>(next), tasks[next].rect, tasks[next].estimate};
    std::vector<uint8_t> bytes = encodeTask(m);
    if (firstSent[static_cast<size_t>(r)] < 0) firstSent[static_cast<size_t>(r)] = since(r0);
    RankStats& rs = out.ranks[static_cast<size_t>(r)];
    rs.bytesReceived += bytes.size();
    t.send(r, kTagTask, std::move(bytes));
    ++rs.messagesReceived;
    stats.tasks[next].worker = r;
    ++outstanding[static_cast<size_t>(r)];
    lastHeard[static_cast<size_t>(r)] = Clock::now();
  };
  auto stopAll = [&](bool early) {  // rank 0's own worker; the others serve the next job
    if (early) {
      localCancel = true;
      for (int r : workers)
        if (r != 0) t.send(r, kTagAbandon, {});
    }
    if (localWorker.joinable()) {
      t.send(0, kTagStop, {});
      localWorker.join();
    }
  };
  try {
    for (int k = 0; k < o.inFlight; ++k)
      for (int r : workers) sendTask(r);
    while (done < tasks.size()) {
      if (control.cancel && control.cancel->load()) {
        stats.cancelled = true;
        break;
      }
      std::optional<Message> m =
          t.receive({kTagResult, kTagError, kTagHeartbeat, kTagInterrupted}, 0.25);
      if (!m) {
        checkForLostRanks(t, workers, outstanding, lastHeard, o.timeoutSeconds, "rendering");
        continue;
      }
      const int r = senderOf(t, *m, n);
      lastHeard[static_cast<size_t>(r)] = Clock::now();
      RankStats& rs = out.ranks[static_cast<size_t>(r)];
      rs.bytesSent += m->data.size();
      ++rs.messagesSent;
      if (m->tag == kTagHeartbeat) continue;
      if (m->tag == kTagInterrupted && interruptedHere(t, r, control.cancel)) {
        stats.cancelled = true;
        break;
      }
      const ResultHead res = decodeResultHead(m->data, film.imageWidth(), film.imageHeight());
      if (res.job != jobId) continue;  // a late result of a cancelled job
      if (res.id < 0 || static_cast<size_t>(res.id) >= tasks.size() ||
          stats.tasks[static_cast<size_t>(res.id)].done ||
          res.rect != tasks[static_cast<size_t>(res.id)].rect)
        throw ClusterError("rank " + std::to_string(r) + " on " + t.host(r) +
                           " sent a result for a task it was not given");
      mergeResult(m->data, film);
      if (control.taskDone)
        control.taskDone(res.id, decodeResult(m->data, film.imageWidth(), film.imageHeight()).film);
      TaskRecord& rec = stats.tasks[static_cast<size_t>(res.id)];
      rec.worker = r;
      rec.start = firstSent[static_cast<size_t>(r)] + res.start;
      rec.end = firstSent[static_cast<size_t>(r)] + res.end;
      rec.evaluations = res.counters.evaluations();
      rec.done = true;
      stats.counters.add(res.counters);
      ++rs.tasks;
      rs.busySeconds += res.end - res.start;
      --outstanding[static_cast<size_t>(r)];
      ++done;
      if (control.progress) control.progress(static_cast<double>(done) / tasks.size());
      sendTask(r);
    }
  } catch (...) {
    stopAll(true);
    throw;
  }
  stopAll(stats.cancelled);
  stats.seconds = since(r0);
  return out;
}

void dealFrames(Transport& t, const std::vector<int>& frames,
                const std::function<FrameMessage(int)>& prepare, Renderer& local,
                const FrameHandler& handler, const std::function<void(const FrameReport&)>& onDone,
                const ClusterOptions& o, const std::atomic<bool>* cancel) {
  const int n = t.size();
  std::vector<int> outstanding(static_cast<size_t>(n), 0), ranks;
  for (int r = 0; r < n; ++r) ranks.push_back(r);
  std::vector<Clock::time_point> lastHeard(static_cast<size_t>(n), Clock::now());
  std::thread localWorker([&] { serveTasks(t, local, 1e9, cancel, handler); });
  auto stopLocal = [&] {
    t.send(0, kTagStop, {});
    localWorker.join();
  };
  size_t next = 0, done = 0;
  auto sendFrame = [&](int r) {
    if (next >= frames.size()) return;
    FrameMessage f = prepare(frames[next++]);
    f.texels = texelsFor(t, r, sceneAssets(*f.scene));
    t.send(r, kTagFrame, encodeFrame(f));
    ++outstanding[static_cast<size_t>(r)];
    lastHeard[static_cast<size_t>(r)] = Clock::now();
  };
  try {
    const int ahead = std::max(1, std::min(o.inFlight, 2));  // frames are large units of work
    for (int k = 0; k < ahead; ++k)
      for (int r = 0; r < n; ++r) sendFrame(r);
    while (done < frames.size()) {
      if (cancel && cancel->load()) break;
      std::optional<Message> m =
          t.receive({kTagFrameDone, kTagError, kTagHeartbeat, kTagInterrupted}, 0.25);
      if (!m) {
        checkForLostRanks(t, ranks, outstanding, lastHeard, o.timeoutSeconds, "rendering a frame");
        continue;
      }
      const int r = senderOf(t, *m, n);
      lastHeard[static_cast<size_t>(r)] = Clock::now();
      if (m->tag == kTagHeartbeat) continue;
      if (m->tag == kTagInterrupted && interruptedHere(t, r, cancel)) break;
      const FrameReport report = decodeFrameReport(m->data);
      --outstanding[static_cast<size_t>(r)];
      ++done;
      onDone(report);
      sendFrame(r);
    }
  } catch (...) {
    stopLocal();
    throw;
  }
  stopLocal();
}

void stopWorkers(Transport& t) {
  for (int r = 1; r < t.size(); ++r) t.send(r, kTagStop, {});
}

ClusterRenderer::ClusterRenderer(Transport& t, std::unique_ptr<Renderer> local,
                                 ClusterOptions options)
    : t_(t),
      local_(std::move(local)),
      options_(options),
      name_(std::string("mpi+") + local_->name()) {}

std::optional<std::string> ClusterRenderer::refuses(const RenderJob& job,
                                                    const FilmRegion& film) const {
  return clusterRefuses(*local_, job, film);
}

RenderStats ClusterRenderer::render(const RenderJob& job, FilmRegion& film,
                                    const RenderControl& control) {
  ClusterStats s = renderOnCluster(t_, *local_, job, film, options_, control);
  ranks_ = std::move(s.ranks);
  return std::move(s.render);
}

}  // namespace rm::cluster
