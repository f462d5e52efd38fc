// Image file formats: PNG (8 or 16 bit, RGB or RGBA, libpng) and OpenEXR (float channels, with
// metadata). Images are written a row (PNG) or a band of rows (EXR) at a time from a source, so a
// large image needs no full-size copy; the writes go through writeAtomically() (atomic_file.h) or,
// for PNG, to an open descriptor such as standard output.
#pragma once

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "io/atomic_file.h"

namespace rm::io {

// Fills row y (channels values a pixel, display values in [0, 1]; others are clamped, NaN to 0).
using RowSource = std::function<void(int y, float* out)>;

struct PngSpec {
  int width = 0, height = 0;
  int channels = 3;  // 3: RGB, 4: RGBA (straight alpha)
  int bitDepth = 8;  // 8 or 16
  // Text chunks (key, text): a frame of a sequence names its frame ("raymarch.frame"), so that a
  // resumed sequence can tell another frame's file from its own.
  std::vector<std::pair<std::string, std::string>> text;
};

// A display value as a PNG sample of bitDepth bits: clamped to [0, 1] (NaN to 0), rounded.
// (Rounding half away from zero, as std::lround; the sum is exact in double, and the form
// vectorises: the PNG writer converts whole rows with it.)
inline unsigned pngSample(float v, int bitDepth) {
  v = v >= 0.0f ? std::min(v, 1.0f) : 0.0f;  // NaN to 0
  const float scaled = v * (bitDepth == 16 ? 65535.0f : 255.0f);
  return static_cast<unsigned>(static_cast<double>(scaled) + 0.5);
}

// To `path` atomically, or to the open descriptor `fd` (not closed). `cancel`: checked each row.
void writePng(const std::string& path, const PngSpec& spec, const RowSource& rows,
              const std::atomic<bool>* cancel = nullptr);
void writePngTo(int fd, const PngSpec& spec, const RowSource& rows,
                const std::atomic<bool>* cancel = nullptr);
// A whole interleaved RGB image of display values.
void writePng(const std::string& path, int width, int height, const std::vector<float>& rgb,
              int bitDepth, const std::atomic<bool>* cancel = nullptr);

struct Channel {
  std::string name;         // e.g. "R", "Z", "N.X", "steps"
  std::vector<float> data;  // width * height values
};

// Fills rows [y0, y0 + rows) of every channel: out[c][i] is channel c's value at pixel
// (i % width, y0 + i / width).
using BandSource = std::function<void(int y0, int rows, const std::vector<float*>& out)>;

struct ExrSpec {
  int width = 0, height = 0;
  std::vector<std::string> channels;
  // Header attributes: strings, and the standard camera matrices (row-major 4x4, OpenEXR's
  // row-vector convention: p' = p M) when hasCamera.
  std::vector<std::pair<std::string, std::string>> strings;
  bool hasCamera = false;
  float worldToCamera[16] = {}, worldToNDC[16] = {};
  // Channels stored as 16-bit floats (the others as 32-bit); written from the same float bands.
  std::vector<std::string> halfChannels;
};

void writeExr(const std::string& path, const ExrSpec& spec, const BandSource& bands,
              const std::atomic<bool>* cancel = nullptr);
void writeExr(const std::string& path, int width, int height, const std::vector<Channel>& channels);

struct Image {
  int width = 0, height = 0;
  std::vector<float> rgb;  // interleaved, [0, 1]
};
Image readPng(const std::string& path);

// What is wrong with an existing frame file that should hold frame `frame` at width x height
// (PNG or EXR): "" when it is whole (every chunk's checksum, or the EXR complete), of that size,
// and names that frame (or names none); else the reason, e.g. "it holds frame 7".
std::string frameFileProblem(const std::string& path, int width, int height, int frame);

}  // namespace rm::io
