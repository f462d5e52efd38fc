// Scene assets: immutable arrays of texels (environment maps now, textures later) that a compiled
// scene refers to by content id, not by address. A compiled scene stays plain data that means the
// same on every device and every rank: each renderer resolves the id to texels where it runs (the
// CPU reads the store's copy, a GPU its uploaded copy, a cluster worker the copy rank 0 sent it
// once), and binds them into its own copy of the scene (engine/assets.h).
#pragma once

#include <stdint.h>

#include <memory>
#include <vector>

namespace rm::assets {

struct Texels {
  uint64_t id = 0;  // contentId() of the values and their shape; never 0
  int32_t width = 0, height = 0, channels = 0;
  std::vector<float> values;  // row-major, channels interleaved
};

// The id of texels of this shape and these values: a 64-bit hash of both (never 0).
uint64_t contentId(int32_t width, int32_t height, int32_t channels, const float* values,
                   size_t count);

// Keeps texels for the life of the process (compiled scenes may outlive whatever loaded them) and
// returns the kept copy; texels with the same content are kept once. Throws std::invalid_argument
// when the count does not match the shape.
std::shared_ptr<const Texels> keepTexels(int32_t width, int32_t height, int32_t channels,
                                         std::vector<float> values);

// The kept texels with this id, or null.
std::shared_ptr<const Texels> findTexels(uint64_t id);

}  // namespace rm::assets
