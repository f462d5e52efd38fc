// For the tests: how many pixels of two films of the same region differ in any bit of what the
// film keeps (sums, counts, auxiliary values, and the passes where both keep them; a film with
// passes and one without differ everywhere).
#pragma once

#include <cstring>

#include "engine/film.h"

namespace rm::test {

inline int differingPixels(const FilmRegion& a, const FilmRegion& b) {
  int bad = 0;
  const schedule::Rect& r = a.rect();
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x)
      if (std::memcmp(&a.at(x, y), &b.at(x, y), sizeof(FilmPixel)) != 0 ||
          a.hasPasses() != b.hasPasses() ||
          (a.hasPasses() && std::memcmp(&a.passAt(x, y), &b.passAt(x, y), sizeof(PassPixel)) != 0))
        ++bad;
  return bad;
}

}  // namespace rm::test
