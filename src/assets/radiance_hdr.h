// Radiance RGBE (.hdr) images, read with every byte checked: the header (the "#?RADIANCE" or
// "#?RGBE" first line, FORMAT=32-bit_rle_rgbe if a format is named, a "-Y height +X width"
// resolution line), a file size that fits the declared size, and then the texels, flat or
// run-length encoded a scanline at a time. A file that is cut short, too large for its size or
// malformed is refused with a message naming the file and, for the texels, the scanline.
#pragma once

#include <string>
#include <vector>

namespace rm::assets {

// The image in `path` as linear RGB floats, interleaved, rows from the top; sets width and height.
// Throws EnvironmentMapError (environment_map.h) when the file is not a Radiance image it can read.
std::vector<float> readRadianceHdr(const std::string& path, int& width, int& height);

}  // namespace rm::assets
