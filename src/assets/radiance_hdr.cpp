#include "assets/radiance_hdr.h"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include "assets/environment_map.h"
#include "core/input_limits.h"

namespace rm::assets {
namespace {

// A header longer than this is not a Radiance header (real ones are a few hundred bytes).
constexpr std::uint64_t kMaxHeaderBytes = limits::kMaxHdrHeaderBytes;
// Bytes a file may carry after its last scanline before it is refused as not what it says.
constexpr std::uint64_t kMaxTrailingBytes = limits::kMaxHdrTrailingBytes;

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw EnvironmentMapError("environment map '" + path + "': " + what);
}

// One header line, without its newline (and a carriage return before it, if any). False at the
// end of the file or when the header grows past kMaxHeaderBytes.
bool readLine(std::istream& in, std::string& line, std::uint64_t& used) {
  line.clear();
  for (int c; (c = in.get()) != EOF;) {
    if (++used > kMaxHeaderBytes) return false;
    if (c == '\n') {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      return true;
    }
    line.push_back(static_cast<char>(c));
  }
  return false;
}

// A short, printable version of a header line for messages.
std::string shown(const std::string& line) {
  std::string s;
  for (char c : line.substr(0, 60)) s += (c >= 32 && c < 127) ? c : '?';
  return line.size() > 60 ? s + "..." : s;
}

// A decimal size of at most 9 digits at text[at], with the index after it in `at`; -1 if none.
long readSize(const std::string& text, size_t& at) {
  long value = 0;
  size_t digits = 0;
  for (; at < text.size() && text[at] >= '0' && text[at] <= '9'; ++at, ++digits)
    if (digits < 9) value = value * 10 + (text[at] - '0');
  return digits == 0 ? -1 : digits > 9 ? 1000000000L : value;
}

// Reads the header up to and including the resolution line; returns its length in bytes.
std::uint64_t readHeader(std::istream& in, const std::string& path, int& width, int& height) {
  std::uint64_t used = 0;
  std::string line;
  if (!readLine(in, line, used) || (line != "#?RADIANCE" && line != "#?RGBE"))
    fail(path, "not a Radiance HDR image (it does not start with \"#?RADIANCE\" or \"#?RGBE\")");
  for (;;) {
    if (!readLine(in, line, used))
      fail(path, "the Radiance header has no end (no empty line within its first 64 KiB)");
    if (line.empty()) break;
    if (line.rfind("FORMAT=", 0) == 0 && line != "FORMAT=32-bit_rle_rgbe")
      fail(path, "pixel format '" + shown(line.substr(7)) +
                     "' is not supported (only 32-bit_rle_rgbe, red, green, blue)");
  }
  const bool complete = readLine(in, line, used);
  size_t at = 3;
  const long h = line.rfind("-Y ", 0) == 0 ? readSize(line, at) : -1;
  const bool mid = h >= 0 && line.compare(at, 4, " +X ") == 0;
  at += 4;
  const long w = mid ? readSize(line, at) : -1;
  if (!complete || w < 0 || at != line.size())
    fail(path, "the resolution line '" + shown(line) +
                   "' is not '-Y height +X width' (rows from the top, columns from the left)");
  if (w < 2 || h < 1 || w > kMaxEnvironmentWidth || w != 2 * h)
    fail(path, "the resolution line '" + shown(line) +
                   "' declares a size no map can have: an environment map is twice as wide as "
                   "high, at most " +
                   std::to_string(kMaxEnvironmentWidth) + " wide");
  width = static_cast<int>(w);
  height = static_cast<int>(h);
  return used;
}

// RGBE to linear floats, exactly as Radiance (and stb_image) define it: each mantissa times
// 2^(exponent - 136), or black when the exponent is 0.
void toFloat(const unsigned char rgbe[4], float* out) {
  if (rgbe[3] == 0) {
    out[0] = out[1] = out[2] = 0.0f;
    return;
  }
  const float scale = static_cast<float>(std::ldexp(1.0, rgbe[3] - 136));
  for (int c = 0; c < 3; ++c) out[c] = static_cast<float>(rgbe[c]) * scale;
}

// The bytes after the header, with the scanline being read, for bounds-checked reads.
struct RgbeReader {
  const std::string& path;
  const std::vector<unsigned char>& bytes;
  size_t at = 0;
  int row = 0, rows = 0;
  const unsigned char* take(size_t n) {
    if (bytes.size() - at < n)
      fail(path,
           "cut short at scanline " + std::to_string(row + 1) + " of " + std::to_string(rows));
    at += n;
    return &bytes[at - n];
  }
  [[noreturn]] void bad(const std::string& what) {
    fail(path, "scanline " + std::to_string(row + 1) + " of " + std::to_string(rows) + ": " + what);
  }
};

// A scanline stored as plain RGBE texels, one after another.
void readFlatRow(RgbeReader& t, int width, float* out) {
  for (int x = 0; x < width; ++x) {
    const unsigned char* rgbe = t.take(4);
    if (rgbe[0] == 1 && rgbe[1] == 1 && rgbe[2] == 1)
      t.bad(
          "old-style run-length encoding (1,1,1 repeat markers) is not supported; save the map "
          "again with a current tool");
    toFloat(rgbe, out + 3 * x);
  }
}

// A run-length encoded scanline: 2, 2, width / 256, width % 256, then the red, green, blue and
// exponent bytes of the whole row in turn, each as runs (128 + n, value) and literals (n, n bytes).
void readRleRow(RgbeReader& t, int width, std::vector<unsigned char>& row, float* out) {
  const unsigned char* head = t.take(4);
  if (head[0] != 2 || head[1] != 2 || (head[2] << 8 | head[3]) != width)
    t.bad("not a run-length encoded scanline of " + std::to_string(width) + " texels");
  for (int c = 0; c < 4; ++c)
    for (int x = 0; x < width;) {
      const int count = *t.take(1);
      const int n = count > 128 ? count - 128 : count;
      if (n == 0) t.bad("a run of no texels");
      if (n > width - x) t.bad("a run of " + std::to_string(n) + " texels past the end of the row");
      if (count > 128) {
        const unsigned char value = *t.take(1);
        for (int i = 0; i < n; ++i) row[4 * (x + i) + c] = value;
      } else {
        const unsigned char* literal = t.take(static_cast<size_t>(n));
        for (int i = 0; i < n; ++i) row[4 * (x + i) + c] = literal[i];
      }
      x += n;
    }
  for (int x = 0; x < width; ++x) toFloat(&row[4 * x], out + 3 * x);
}

}  // namespace

