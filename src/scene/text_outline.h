// Text as outline edges for the `text` shape: each glyph's contours from a font through FreeType
// (Debian's libfreetype), curves flattened into short segments, laid out along the baseline with
// the font's advances and centred on the origin.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace rm {

class TextOutlineError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The font the text shape uses when none is named (DejaVu Sans, Debian's fonts-dejavu-core).
std::string defaultFontPath();

// Edges (x0, y0, x1, y1 each) of `text` (UTF-8) set in the font at `size` (the em square's side,
// in scene units). Throws TextOutlineError: the font cannot be read, a character it lacks.
std::vector<float> textEdges(const std::string& text, const std::string& fontPath, float size);

}  // namespace rm
