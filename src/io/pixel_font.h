// A 5 x 7 pixel font for the numbers stamped on pictures (the frame numbers of a contact sheet,
// the axes of a timeline):
// the digits, '.', '-', ' ' and 's' (seconds). Plain data and one drawing function, no font files.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rm::io {

inline constexpr int kGlyphWidth = 5, kGlyphHeight = 7;

// The rows of a character, top first, each 5 bits (the leftmost pixel the highest); nullptr for
// a character the font lacks.
inline const uint8_t* glyphRows(char c) {
  static const uint8_t digits[10][kGlyphHeight] = {
      {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}, {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E},
      {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}, {0x1E, 0x01, 0x01, 0x0E, 0x01, 0x01, 0x1E},
      {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}, {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E},
      {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}, {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08},
      {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}, {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}};
  static const uint8_t dot[kGlyphHeight] = {0, 0, 0, 0, 0, 0x0C, 0x0C};
  static const uint8_t dash[kGlyphHeight] = {0, 0, 0, 0x1F, 0, 0, 0};
  static const uint8_t space[kGlyphHeight] = {0, 0, 0, 0, 0, 0, 0};
  static const uint8_t s[kGlyphHeight] = {0, 0, 0x0E, 0x10, 0x0E, 0x01, 0x1E};
  if (c == 's') return s;
  if (c >= '0' && c <= '9') return digits[c - '0'];
  if (c == '.') return dot;
  if (c == '-') return dash;
  if (c == ' ') return space;
  return nullptr;
}

// The width in pixels of `text` drawn at `scale` (one pixel column between characters).
inline int textWidth(const std::string& text, int scale) {
  return text.empty() ? 0 : static_cast<int>(text.size()) * (kGlyphWidth + 1) * scale - scale;
}

// Draws `text` into an interleaved RGB image (width x height, 3 floats a pixel) with its top-left
// corner at (x, y), each font pixel a scale x scale square of `colour`; clipped to the image.
inline void drawText(std::vector<float>& rgb, int width, int height, int x, int y,
                     const std::string& text, int scale, const float colour[3]) {
  for (size_t i = 0; i < text.size(); ++i) {
    const uint8_t* rows = glyphRows(text[i]);
    if (!rows) continue;
    const int gx = x + static_cast<int>(i) * (kGlyphWidth + 1) * scale;
    for (int r = 0; r < kGlyphHeight; ++r)
      for (int c = 0; c < kGlyphWidth; ++c) {
        if (!(rows[r] & (0x10 >> c))) continue;
        for (int dy = 0; dy < scale; ++dy)
          for (int dx = 0; dx < scale; ++dx) {
            const int px = gx + c * scale + dx, py = y + r * scale + dy;
            if (px < 0 || py < 0 || px >= width || py >= height) continue;
            float* out = &rgb[(static_cast<size_t>(py) * width + px) * 3];
            for (int k = 0; k < 3; ++k) out[k] = colour[k];
          }
      }
  }
}

}  // namespace rm::io
