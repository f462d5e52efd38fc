#include "scene/palette.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace rm {

namespace {

// 1 / the distance between two stops; a hard edge where they share a position.
float inverseSpan(double span) { return span > 0.0 ? static_cast<float>(1.0 / span) : 1e30f; }

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// The colours of a .fract palette, in linear light.
std::vector<Vec3f> hexColors(const std::string& hexList) {
  std::vector<Vec3f> out;
  std::istringstream words(hexList);
  std::string w;
  while (words >> w) {
    if (!w.empty() && w.back() == ';') w.pop_back();
    if (w.empty()) continue;
    size_t used = 0;
    unsigned long rgb = 0;
    try {
      rgb = std::stoul(w, &used, 16);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != w.size() || w.size() > 6 || w[0] == '-' || w[0] == '+')
      throw std::invalid_argument("surface_color_palette: '" + w +
                                  "' is not a colour (six hexadecimal digits, RRGGBB)");
    out.emplace_back(srgbToLinear(static_cast<int>(rgb >> 16)),
                     srgbToLinear(static_cast<int>((rgb >> 8) & 255)),
                     srgbToLinear(static_cast<int>(rgb & 255)));
  }
  if (out.empty()) throw std::invalid_argument("surface_color_palette: no colours");
  return out;
}

// `count` colours sampled evenly from a palette of more (repeating: around its cycle), blending
// linearly between its colours: Mandelbulber's colours index 0 .. n (repeating) or 0 .. n - 1.
std::vector<Vec3f> resampled(const std::vector<Vec3f>& colors, int count, bool repeat) {
  const int n = static_cast<int>(colors.size());
  const double span = repeat ? n : n - 1, steps = repeat ? count : count - 1;
  std::vector<Vec3f> out;
  for (int j = 0; j < count; ++j) {
    const double u = j * span / steps;
    const int i = std::min(static_cast<int>(std::floor(u)), n - 1);
    const float f = static_cast<float>(u - i);
    out.push_back(mix(colors[i], colors[(i + 1) % n], f));
  }
  return out;
}

}  // namespace

std::vector<PaletteStop> paletteStops(const std::vector<Vec3f>& colors,
                                      const std::vector<float>& at, bool repeat) {
  const size_t n = colors.size();
  std::vector<PaletteStop> out(n);
  for (size_t i = 0; i < n; ++i) {
    PaletteStop& s = out[i];
    s.color[0] = colors[i].x, s.color[1] = colors[i].y, s.color[2] = colors[i].z;
    s.at = !at.empty() ? at[i]
           : repeat    ? static_cast<float>(i) / static_cast<float>(n)
           : n > 1     ? static_cast<float>(i) / static_cast<float>(n - 1)
                       : 0.0f;
  }
  for (size_t i = 0; i < n; ++i) {
    // The first stop's span is the wrap's, from the last stop to the first one period later.
    const double from = i > 0 ? out[i - 1].at : out[n - 1].at - 1.0;
    out[i].invSpan = inverseSpan(static_cast<double>(out[i].at) - from);
  }
  return out;
}

float srgbToLinear(int value) {
  const double c = value / 255.0;
  return static_cast<float>(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
}

std::string mandelbulberPaletteYaml(const std::string& hexList, double speed, double offset,
                                    bool repeat) {
  std::vector<Vec3f> colors = hexColors(hexList);
  const int n = static_cast<int>(colors.size());
  if (n == 1) colors.push_back(colors[0]);  // one colour: a palette of it, twice
  // Colour i sits at index (i + k n) * 256 (repeating), at t = i / n of our repeating palette
  // (i / (n - 1) of a clamped one); Mandelbulber's index is 5000 trap speed + 256 offset.
  const double period = repeat ? n : std::max(n - 1, 1);
  // (The scene format's numbers stop at 1e9: a faster palette is noise at any resolution.)
  const double scale = std::clamp(5000.0 * speed / 256.0 / period, -1e9, 1e9);
  const double shift = std::clamp(offset / period, -1e9, 1e9);
  if (n > kMaxPaletteColors) colors = resampled(colors, kMaxPaletteColors, repeat);
  std::string out = "coloring: orbit_trap, palette: [";
  for (size_t i = 0; i < colors.size(); ++i)
    out += (i ? ", [" : "[") + number(colors[i].x) + ", " + number(colors[i].y) + ", " +
           number(colors[i].z) + "]";
  out += std::string("], palette_repeat: ") + (repeat ? "true" : "false");
  out += ", color_scale: " + number(scale) + ", color_offset: " + number(shift);
  return out;
}

}  // namespace rm
