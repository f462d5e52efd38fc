// Which frames to render and where each goes: frame specs ("0-99", "0-99:5", "1,5,10-20",
// "all") and printf-style output patterns ("frames/bulb_%04d.png").
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace rm::anim {

class FrameSpecError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The frames of a spec, in the order given, for an animation of `count` frames (0 .. count - 1).
// Items are separated by commas: N, A-B (A <= B), A-B:STEP (STEP >= 1), or "all". Throws
// FrameSpecError saying what is wrong: a bad number, a reversed range, a frame past the end, a
// frame listed twice.
std::vector<int> parseFrameSpec(const std::string& spec, int count);

// Whether a path holds a frame-number conversion (%d, %4d, %04d); "%%" is a literal percent.
bool hasFramePattern(const std::string& path);
// Throws FrameSpecError unless the path has exactly one %d-style conversion and no other.
void checkFramePattern(const std::string& path);
// The path for one frame: the conversion replaced by the frame number ("%%" by "%").
std::string framePath(const std::string& pattern, int frame);

}  // namespace rm::anim
