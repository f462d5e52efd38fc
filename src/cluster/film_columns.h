// Films packed for the wire, losslessly (protocol.h): each field of FilmPixel (and, for a film
// with passes, of PassPixel) is a column coded in the smallest form that gives back its exact
// bits: one value for the whole film, bytes or 16-bit integers for counts, floats for sums that
// are exact in float, else the field's own type. Auxiliary fields can be left out (they decode as
// an empty pixel's).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/film.h"

namespace rm::cluster {

// Appends the film's pixels packed: its FilmPixel columns, then, where the film keeps passes, its
// PassPixel columns.
void packFilm(const FilmRegion& film, bool auxiliary, std::vector<uint8_t>& out);

// The packed pixels of a film of n pixels in [at, end), checked: every column's code and size.
class PackedFilm {
 public:
  // Throws ClusterError("<what>: <why>") when the bytes are not such a film (cut short, an unknown
  // column code, bytes left over).
  PackedFilm(const uint8_t* at, const uint8_t* end, size_t n, bool passes, const std::string& what);
  bool passes() const { return passes_; }
  // Calls put(pixels, passPixels, m) for the pixels m at a time, in order (passPixels: null
  // without passes).
  void unpack(const std::function<void(const FilmPixel*, const PassPixel*, size_t)>& put) const;

  struct Columns {
    std::vector<uint8_t> codes;
    std::vector<const uint8_t*> data;
  };

 private:
  size_t n_;
  bool passes_;
  Columns film_, pass_;
};

}  // namespace rm::cluster