std::vector<float> readRadianceHdr(const std::string& path, int& width, int& height) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  if (!in || ec) fail(path, "cannot be read");
  const std::uint64_t header = readHeader(in, path, width, height);
  if (header > size) fail(path, "changed while it was read");
  const std::uint64_t have = size - header;
  const std::uint64_t w = width, h = height;
  // Run-length encoding is used for rows 8 to 32767 wide whose first bytes say so (2, 2 and a
  // width below 32768 cannot start a flat row: a stored texel has a mantissa of 128 or more).
  unsigned char first[4] = {};
  const bool rle = width >= 8 && in.read(reinterpret_cast<char*>(first), 4) && first[0] == 2 &&
                   first[1] == 2 && (first[2] & 0x80) == 0;
  // The smallest and largest files of this size: a run is at most 127 texels, a literal 128.
  const std::uint64_t least = rle ? h * (4 + 4 * 2 * ((w + 126) / 127)) : 4 * w * h;
  const std::uint64_t most = rle ? h * (4 + 4 * (w + (w + 127) / 128)) : 4 * w * h;
  if (have < least && !rle)
    fail(path, "cut short at scanline " + std::to_string(have / (4 * w) + 1) + " of " +
                   std::to_string(h) + " (" + std::to_string(have) + " bytes of texels, " +
                   std::to_string(least) + " needed)");
  if (have < least)
    fail(path, "cut short: " + std::to_string(have) + " bytes of texels, fewer than any " +
                   std::to_string(w) + " x " + std::to_string(h) + " image needs (" +
                   std::to_string(least) + ")");
  if (have > most + kMaxTrailingBytes)
    fail(path, std::to_string(have) + " bytes of texels, far more than a " + std::to_string(w) +
                   " x " + std::to_string(h) + " image can use (" + std::to_string(most) + ")");
  std::vector<unsigned char> bytes(have);
  in.clear();
  in.seekg(static_cast<std::streamoff>(header));
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(have)))
    fail(path, "cannot be read");
  std::vector<float> rgb(w * h * 3);
  std::vector<unsigned char> row(rle ? 4 * w : 0);
  RgbeReader t{path, bytes, 0, 0, height};
  for (; t.row < height; ++t.row) {
    float* out = &rgb[static_cast<size_t>(t.row) * w * 3];
    rle ? readRleRow(t, width, row, out) : readFlatRow(t, width, out);
  }
  return rgb;
}

}  // namespace rm::assets
