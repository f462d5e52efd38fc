// Palettes of the scene format (a material's `palette`): the stops the kernel reads, made from the
// colours and positions the parser read, and the material keys that reproduce a Mandelbulber
// palette, for importers of its files.
#pragma once

#include <string>
#include <vector>

#include "core/vec.h"
#include "sdf/program.h"

namespace rm {

// The most colours one palette holds (a scene's palettes together: Program::kMaxPaletteStops).
constexpr int kMaxPaletteColors = 16;

// The stops of a palette: colours (linear light) at positions `at` (0 to 1, in order; equal
// positions make a hard edge), or evenly spaced where `at` is empty: colour i at i / n for a
// repeating palette (the first colour comes again at 1), at i / (n - 1) for a clamped one.
std::vector<PaletteStop> paletteStops(const std::vector<Vec3f>& colors,
                                      const std::vector<float>& at, bool repeat);

// An 8-bit sRGB value (0-255) in linear light (the sRGB transfer function, IEC 61966-2-1).
float srgbToLinear(int value);

// The material keys, as YAML flow text without braces, that colour a surface as Mandelbulber's
// surface palette does: `hexList` is a .fract file's surface_color_palette ("717171 503f1e ;":
// 8-bit sRGB hex per colour, a trailing ';' allowed), `speed` its coloring_speed, `offset` its
// coloring_palette_offset. Mandelbulber (2.18 and earlier: shader_surface_color.cpp,
// color_palette.cpp; 2.19 and later convert such files to the same mapping) takes colour n of its
// colours at colour index 256 (n - offset) / speed and blends linearly to the next, repeating;
// its default colouring's index is 5000 times the orbit trap (the smallest |z|, as ours), so the
// keys are `coloring: orbit_trap`, the palette, `palette_repeat`, and the color_scale and
// color_offset that put the colours where Mandelbulber puts them. `repeat` false clamps the
// palette at its last colour instead of repeating it. Differences: the colours blend in linear
// light (Mandelbulber blends the 8-bit values), and a palette of more than kMaxPaletteColors
// colours is resampled to that many. Throws std::invalid_argument naming a malformed colour.
std::string mandelbulberPaletteYaml(const std::string& hexList, double speed, double offset,
                                    bool repeat);

}  // namespace rm
