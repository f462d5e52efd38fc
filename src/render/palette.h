// A material's colour by its colouring value: the value that follows the surface (orbit trap,
// iteration count, position), the position t it gives in a palette or gradient, and the palette's
// colour at t, interpolated in linear light between the stops around it.
#pragma once

#include "core/vec.h"
#include "sdf/program.h"
#include "sdf/shape.h"

namespace rm {

// The value a coloring follows at the hit point p (with the surface info of the shape hit).
template <class F>
RM_HD inline F coloringValue(const Material& mt, const SurfaceInfo<F>& info, const Vec3<F>& p) {
  if (mt.coloring == Coloring::OrbitTrap) return info.trap;
  if (mt.coloring == Coloring::Iterations) return info.iterations;
  const Vec3<F> axis = Vec3<F>::load(mt.colorAxis);
  const bool radial = mt.colorAxis[0] == 0.0f && mt.colorAxis[1] == 0.0f && mt.colorAxis[2] == 0.0f;
  return radial ? length(p) : dot(p, axis);
}

// The palette's colour at t. A repeating palette repeats every 1 of t, its last stop blending
// into its first across the wrap; a clamped one keeps its end colours beyond its ends. Each stop
// replaces the colour so far as t passes from the stop before it to this one, so one pass over
// the stops, the same for every lane, finds the segment a lane's t lies in.
template <class F>
RM_HD inline Vec3<F> paletteColor(const PaletteStop* stops, int count, bool repeat, F t) {
  const PaletteStop& first = stops[0];
  if (repeat) {
    // Beyond 2^24 floats have no fraction; clamping first keeps huge values (a primitive's
    // trap, 1e30, times a scale) from becoming inf - inf.
    t = clamp(t, F(-16777216.0f), F(16777216.0f));
    t = t - floor(t);
    t = select(t < F(first.at), t + F(1.0f), t);
  }
  Vec3<F> c = Vec3<F>::load(first.color);
  for (int k = 1; k < count; ++k) {
    const F w = clamp((t - F(stops[k - 1].at)) * F(stops[k].invSpan), F(0.0f), F(1.0f));
    c = mix(c, Vec3<F>::load(stops[k].color), w);
  }
  if (repeat) {
    const F w = clamp((t - F(stops[count - 1].at)) * F(first.invSpan), F(0.0f), F(1.0f));
    c = mix(c, Vec3<F>::load(first.color), w);
  }
  return c;
}

// The colour of a material that is coloured (its coloring is not solid) at the hit point p.
template <class F>
RM_HD inline Vec3<F> coloredColor(const Program& prog, const Material& mt,
                                  const SurfaceInfo<F>& info, const Vec3<F>& p) {
  const F t = coloringValue(mt, info, p) * F(mt.colorScale) + F(mt.colorOffset);
  if (mt.paletteCount > 0)
    return paletteColor(prog.palette + mt.paletteStart, mt.paletteCount, mt.paletteRepeat != 0, t);
  return mix(Vec3<F>::load(mt.color), Vec3<F>::load(mt.color2), clamp(t, F(0.0f), F(1.0f)));
}

}  // namespace rm
