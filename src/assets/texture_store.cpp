#include "assets/texture_store.h"

#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace rm::assets {
namespace {

std::mutex& storeMutex() {
  static std::mutex m;
  return m;
}

std::unordered_map<uint64_t, std::shared_ptr<const Texels>>& store() {
  static std::unordered_map<uint64_t, std::shared_ptr<const Texels>> s;
  return s;
}

// A 64-bit mix (the finaliser of MurmurHash3).
uint64_t mix(uint64_t h) {
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ull;
  h ^= h >> 33;
  return h;
}

}  // namespace

uint64_t contentId(int32_t width, int32_t height, int32_t channels, const float* values,
                   size_t count) {
  // Four independent lanes over 32-bit words, then mixed: fast enough to hash a large map at
  // memory speed; collisions between two maps of one render are not a practical concern.
  uint64_t lane[4] = {0x9e3779b97f4a7c15ull, 0xbf58476d1ce4e5b9ull, 0x94d049bb133111ebull,
                      0x2545f4914f6cdd1dull};
  size_t i = 0;
  for (; i + 4 <= count; i += 4)
    for (int k = 0; k < 4; ++k) {
      uint32_t w;
      std::memcpy(&w, values + i + k, sizeof w);
      lane[k] = (lane[k] ^ w) * 0x100000001b3ull;
    }
  for (; i < count; ++i) {
    uint32_t w;
    std::memcpy(&w, values + i, sizeof w);
    lane[0] = (lane[0] ^ w) * 0x100000001b3ull;
  }
  uint64_t h = mix(static_cast<uint64_t>(static_cast<uint32_t>(width)) << 32 |
                   static_cast<uint32_t>(height)) ^
               mix(static_cast<uint64_t>(channels) + count);
  for (uint64_t l : lane) h = mix(h ^ mix(l));
  return h == 0 ? 1 : h;
}

std::shared_ptr<const Texels> keepTexels(int32_t width, int32_t height, int32_t channels,
                                         std::vector<float> values) {
  if (width < 1 || height < 1 || channels < 1 ||
      values.size() != static_cast<size_t>(width) * height * channels)
    throw std::invalid_argument("texels: " + std::to_string(values.size()) + " values for " +
                                std::to_string(width) + " x " + std::to_string(height) + " x " +
                                std::to_string(channels));
  const uint64_t id = contentId(width, height, channels, values.data(), values.size());
  std::lock_guard<std::mutex> lock(storeMutex());
  auto& s = store();
  if (auto it = s.find(id); it != s.end()) return it->second;
  auto t = std::make_shared<Texels>();
  t->id = id;
  t->width = width;
  t->height = height;
  t->channels = channels;
  t->values = std::move(values);
  s[id] = t;
  return t;
}

std::shared_ptr<const Texels> findTexels(uint64_t id) {
  std::lock_guard<std::mutex> lock(storeMutex());
  auto& s = store();
  auto it = s.find(id);
  return it == s.end() ? nullptr : it->second;
}

}  // namespace rm::assets
