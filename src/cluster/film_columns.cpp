#include "cluster/film_columns.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <type_traits>

#include "cluster/transport.h"

namespace rm::cluster {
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

// PassPixel's fields: the light sums and AO always, the first sample's values auxiliary.
constexpr size_t kLight = offsetof(PassPixel, light), kPosition = offsetof(PassPixel, position);
constexpr int kPassFieldCount = kLightPasses * 3 + 7;
constexpr std::array<Field, kPassFieldCount> passFields() {
  std::array<Field, kPassFieldCount> f{};
  int i = 0;
  for (int k = 0; k < kLightPasses * 3; ++k)
    f[i++] = {kLight + k * sizeof(double), Kind::F64, false};
  f[i++] = {offsetof(PassPixel, ao), Kind::F64, false};
  f[i++] = {offsetof(PassPixel, firstSample), Kind::I32, true};
  for (int k = 0; k < 3; ++k) f[i++] = {kPosition + k * sizeof(float), Kind::F32, true};
  f[i++] = {offsetof(PassPixel, material), Kind::F32, true};
  f[i++] = {offsetof(PassPixel, trap), Kind::F32, true};
  return f;
}
constexpr std::array<Field, kPassFieldCount> kPassFields = passFields();

// A pixel type's columns.
struct Layout {
  const Field* fields;
  int count;
  size_t stride;
};
constexpr Layout kFilmLayout{kFields, static_cast<int>(sizeof kFields / sizeof kFields[0]),
                             sizeof(FilmPixel)};
constexpr Layout kPassLayout{kPassFields.data(), kPassFieldCount, sizeof(PassPixel)};
constexpr int kMaxFields = 32;
static_assert(kFilmLayout.count <= kMaxFields && kPassLayout.count <= kMaxFields);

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
void gather(const uint8_t* field, size_t n, size_t stride, T* out) {
  for (size_t i = 0; i < n; ++i) std::memcpy(out + i, field + i * stride, sizeof(T));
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
void scanField(const uint8_t* field, size_t n, size_t stride, Candidates& c) {
  T v[kChunk];
  gather(field, n, stride, v);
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
void pack(const uint8_t* field, size_t n, size_t stride, Code c, uint8_t* out) {
  T v[kChunk];
  gather(field, n, stride, v);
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
void unpackColumn(const uint8_t* in, size_t n, size_t stride, uint8_t* field) {
  for (size_t i = 0; i < n; ++i) {
    const T v = static_cast<T>(load<From>(in + i * sizeof(From)));
    std::memcpy(field + i * stride, &v, sizeof(T));
  }
}

template <class T>
void unpackColumn(const uint8_t* in, size_t n, size_t stride, Code c, uint8_t* field) {
  switch (c) {
    case kU8:
      return unpackColumn<uint8_t, T>(in, n, stride, field);
    case kU16:
      return unpackColumn<uint16_t, T>(in, n, stride, field);
    case kF32:
      return unpackColumn<float, T>(in, n, stride, field);
    default:
      return unpackColumn<T, T>(in, n, stride, field);
  }
}

// Calls scanField / pack / unpackColumn with the field's type.
template <class Fn>
void byKind(Kind k, Fn&& fn) {
  switch (k) {
    case Kind::F64:
      return fn(double{});
    case Kind::F32:
      return fn(float{});
    case Kind::I32:
      return fn(int32_t{});
  }
}

// One layout's columns of n pixels at px: the codes (with one-value fields' values), then the
// columns.
void packColumns(const uint8_t* px, size_t n, const Layout& L, bool auxiliary,
                 std::vector<uint8_t>& out) {
  Candidates c[kMaxFields];
  for (int f = 0; f < L.count; ++f)
    c[f].first = L.fields[f].kind == Kind::F64 ? load<uint64_t>(px + L.fields[f].offset)
                                               : load<uint32_t>(px + L.fields[f].offset);
  for (size_t at = 0; at < n; at += kChunk)
    for (int f = 0; f < L.count; ++f)
      if (auxiliary || !L.fields[f].auxiliary) {
        const uint8_t* field = px + at * L.stride + L.fields[f].offset;
        const size_t m = std::min(kChunk, n - at);
        byKind(L.fields[f].kind, [&](auto t) { scanField<decltype(t)>(field, m, L.stride, c[f]); });
      }
  Code codes[kMaxFields];
  size_t size = static_cast<size_t>(L.count);
  for (int f = 0; f < L.count; ++f) {
    const Kind k = L.fields[f].kind;
    codes[f] = auxiliary || !L.fields[f].auxiliary ? c[f].code(k) : kAbsent;
    size += codes[f] == kConst ? nativeSize(k) : codeSize(codes[f], k) * n;
  }
  const size_t start = out.size();
  out.resize(start + size);
  uint8_t* o = out.data() + start;
  for (int f = 0; f < L.count; ++f) {
    *o++ = codes[f];
    if (codes[f] == kConst) {
      std::memcpy(o, px + L.fields[f].offset, nativeSize(L.fields[f].kind));
      o += nativeSize(L.fields[f].kind);
    }
  }
  uint8_t* column[kMaxFields];
  for (int f = 0; f < L.count; ++f) {
    column[f] = o;
    o += codeSize(codes[f], L.fields[f].kind) * n;
  }
  for (size_t at = 0; at < n; at += kChunk) {
    const size_t m = std::min(kChunk, n - at);
    for (int f = 0; f < L.count; ++f) {
      const size_t s = codeSize(codes[f], L.fields[f].kind);
      if (s == 0) continue;
      const uint8_t* field = px + at * L.stride + L.fields[f].offset;
      uint8_t* dst = column[f] + at * s;
      byKind(L.fields[f].kind,
             [&](auto t) { pack<decltype(t)>(field, m, L.stride, codes[f], dst); });
    }
  }
}

// Checks one layout's columns of n pixels from `at` and finds them; returns where they end.
const uint8_t* parseColumns(const uint8_t* at, const uint8_t* end, size_t n, const Layout& L,
                            PackedFilm::Columns& p, const std::string& what) {
  auto bad = [&](const std::string& why) { return ClusterError(what + ": " + why); };
  p.codes.assign(static_cast<size_t>(L.count), kAbsent);
  p.data.assign(static_cast<size_t>(L.count), nullptr);
  for (int f = 0; f < L.count; ++f) {
    if (at >= end) throw bad("cut short");
    const uint8_t c = *at++;
    if (c > kNative || (c == kF32 && L.fields[f].kind != Kind::F64))
      throw bad("unknown column code " + std::to_string(c));
    p.codes[f] = c;
    if (c == kConst) {
      if (static_cast<size_t>(end - at) < nativeSize(L.fields[f].kind)) throw bad("cut short");
      p.data[f] = at;
      at += nativeSize(L.fields[f].kind);
    }
  }
  for (int f = 0; f < L.count; ++f) {
    const size_t s = codeSize(static_cast<Code>(p.codes[f]), L.fields[f].kind) * n;
    if (s == 0) continue;
    if (static_cast<size_t>(end - at) < s) throw bad("cut short");
    p.data[f] = at;
    at += s;
  }
  return at;
}

// The one-value fields into `base`.
void applyConstants(const PackedFilm::Columns& p, const Layout& L, uint8_t* base) {
  for (int f = 0; f < L.count; ++f)
    if (p.codes[f] == kConst)
      std::memcpy(base + L.fields[f].offset, p.data[f], nativeSize(L.fields[f].kind));
}

// The columns' values of pixels [at, at + m) over `pixels` (which hold the constants).
void unpackChunk(const PackedFilm::Columns& p, const Layout& L, size_t at, size_t m,
                 uint8_t* pixels) {
  for (int f = 0; f < L.count; ++f) {
    const Code code = static_cast<Code>(p.codes[f]);
    const size_t s = codeSize(code, L.fields[f].kind);
    if (s == 0) continue;
    const uint8_t* src = p.data[f] + at * s;
    uint8_t* field = pixels + L.fields[f].offset;
    byKind(L.fields[f].kind,
           [&](auto t) { unpackColumn<decltype(t)>(src, m, L.stride, code, field); });
  }
}

}  // namespace

void packFilm(const FilmRegion& film, bool auxiliary, std::vector<uint8_t>& out) {
  const size_t n = static_cast<size_t>(film.rect().area());
  // The film's pixels are contiguous, and so are its passes.
  packColumns(reinterpret_cast<const uint8_t*>(film.data()), n, kFilmLayout, auxiliary, out);
  if (film.hasPasses())
    packColumns(reinterpret_cast<const uint8_t*>(&film.passAt(film.rect().x0, film.rect().y0)), n,
                kPassLayout, auxiliary, out);
}

PackedFilm::PackedFilm(const uint8_t* at, const uint8_t* end, size_t n, bool passes,
                       const std::string& what)
    : n_(n), passes_(passes) {
  at = parseColumns(at, end, n, kFilmLayout, film_, what);
  if (passes) at = parseColumns(at, end, n, kPassLayout, pass_, what);
  if (at != end) throw ClusterError(what + ": bytes left over");
}

void PackedFilm::unpack(
    const std::function<void(const FilmPixel*, const PassPixel*, size_t)>& put) const {
  FilmPixel base = emptyFilmPixel();
  applyConstants(film_, kFilmLayout, reinterpret_cast<uint8_t*>(&base));
  PassPixel passBase = emptyPassPixel();
  if (passes_) applyConstants(pass_, kPassLayout, reinterpret_cast<uint8_t*>(&passBase));
  std::vector<FilmPixel> chunk(kChunk, base);
  std::vector<PassPixel> passChunk(passes_ ? kChunk : 0, passBase);
  for (size_t at = 0; at < n_; at += kChunk) {
    const size_t m = std::min(kChunk, n_ - at);
    unpackChunk(film_, kFilmLayout, at, m, reinterpret_cast<uint8_t*>(chunk.data()));
    if (passes_)
      unpackChunk(pass_, kPassLayout, at, m, reinterpret_cast<uint8_t*>(passChunk.data()));
    put(chunk.data(), passes_ ? passChunk.data() : nullptr, m);
  }
}

}  // namespace rm::cluster
