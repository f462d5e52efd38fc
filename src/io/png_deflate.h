// The image data of a PNG, compressed on all cores: every row with the Sub filter, the rows in
// bands that threads deflate at once (zlib level 1), joined into the one zlib stream an IDAT
// chunk holds. A band is a raw deflate stream ended by a sync flush (byte-aligned and not final,
// so that the next band's blocks follow on), the last band by the final block; the Adler-32
// checksums of the bands are combined. Bands start with an empty window, which costs well under
// 1 % of the size at the band height used. The technique is pigz's (Mark Adler).
#pragma once

#include <atomic>
#include <functional>
#include <vector>

namespace rm::io {

// Writes the PNG sample bytes of row y (width x channels samples of bytesPerSample bytes, big
// endian) to `out`; called from several threads at once, for different rows.
using PngRowBytes = std::function<void(int y, unsigned char* out)>;

// The zlib stream (header, deflate data, Adler-32) of `height` rows of `rowBytes` bytes each,
// `bytesPerPixel` apart for the Sub filter. Empty if `cancel` was set meanwhile. `threads`: 0 for
// all cores. Throws FileError if zlib fails.
std::vector<unsigned char> deflatePngRows(int height, size_t rowBytes, int bytesPerPixel,
                                          const PngRowBytes& rows, const std::atomic<bool>* cancel,
                                          int threads = 0);

}  // namespace rm::io
