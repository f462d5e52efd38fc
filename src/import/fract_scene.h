// The pieces of an imported scene's text (fract_import.cpp puts them together): the scene text
// with the .fract line each of its lines came from, and the sections Mandelbulber's main
// parameters become.
#pragma once

#include <string>
#include <vector>

#include "import/fract_values.h"

namespace rm::fract {

// Scene text written line by line, each with the .fract line it came from.
class SceneWriter {
 public:
  void line(const std::string& text, int source = 0) {
    text_ += text + "\n";
    sources_.push_back(source);
  }
  // "  key: value  # mandelbulber_key"
  void entry(int indent, const std::string& key, const std::string& value, SectionValues& from,
             const std::string& fractKey);
  const std::string& text() const { return text_; }
  const std::vector<int>& sources() const { return sources_; }

 private:
  std::string text_;
  std::vector<int> sources_;
};

std::string colourText(const Vec3d& c);

// render, camera, lights, environment: from [main_parameters].
void writeRender(SectionValues& main, SceneWriter& out);
void writeCamera(SectionValues& main, SceneWriter& out);
void writeLights(SectionValues& main, SceneWriter& out);
void writeEnvironment(SectionValues& main, SceneWriter& out);
// The fractal's material.
void writeMaterial(SectionValues& main, SceneWriter& out);

// One of Mandelbulber's primitives as a scene node: how it combines with everything before it in
// the calculation order (op; reversed: the primitive minus the rest), and the node's lines, the
// shape first, then its modifiers (fract_primitives.cpp).
struct PrimitiveNode {
  std::string op;
  bool reversed = false;
  std::vector<std::string> lines;
  int source = 0;
};
std::vector<PrimitiveNode> readPrimitives(SectionValues& main);

}  // namespace rm::fract
