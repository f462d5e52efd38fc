#include "cluster/protocol.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <type_traits>

#include "cluster/film_columns.h"
#include "cluster/transport.h"
#include "engine/assets.h"

namespace rm::cluster {
namespace {

static_assert(std::is_trivially_copyable_v<FilmPixel>);
static_assert(std::is_trivially_copyable_v<RayCounters>);

static_assert(std::is_trivially_copyable_v<CompiledScene>);

struct JobWire {
  int32_t job, sampleBegin, sampleEnd, tileSize, auxiliary, passes;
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
  int32_t passes, pad;  // passes: the packed film carries a pass film
};

template <class T>
void append(std::vector<uint8_t>& out, const T& v) {
  const size_t at = out.size();
  out.resize(at + sizeof(T));
  std::memcpy(out.data() + at, &v, sizeof(T));
}

// The texels that travel with a job or a frame, after its fixed part: a count, then each one's
// shape and id and its values.
struct TexelsWire {
  uint64_t id;
  int32_t width, height, channels, pad;
};

void appendTexels(std::vector<uint8_t>& out,
                  const std::vector<std::shared_ptr<const assets::Texels>>& texels) {
  append(out, static_cast<uint32_t>(texels.size()));
  for (const auto& t : texels) {
    append(out, TexelsWire{t->id, t->width, t->height, t->channels, 0});
    const size_t at = out.size(), bytes = t->values.size() * sizeof(float);
    out.resize(at + bytes);
    std::memcpy(out.data() + at, t->values.data(), bytes);
  }
}

// A message's fixed part, then its texels.
template <class Wire>
std::vector<uint8_t> withTexels(const Wire& w,
                                const std::vector<std::shared_ptr<const assets::Texels>>& texels) {
  std::vector<uint8_t> out(sizeof(Wire));
  std::memcpy(out.data(), &w, sizeof(Wire));
  appendTexels(out, texels);
  return out;
}

// Reads the texels from bytes[at..] (all of the rest), keeps them, and returns the scene bound to
// this rank's copies of its assets.
std::shared_ptr<const CompiledScene> receiveAssets(const std::vector<uint8_t>& bytes, size_t at,
                                                   std::shared_ptr<const CompiledScene> scene,
                                                   const char* what) {
  auto bad = [&](const std::string& why) {
    return ClusterError(std::string("a ") + what + " message of " + std::to_string(bytes.size()) +
                        " bytes: " + why);
  };
  uint32_t count = 0;
  if (bytes.size() - at < sizeof count) throw bad("cut short");
  std::memcpy(&count, bytes.data() + at, sizeof count);
  at += sizeof count;
  for (uint32_t i = 0; i < count; ++i) {
    TexelsWire w;
    if (bytes.size() - at < sizeof w) throw bad("cut short");
    std::memcpy(&w, bytes.data() + at, sizeof w);
    at += sizeof w;
    if (w.width < 1 || w.height < 1 || w.channels < 1 || w.channels > 4 ||
        static_cast<uint64_t>(w.width) * static_cast<uint64_t>(w.height) >
            (bytes.size() - at) / (sizeof(float) * static_cast<size_t>(w.channels)))
      throw bad("texels of a wrong size");
    const size_t n = static_cast<size_t>(w.width) * w.height * w.channels;
    std::vector<float> values(n);
    std::memcpy(values.data(), bytes.data() + at, n * sizeof(float));
    at += n * sizeof(float);
    if (assets::keepTexels(w.width, w.height, w.channels, std::move(values))->id != w.id)
      throw bad("texels whose content does not match their id");
  }
  if (at != bytes.size()) throw bad("bytes left over");
  try {
    return boundHere(std::move(scene));
  } catch (const std::invalid_argument& e) {
    throw ClusterError(std::string("a ") + what +
                       " whose assets did not come with it: " + e.what());
  }
}

}  // namespace

std::optional<std::string> protocolRefuses(const CompiledScene& scene) {
  const SceneAssets a = sceneAssets(scene);
  if (!a.environment) return std::nullopt;
  const uint64_t bytes = sizeof(JobWire) + 64 + a.environment->values.size() * sizeof(float);
  if (bytes <= kMaxMessageBytes) return std::nullopt;
  return "the environment map (" + std::to_string(bytes >> 20) +
         " MiB) is larger than one message between ranks can carry (2 GiB); use a smaller map";
}

std::vector<uint8_t> encodeJob(const JobMessage& j) {
  const auto w = std::make_unique<JobWire>();
  w->job = j.job;
  w->sampleBegin = j.samples.begin;
  w->sampleEnd = j.samples.end;
  w->tileSize = j.tileSize;
  w->auxiliary = j.auxiliary ? 1 : 0;
  w->passes = j.passes ? 1 : 0;
  std::memcpy(&w->scene, j.scene.get(), sizeof(CompiledScene));
  return withTexels(*w, j.texels);
}

JobMessage decodeJob(const std::vector<uint8_t>& bytes) {
  if (bytes.size() < sizeof(JobWire) + sizeof(uint32_t))
    throw ClusterError("a job message of " + std::to_string(bytes.size()) +
                       " bytes (expected at least " + std::to_string(sizeof(JobWire) + 4) +
                       "; are all ranks running the same build of raymarch?)");
  auto scene = std::make_shared<CompiledScene>();
  JobMessage j;
  int32_t head[6];
  std::memcpy(head, bytes.data(), sizeof head);
  std::memcpy(scene.get(), bytes.data() + offsetof(JobWire, scene), sizeof(CompiledScene));
  j.job = head[0];
  j.samples = {head[1], head[2]};
  j.tileSize = head[3];
  j.auxiliary = head[4] != 0;
  j.passes = head[5] != 0;
  j.scene = receiveAssets(bytes, sizeof(JobWire), std::move(scene), "job");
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
  return withTexels(*w, f.texels);
}

FrameMessage decodeFrame(const std::vector<uint8_t>& bytes) {
  if (bytes.size() < sizeof(FrameWire) + sizeof(uint32_t))
    throw ClusterError("a frame message of " + std::to_string(bytes.size()) +
                       " bytes (expected at least " + std::to_string(sizeof(FrameWire) + 4) + ")");
  FrameMessage f;
  std::memcpy(&f.frame, bytes.data() + offsetof(FrameWire, frame), sizeof f.frame);
  std::memcpy(&f.time, bytes.data() + offsetof(FrameWire, time), sizeof f.time);
  auto scene = std::make_shared<CompiledScene>();
  std::memcpy(scene.get(), bytes.data() + offsetof(FrameWire, scene), sizeof(CompiledScene));
  f.scene = receiveAssets(bytes, sizeof(FrameWire), std::move(scene), "frame");
  return f;
}

std::vector<uint8_t> encodeFrameReport(const FrameReport& r) {
  const ReportWire w{r.frame, r.rank, r.nonFinite};
  std::vector<uint8_t> out(sizeof w + r.text.size());
  std::memcpy(out.data(), &w, sizeof w);
  if (!r.text.empty()) std::memcpy(out.data() + sizeof w, r.text.data(), r.text.size());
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

std::vector<uint8_t> encodeResult(const ResultMessage& r, bool auxiliary) {
  const schedule::Rect& q = r.film.rect();
  const ResultWire w{r.job, r.id,    q.x0,  q.y0,       q.x1,
                     q.y1,  r.start, r.end, r.counters, r.film.hasPasses() ? 1 : 0,
                     0};
  std::vector<uint8_t> out;
  append(out, w);
  packFilm(r.film, auxiliary, out);
  return out;
}

namespace {

// Checks a result's bytes: its head, and its packed film (every column's code and size).
struct Parsed {
  ResultHead head;
  PackedFilm film;
};

Parsed parseResult(const std::vector<uint8_t>& bytes, int imageWidth, int imageHeight) {
  if (bytes.size() < sizeof(ResultWire))
    throw ClusterError("a result message of " + std::to_string(bytes.size()) + " bytes");
  ResultWire w;
  std::memcpy(&w, bytes.data(), sizeof w);
  const schedule::Rect q{w.x0, w.y0, w.x1, w.y1};
  if (q.x0 < 0 || q.y0 < 0 || q.x1 > imageWidth || q.y1 > imageHeight || q.x1 <= q.x0 ||
      q.y1 <= q.y0)
    throw ClusterError("a result for " + schedule::describe(q) + ", outside the " +
                       std::to_string(imageWidth) + " x " + std::to_string(imageHeight) + " image");
  const size_t n = static_cast<size_t>(q.area());
  return {{w.job, w.id, w.start, w.end, w.counters, q},
          PackedFilm(bytes.data() + sizeof w, bytes.data() + bytes.size(), n, w.passes != 0,
                     "a result message of " + std::to_string(bytes.size()) + " bytes for " +
                         std::to_string(n) + " pixels")};
}

}  // namespace

ResultHead decodeResultHead(const std::vector<uint8_t>& bytes, int imageWidth, int imageHeight) {
  return parseResult(bytes, imageWidth, imageHeight).head;
}

ResultHead mergeResult(const std::vector<uint8_t>& bytes, FilmRegion& film) {
  const Parsed p = parseResult(bytes, film.imageWidth(), film.imageHeight());
  const schedule::Rect& q = p.head.rect;
  if (!film.contains(q))
    throw ClusterError("a result for " + schedule::describe(q) + ", outside the film's " +
                       schedule::describe(film.rect()));
  if (p.film.passes() != film.hasPasses())
    throw ClusterError(std::string("a result ") + (film.hasPasses()
                                                       ? "without passes for a film that keeps them"
                                                       : "with passes for a film that keeps none"));
  int x = q.x0, y = q.y0;
  p.film.unpack([&](const FilmPixel* px, const PassPixel* pp, size_t m) {
    for (size_t i = 0; i < m; ++i) {
      mergePixel(film.at(x, y), px[i]);
      if (pp) mergePasses(film.passAt(x, y), pp[i]);
      if (++x == q.x1) x = q.x0, ++y;
    }
  });
  return p.head;
}

ResultMessage decodeResult(const std::vector<uint8_t>& bytes, int imageWidth, int imageHeight) {
  const Parsed p = parseResult(bytes, imageWidth, imageHeight);
  ResultMessage r;
  r.job = p.head.job;
  r.id = p.head.id;
  r.start = p.head.start;
  r.end = p.head.end;
  r.counters = p.head.counters;
  r.film = FilmRegion(imageWidth, imageHeight, p.head.rect);
  if (p.film.passes()) r.film.enablePasses();
  FilmPixel* out = r.film.data();
  PassPixel* passOut = p.film.passes() ? &r.film.passAt(p.head.rect.x0, p.head.rect.y0) : nullptr;
  p.film.unpack([&](const FilmPixel* px, const PassPixel* pp, size_t m) {
    out = std::copy(px, px + m, out);
    if (pp) passOut = std::copy(pp, pp + m, passOut);
  });
  return r;
}

}  // namespace rm::cluster
