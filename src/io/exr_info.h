// What an OpenEXR file holds, for `raymarch info FILE.exr`: its size, compression, channels (by
// layer, as compositors group them) and header attributes.
#pragma once

#include <string>

namespace rm::io {

// A readable description; throws FileError naming the file when it is not a readable EXR.
std::string describeExr(const std::string& path);

}  // namespace rm::io
