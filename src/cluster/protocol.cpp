#include "cluster/protocol.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <type_traits>

#include "cluster/transport.h"

namespace rm::cluster {
namespace {

// A compiled scene's environment map is a pointer into the sender's memory: rank 0 refuses such
// scenes before sending (render_command.cpp); a scene that brings one anyway is refused here.
void refuseHostPointers(const CompiledScene& scene) {
  if (scene.env.mapTexels)
    throw ClusterError(
        "a scene with an environment map was sent to this rank; environment maps "
        "are rendered in one process only (yet)");
}

static_assert(std::is_trivially_copyable_v<FilmPixel>);
static_assert(std::is_trivially_copyable_v<RayCounters>);

static_assert(std::is_trivially_copyable_v<CompiledScene>);

struct JobWire {
  int32_t job, sampleBegin, sampleEnd, tileSize, auxiliary, pad;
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
  w->auxiliary = j.auxiliary ? 1 : 0;
  w->pad = 0;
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
  int32_t head[5];
  std::memcpy(head, bytes.data(), sizeof head);
  std::memcpy(scene.get(), bytes.data() + offsetof(JobWire, scene), sizeof(CompiledScene));
  refuseHostPointers(*scene);
  j.job = head[0];
  j.samples = {head[1], head[2]};
  j.tileSize = head[3];
  j.auxiliary = head[4] != 0;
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
  refuseHostPointers(*scene);
  f.scene = std::move(scene);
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

// The packed film (see protocol.h). Each field of FilmPixel, its type and whether it is auxiliary.
namespace {

enum class Kind : uint8_t { F64, F32, I32 };
struct Field {
  size_t offset;
  Kind kind;
  bool auxiliary;
};
constexpr size_t kColor = offsetof(FilmPixel, color), kNormal = offsetof(FilmPixel, normal);
constexpr Field kFields[] = {
    {kColor, Kind::F64, false},
    {kColor + sizeof(double), Kind::F64, false},
    {kColor + 2 * sizeof(double), Kind::F64, false},
    {offsetof(FilmPixel, steps), Kind::F64, true},
    {offsetof(FilmPixel, weight), Kind::F32, false},
    {offsetof(FilmPixel, hits), Kind::F32, false},
    {offsetof(FilmPixel, firstSample), Kind::I32, true},
    {offsetof(FilmPixel, depth), Kind::F32, true},
    {kNormal, Kind::F32, true},
    {kNormal + sizeof(float), Kind::F32, true},
    {kNormal + 2 * sizeof(float), Kind::F32, true},
    {offsetof(FilmPixel, iterations), Kind::F32, true},
};
constexpr int kFieldCount = static_cast<int>(sizeof kFields / sizeof kFields[0]);

// How a column is coded: left out (an empty pixel's value), one value for all, or an array.
enum Code : uint8_t { kAbsent, kConst, kU8, kU16, kF32, kNative };

size_t nativeSize(Kind k) { return k == Kind::F64 ? 8 : 4; }
size_t codeSize(Code c, Kind k) {
  switch (c) {
    case kU8:
      return 1;
    case kU16:
      return 2;
    case kF32:
      return 4;
    case kNative:
      return nativeSize(k);
    default:
      return 0;
  }
}

template <class T>
T load(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// A film is coded and decoded in chunks of pixels that stay in the first-level cache, one
// column (one field) at a time, with no branch on the values.
constexpr size_t kChunk = 256;

template <class T>
using BitsOf = std::conditional_t<sizeof(T) == 8, uint64_t, uint32_t>;

// What a column's values allow.
struct Candidates {
  uint64_t first = 0;
  bool same = true, u8 = true, u16 = true, f32 = true;
  // The smallest code that gives back every value bit for bit.
  Code code(Kind k) const {
    if (same) return kConst;
    if (u8) return kU8;
    if (u16) return kU16;
    if (f32 && k == Kind::F64) return kF32;
    return kNative;
  }
};

// A field of n pixels into a contiguous array (the scans and packs below then vectorise).
template <class T>
void gather(const uint8_t* field, size_t n, T* out) {
  for (size_t i = 0; i < n; ++i) std::memcpy(out + i, field + i * sizeof(FilmPixel), sizeof(T));
}

// Narrows the candidates by n values (the tests a column has already failed are not run again).
template <class T>
void scan(const T* v, size_t n, Candidates& c) {
  using Bits = BitsOf<T>;
  const Bits first = static_cast<Bits>(c.first);
  Bits differ = 0;
  int whole = 1, small = 1, exact = 1;
  for (size_t i = 0; i < n; ++i) {
    Bits bits;
    std::memcpy(&bits, v + i, sizeof bits);
    differ |= bits ^ first;
  }
  if (c.u16)
    for (size_t i = 0; i < n; ++i) {
      // Integers 0..65535 (not -0, not NaN) come back exactly from a count.
      const double x = static_cast<double>(v[i]);
      const bool w = (x >= 0.0) & (x <= 65535.0) & (std::trunc(x) == x) & !std::signbit(x);
      whole &= w;
      small &= x <= 255.0;
    }
  if constexpr (std::is_same_v<T, double>)
    if (c.f32)
      for (size_t i = 0; i < n; ++i) exact &= static_cast<double>(static_cast<float>(v[i])) == v[i];
  c.same = c.same && differ == 0;
  c.u16 = c.u16 && whole;
  c.u8 = c.u8 && c.u16 && small;
  // Equal as numbers is equal in bits here: NaN fails it, and -0 and +0 were told apart above
  // unless the column is one value.
  c.f32 = c.f32 && exact;
}

template <class T>
void scanField(const uint8_t* field, size_t n, Candidates& c) {
  T v[kChunk];
  gather(field, n, v);
  scan(v, n, c);
}

// A column's values for n pixels from `field` (the first pixel's field) into `out`.
template <class T, class To>
void pack(const T* v, size_t n, uint8_t* out) {
  To narrow[kChunk];
  for (size_t i = 0; i < n; ++i) narrow[i] = static_cast<To>(v[i]);
  std::memcpy(out, narrow, n * sizeof(To));
}

template <class T>
void pack(const uint8_t* field, size_t n, Code c, uint8_t* out) {
  T v[kChunk];
  gather(field, n, v);
  switch (c) {
    case kU8:
      return pack<T, uint8_t>(v, n, out);
    case kU16:
      return pack<T, uint16_t>(v, n, out);
    case kF32:
      return pack<T, float>(v, n, out);
    default:
      std::memcpy(out, v, n * sizeof(T));
  }
}

// And back: n values of a column into the field of n pixels.
template <class From, class T>
void unpackColumn(const uint8_t* in, size_t n, uint8_t* field) {
  for (size_t i = 0; i < n; ++i) {
    const T v = static_cast<T>(load<From>(in + i * sizeof(From)));
    std::memcpy(field + i * sizeof(FilmPixel), &v, sizeof(T));
  }
}

template <class T>
void unpackColumn(const uint8_t* in, size_t n, Code c, uint8_t* field) {
  switch (c) {
    case kU8:
      return unpackColumn<uint8_t, T>(in, n, field);
    case kU16:
      return unpackColumn<uint16_t, T>(in, n, field);
    case kF32:
      return unpackColumn<float, T>(in, n, field);
    default:
      return unpackColumn<T, T>(in, n, field);
  }
}

}  // namespace

std::vector<uint8_t> encodeResult(const ResultMessage& r, bool auxiliary) {
  const schedule::Rect& q = r.film.rect();
  const ResultWire w{r.job, r.id, q.x0, q.y0, q.x1, q.y1, r.start, r.end, r.counters};
  const size_t n = static_cast<size_t>(q.area());
  const auto* px = reinterpret_cast<const uint8_t*>(r.film.data());  // the film is contiguous
  Candidates c[kFieldCount];
  for (int f = 0; f < kFieldCount; ++f)
    c[f].first = kFields[f].kind == Kind::F64 ? load<uint64_t>(px + kFields[f].offset)
                                              : load<uint32_t>(px + kFields[f].offset);
  for (size_t at = 0; at < n; at += kChunk)
    for (int f = 0; f < kFieldCount; ++f)
      if (auxiliary || !kFields[f].auxiliary) {
        const uint8_t* field = px + at * sizeof(FilmPixel) + kFields[f].offset;
        const size_t m = std::min(kChunk, n - at);
        switch (kFields[f].kind) {
          case Kind::F64:
            scanField<double>(field, m, c[f]);
            break;
          case Kind::F32:
            scanField<float>(field, m, c[f]);
            break;
          case Kind::I32:
            scanField<int32_t>(field, m, c[f]);
            break;
        }
      }
  Code codes[kFieldCount];
  size_t size = sizeof w + kFieldCount;
  for (int f = 0; f < kFieldCount; ++f) {
    codes[f] = auxiliary || !kFields[f].auxiliary ? c[f].code(kFields[f].kind) : kAbsent;
    size +=
        codes[f] == kConst ? nativeSize(kFields[f].kind) : codeSize(codes[f], kFields[f].kind) * n;
  }
  std::vector<uint8_t> out(size);
  uint8_t* o = out.data();
  std::memcpy(o, &w, sizeof w);
  o += sizeof w;
  for (int f = 0; f < kFieldCount; ++f) {
    *o++ = codes[f];
    if (codes[f] == kConst) {
      std::memcpy(o, px + kFields[f].offset, nativeSize(kFields[f].kind));
      o += nativeSize(kFields[f].kind);
    }
  }
  uint8_t* column[kFieldCount];
  for (int f = 0; f < kFieldCount; ++f) {
    column[f] = o;
    o += codeSize(codes[f], kFields[f].kind) * n;
  }
  for (size_t at = 0; at < n; at += kChunk) {
    const size_t m = std::min(kChunk, n - at);
    for (int f = 0; f < kFieldCount; ++f) {
      const size_t s = codeSize(codes[f], kFields[f].kind);
      if (s == 0) continue;
      const uint8_t* field = px + at * sizeof(FilmPixel) + kFields[f].offset;
      uint8_t* dst = column[f] + at * s;
      switch (kFields[f].kind) {
        case Kind::F64:
          pack<double>(field, m, codes[f], dst);
          break;
        case Kind::F32:
          pack<float>(field, m, codes[f], dst);
          break;
        case Kind::I32:
          pack<int32_t>(field, m, codes[f], dst);
          break;
      }
    }
  }
  return out;
}

namespace {

// Checks a result's bytes and finds its columns: the head, each field's code and where its
// values (or its one value) are.
struct Parsed {
  ResultHead head;
  Code codes[kFieldCount];
  const uint8_t* data[kFieldCount];
};

Parsed parseResult(const std::vector<uint8_t>& bytes, int imageWidth, int imageHeight) {
  if (bytes.size() < sizeof(ResultWire) + kFieldCount)
    throw ClusterError("a result message of " + std::to_string(bytes.size()) + " bytes");
  ResultWire w;
  std::memcpy(&w, bytes.data(), sizeof w);
  const schedule::Rect q{w.x0, w.y0, w.x1, w.y1};
  if (q.x0 < 0 || q.y0 < 0 || q.x1 > imageWidth || q.y1 > imageHeight || q.x1 <= q.x0 ||
      q.y1 <= q.y0)
    throw ClusterError("a result for " + schedule::describe(q) + ", outside the " +
                       std::to_string(imageWidth) + " x " + std::to_string(imageHeight) + " image");
  Parsed p;
  p.head = {w.job, w.id, w.start, w.end, w.counters, q};
  const size_t n = static_cast<size_t>(q.area());
  const uint8_t* at = bytes.data() + sizeof w;
  const uint8_t* end = bytes.data() + bytes.size();
  auto bad = [&](const std::string& why) {
    return ClusterError("a result message of " + std::to_string(bytes.size()) + " bytes for " +
                        std::to_string(n) + " pixels: " + why);
  };
  for (int f = 0; f < kFieldCount; ++f) {
    if (at >= end) throw bad("cut short");
    const uint8_t c = *at++;
    if (c > kNative || (c == kF32 && kFields[f].kind != Kind::F64))
      throw bad("unknown column code " + std::to_string(c));
    p.codes[f] = static_cast<Code>(c);
    p.data[f] = nullptr;
    if (c == kConst) {
      if (static_cast<size_t>(end - at) < nativeSize(kFields[f].kind)) throw bad("cut short");
      p.data[f] = at;
      at += nativeSize(kFields[f].kind);
    }
  }
  for (int f = 0; f < kFieldCount; ++f) {
    const size_t s = codeSize(p.codes[f], kFields[f].kind) * n;
    if (s == 0) continue;
    if (static_cast<size_t>(end - at) < s) throw bad("cut short");
    p.data[f] = at;
    at += s;
  }
  if (at != end) throw bad("bytes left over");
  return p;
}

// Calls put(pixels, m) for the result's pixels, m at a time in order (rows of its rectangle):
// pixels holding the one-value and left-out fields, and the columns' values stored over them.
template <class Put>
void unpack(const Parsed& p, Put&& put) {
  const size_t n = static_cast<size_t>(p.head.rect.area());
  FilmPixel base = emptyFilmPixel();
  for (int f = 0; f < kFieldCount; ++f)
    if (p.codes[f] == kConst)
      std::memcpy(reinterpret_cast<uint8_t*>(&base) + kFields[f].offset, p.data[f],
                  nativeSize(kFields[f].kind));
  FilmPixel chunk[kChunk];
  std::fill(chunk, chunk + kChunk, base);
  auto* bytes = reinterpret_cast<uint8_t*>(chunk);
  for (size_t at = 0; at < n; at += kChunk) {
    const size_t m = std::min(kChunk, n - at);
    for (int f = 0; f < kFieldCount; ++f) {
      const size_t s = codeSize(p.codes[f], kFields[f].kind);
      if (s == 0) continue;
      const uint8_t* src = p.data[f] + at * s;
      uint8_t* field = bytes + kFields[f].offset;
      switch (kFields[f].kind) {
        case Kind::F64:
          unpackColumn<double>(src, m, p.codes[f], field);
          break;
        case Kind::F32:
          unpackColumn<float>(src, m, p.codes[f], field);
          break;
        case Kind::I32:
          unpackColumn<int32_t>(src, m, p.codes[f], field);
          break;
      }
    }
    put(static_cast<const FilmPixel*>(chunk), m);
  }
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
  int x = q.x0, y = q.y0;
  unpack(p, [&](const FilmPixel* px, size_t m) {
    for (size_t i = 0; i < m; ++i) {
      mergePixel(film.at(x, y), px[i]);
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
  FilmPixel* out = r.film.data();
  unpack(p, [&out](const FilmPixel* px, size_t m) { out = std::copy(px, px + m, out); });
  return r;
}

}  // namespace rm::cluster
