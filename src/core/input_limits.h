// Every limit on what the program reads, in one place: the YAML texts (scene files, --set values,
// Python's scene text: checked by scene/input_limits.h's loader) and the files a scene names
// (environment maps: checked by assets/environment_map.cpp and assets/radiance_hdr.cpp). A later
// input (the explorer's requests, imported files) takes its limits from here too.
// docs/scene-format.md, "Limits", lists them for users.
#pragma once

#include <cstddef>
#include <cstdint>

namespace rm::limits {

// YAML texts.
constexpr size_t kMaxTextBytes = 16u << 20;   // one scene file or value, in bytes
constexpr int kMaxYamlDepth = 256;            // lists and maps nested in one another
constexpr long kMaxYamlNodes = 1000000;       // values, every use of an alias counted
constexpr size_t kMaxScalarBytes = 1u << 20;  // one value (a number, a word, a path)

// Environment maps (EXR and Radiance HDR).
constexpr int kMaxMapWidth = 8192;                         // texels; the height is half the width
constexpr std::uint64_t kMaxHdrHeaderBytes = 64 * 1024;    // a Radiance header
constexpr std::uint64_t kMaxHdrTrailingBytes = 64 * 1024;  // bytes after the last scanline

}  // namespace rm::limits
