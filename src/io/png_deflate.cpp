#include "io/png_deflate.h"

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <thread>

#include "io/atomic_file.h"

namespace rm::io {
namespace {

constexpr int kLevel = 1;  // chosen by measurement: docs/PERFORMANCE.md, "The PNG encode"

struct Band {
  int y0 = 0, y1 = 0;
  std::vector<unsigned char> deflated;
  uLong adler = 1;  // of the band's filtered bytes
  bool failed = false;
};

// Filters rows [band.y0, band.y1) with Sub and deflates them as raw deflate data.
void deflateBand(Band& band, bool last, size_t rowBytes, int bpp, const PngRowBytes& rows,
                 std::vector<unsigned char>& raw, std::vector<unsigned char>& filtered) {
  const size_t stride = rowBytes + 1;
  filtered.resize(stride * static_cast<size_t>(band.y1 - band.y0));
  for (int y = band.y0; y < band.y1; ++y) {
    rows(y, raw.data());
    unsigned char* out = &filtered[stride * static_cast<size_t>(y - band.y0)];
    out[0] = 1;  // Sub: each byte less the byte of the pixel to its left
    const size_t b = static_cast<size_t>(bpp);
    std::memcpy(out + 1, raw.data(), std::min(b, rowBytes));
    for (size_t i = b; i < rowBytes; ++i)
      out[1 + i] = static_cast<unsigned char>(raw[i] - raw[i - b]);
  }
  band.adler = adler32(1L, filtered.data(), static_cast<uInt>(filtered.size()));
  z_stream zs{};
  if (deflateInit2(&zs, kLevel, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
    band.failed = true;
    return;
  }
  band.deflated.resize(deflateBound(&zs, filtered.size()) + 16);
  zs.next_in = filtered.data();
  zs.avail_in = static_cast<uInt>(filtered.size());
  zs.next_out = band.deflated.data();
  zs.avail_out = static_cast<uInt>(band.deflated.size());
  const int rc = deflate(&zs, last ? Z_FINISH : Z_SYNC_FLUSH);
  band.failed = last ? rc != Z_STREAM_END : (rc != Z_OK || zs.avail_in != 0);
  band.deflated.resize(zs.total_out);
  deflateEnd(&zs);
}

}  // namespace

std::vector<unsigned char> deflatePngRows(int height, size_t rowBytes, int bytesPerPixel,
                                          const PngRowBytes& rows, const std::atomic<bool>* cancel,
                                          int threads) {
  // Bands of about 1 MB of image data (at least 16 rows), so that each thread has several.
  const int bandRows = static_cast<int>(std::clamp<size_t>((1u << 20) / (rowBytes + 1), 16, 4096));
  std::vector<Band> bands;
  for (int y = 0; y < height; y += bandRows) bands.push_back({y, std::min(height, y + bandRows)});
  if (bands.empty()) bands.push_back({0, 0});
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min<int>(threads, static_cast<int>(bands.size()));
  std::atomic<size_t> next{0};
  auto work = [&] {
    std::vector<unsigned char> raw(rowBytes), filtered;
    for (size_t i; (i = next.fetch_add(1)) < bands.size();) {
      if (cancel && cancel->load(std::memory_order_relaxed)) return;
      deflateBand(bands[i], i + 1 == bands.size(), rowBytes, bytesPerPixel, rows, raw, filtered);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (cancel && cancel->load()) return {};
  std::vector<unsigned char> out = {0x78, 0x01};  // deflate, 32 KiB window, fastest level
  uLong adler = 1;
  for (const Band& b : bands) {
    if (b.failed) throw FileError("the PNG compression (zlib) failed");
    out.insert(out.end(), b.deflated.begin(), b.deflated.end());
    const size_t length = (rowBytes + 1) * static_cast<size_t>(b.y1 - b.y0);
    adler = adler32_combine(adler, b.adler, static_cast<z_off_t>(length));
  }
  for (int shift = 24; shift >= 0; shift -= 8)
    out.push_back(static_cast<unsigned char>((adler >> shift) & 0xff));
  return out;
}

}  // namespace rm::io
