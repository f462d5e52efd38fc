#include "cluster/protocol.h"

#include <cstddef>
#include <cstring>
#include <type_traits>

#include "cluster/transport.h"

namespace rm::cluster {
namespace {

static_assert(std::is_trivially_copyable_v<FilmPixel>);
static_assert(std::is_trivially_copyable_v<RayCounters>);

static_assert(std::is_trivially_copyable_v<CompiledScene>);

struct JobWire {
  int32_t job, sampleBegin, sampleEnd, tileSize;
  CompiledScene scene;
};
struct TaskWire {
  int32_t job, id, x0, y0, x1, y1;
  double estimate;
};
struct ResultWire {
  int32_t job, id, x0, y0, x1, y1;
  double start, end;
  RayCounters counters;
};

template <class T>
void append(std::vector<uint8_t>& out, const T& v) {
  const size_t at = out.size();
  out.resize(at + sizeof(T));
  std::memcpy(out.data() + at, &v, sizeof(T));
}

}  // namespace

std::vector<uint8_t> encodeJob(const JobMessage& j) {
  const auto w = std::make_unique<JobWire>();
  w->job = j.job;
  w->sampleBegin = j.samples.begin;
  w->sampleEnd = j.samples.end;
  w->tileSize = j.tileSize;
  std::memcpy(&w->scene, j.scene.get(), sizeof(CompiledScene));
  std::vector<uint8_t> out(sizeof(JobWire));
  std::memcpy(out.data(), w.get(), sizeof(JobWire));
  return out;
}

JobMessage decodeJob(const std::vector<uint8_t>& bytes) {
  if (bytes.size() != sizeof(JobWire))
    throw ClusterError("a job message of " + std::to_string(bytes.size()) + " bytes (expected " +
                       std::to_string(sizeof(JobWire)) +
                       "; are all ranks running the same build of raymarch?)");
  auto scene = std::make_shared<CompiledScene>();
  JobMessage j;
  int32_t head[4];
  std::memcpy(head, bytes.data(), sizeof head);
  std::memcpy(scene.get(), bytes.data() + offsetof(JobWire, scene), sizeof(CompiledScene));
  j.job = head[0];
  j.samples = {head[1], head[2]};
  j.tileSize = head[3];
  j.scene = std::move(scene);
  return j;
}

struct FrameWire {
  int32_t frame, pad;
  double time;
  CompiledScene scene;
};
struct ReportWire {
  int32_t frame, rank;
  uint64_t nonFinite;
};

std::vector<uint8_t> encodeFrame(const FrameMessage& f) {
  const auto w = std::make_unique<FrameWire>();
  w->frame = f.frame;
  w->pad = 0;
  w->time = f.time;
  std::memcpy(&w->scene, f.scene.get(), sizeof(CompiledScene));
  std::vector<uint8_t> out(sizeof(FrameWire));
  std::memcpy(out.data(), w.get(), sizeof(FrameWire));
  return out;
}

FrameMessage decodeFrame(const std::vector<uint8_t>& bytes) {
  if (bytes.size() != sizeof(FrameWire))
    throw ClusterError("a frame message of " + std::to_string(bytes.size()) + " bytes (expected " +
                       std::to_string(sizeof(FrameWire)) + ")");
  FrameMessage f;
  std::memcpy(&f.frame, bytes.data() + offsetof(FrameWire, frame), sizeof f.frame);
  std::memcpy(&f.time, bytes.data() + offsetof(FrameWire, time), sizeof f.time);
  auto scene = std::make_shared<CompiledScene>();
  std::memcpy(scene.get(), bytes.data() + offsetof(FrameWire, scene), sizeof(CompiledScene));
  f.scene = std::move(scene);
  return f;
}

std::vector<uint8_t> encodeFrameReport(const FrameReport& r) {
  const ReportWire w{r.frame, r.rank, r.nonFinite};
  std::vector<uint8_t> out;
  append(out, w);
  out.insert(out.end(), r.text.begin(), r.text.end());
  return out;
}

FrameReport decodeFrameReport(const std::vector<uint8_t>& bytes) {
  if (bytes.size() < sizeof(ReportWire))
    throw ClusterError("a frame report of " + std::to_string(bytes.size()) + " bytes");
  ReportWire w;
  std::memcpy(&w, bytes.data(), sizeof w);
  FrameReport r;
  r.frame = w.frame;
  r.rank = w.rank;
  r.nonFinite = w.nonFinite;
  r.text.assign(bytes.begin() + sizeof w, bytes.end());
  return r;
}

std::vector<uint8_t> encodeTask(const TaskMessage& t) {
  const TaskWire w{t.job, t.id, t.rect.x0, t.rect.y0, t.rect.x1, t.rect.y1, t.estimate};
  std::vector<uint8_t> out;
  append(out, w);
  return out;
}

TaskMessage decodeTask(const std::vector<uint8_t>& bytes) {
  if (bytes.size() != sizeof(TaskWire))
    throw ClusterError("a task message of " + std::to_string(bytes.size()) + " bytes (expected " +
                       std::to_string(sizeof(TaskWire)) + ")");
  TaskWire w;
  std::memcpy(&w, bytes.data(), sizeof w);
  return {w.job, w.id, {w.x0, w.y0, w.x1, w.y1}, w.estimate};
}

std::vector<uint8_t> encodeResult(const ResultMessage& r) {
  const schedule::Rect& q = r.film.rect();
  const ResultWire w{r.job, r.id, q.x0, q.y0, q.x1, q.y1, r.start, r.end, r.counters};
  const size_t pixels = static_cast<size_t>(q.area()) * sizeof(FilmPixel);
  std::vector<uint8_t> out(sizeof w + pixels);
  std::memcpy(out.data(), &w, sizeof w);
  std::memcpy(out.data() + sizeof w, r.film.data(), pixels);  // the film is contiguous
  return out;
}

ResultMessage decodeResult(const std::vector<uint8_t>& bytes, int imageWidth, int imageHeight) {
  if (bytes.size() < sizeof(ResultWire))
    throw ClusterError("a result message of " + std::to_string(bytes.size()) + " bytes");
  ResultWire w;
  std::memcpy(&w, bytes.data(), sizeof w);
  const schedule::Rect q{w.x0, w.y0, w.x1, w.y1};
  if (q.x0 < 0 || q.y0 < 0 || q.x1 > imageWidth || q.y1 > imageHeight || q.x1 <= q.x0 ||
      q.y1 <= q.y0)
    throw ClusterError("a result for " + schedule::describe(q) + ", outside the " +
                       std::to_string(imageWidth) + " x " + std::to_string(imageHeight) + " image");
  const size_t pixels = static_cast<size_t>(q.area());
  if (bytes.size() != sizeof w + pixels * sizeof(FilmPixel))
    throw ClusterError("a result message of " + std::to_string(bytes.size()) + " bytes for " +
                       std::to_string(pixels) + " pixels");
  ResultMessage r;
  r.job = w.job;
  r.id = w.id;
  r.start = w.start;
  r.end = w.end;
  r.counters = w.counters;
  r.film = FilmRegion(imageWidth, imageHeight, q);
  std::memcpy(r.film.data(), bytes.data() + sizeof w, pixels * sizeof(FilmPixel));
  return r;
}

}  // namespace rm::cluster
