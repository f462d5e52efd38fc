#include "cli/contact_sheet.h"

#include <algorithm>
#include <cmath>

#include "io/image_io.h"
#include "io/pixel_font.h"

namespace rm::cli {

ContactSheet::ContactSheet(int count, int frameWidth, int frameHeight, int maxThumbWidth)
    : count_(std::max(1, count)) {
  cols_ = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count_))));
  rows_ = (count_ + cols_ - 1) / cols_;
  thumbW_ = std::min(frameWidth, maxThumbWidth);
  thumbH_ = std::max(
      1, static_cast<int>(std::lround(static_cast<double>(thumbW_) * frameHeight / frameWidth)));
  width_ = cols_ * thumbW_ + (cols_ + 1) * kGap;
  height_ = rows_ * thumbH_ + (rows_ + 1) * kGap;
  rgb_.assign(static_cast<size_t>(width_) * height_ * 3, 0.12f);
}

ContactSheet::Label ContactSheet::label(int slot, int frame) const {
  // Digits 7 font pixels high, at 1/12 of the thumbnail's height or more (2 pixels a font pixel
  // from 168-pixel thumbnails), in a box with a margin of one font pixel.
  const int scale = std::max(1, thumbH_ / (12 * io::kGlyphHeight));
  const std::string text = std::to_string(frame);
  Label l;
  l.scale = scale;
  l.width = io::textWidth(text, scale) + 2 * scale;
  l.height = io::kGlyphHeight * scale + 2 * scale;
  l.x = kGap + (slot % cols_) * (thumbW_ + kGap);
  l.y = kGap + (slot / cols_) * (thumbH_ + kGap) + thumbH_ - l.height;
  return l;
}

void ContactSheet::add(int slot, const std::vector<float>& rgb, int w, int h, int frame) {
  if (slot < 0 || slot >= count_) return;
  const int x0 = kGap + (slot % cols_) * (thumbW_ + kGap);
  const int y0 = kGap + (slot / cols_) * (thumbH_ + kGap);
  // A box filter over each thumbnail pixel's footprint in the frame.
  for (int ty = 0; ty < thumbH_; ++ty) {
    const int sy0 = ty * h / thumbH_, sy1 = std::max(sy0 + 1, (ty + 1) * h / thumbH_);
    for (int tx = 0; tx < thumbW_; ++tx) {
      const int sx0 = tx * w / thumbW_, sx1 = std::max(sx0 + 1, (tx + 1) * w / thumbW_);
      float sum[3] = {0, 0, 0};
      for (int y = sy0; y < sy1 && y < h; ++y)
        for (int x = sx0; x < sx1 && x < w; ++x)
          for (int c = 0; c < 3; ++c) sum[c] += rgb[(static_cast<size_t>(y) * w + x) * 3 + c];
      const float n = static_cast<float>((std::min(sy1, h) - sy0) * (std::min(sx1, w) - sx0));
      float* out = &rgb_[(static_cast<size_t>(y0 + ty) * width_ + x0 + tx) * 3];
      for (int c = 0; c < 3; ++c) out[c] = sum[c] / n;
    }
  }
  // The frame number, where it fits.
  const Label l = label(slot, frame);
  if (l.width > thumbW_ || l.height > thumbH_) return;
  for (int y = l.y; y < l.y + l.height; ++y)
    for (int x = l.x; x < l.x + l.width; ++x)
      for (int c = 0; c < 3; ++c) rgb_[(static_cast<size_t>(y) * width_ + x) * 3 + c] = 0.05f;
  const float white[3] = {1.0f, 1.0f, 1.0f};
  io::drawText(rgb_, width_, height_, l.x + l.scale, l.y + l.scale, std::to_string(frame), l.scale,
               white);
}

void ContactSheet::write(const std::string& path, const std::atomic<bool>* cancel) const {
  io::writePng(path, width_, height_, rgb_, 8, cancel);
}

std::vector<size_t> contactSheetPicks(size_t frames, int every) {
  constexpr size_t kMax = 16;
  size_t n =
      every > 0 ? static_cast<size_t>(every) : std::max<size_t>(1, (frames + kMax - 1) / kMax);
  std::vector<size_t> out;
  for (size_t i = 0; i < frames; i += n) out.push_back(i);
  return out;
}

}  // namespace rm::cli
