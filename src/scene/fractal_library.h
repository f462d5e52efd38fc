// The named fractal formulas: iteration programs (src/sdf/fractals/iteration_program.h) written
// once in scene-file YAML, so that `fractal: {formula: apollonian}` needs no steps. Keys given
// beside `formula` replace the formula's own (the parser merges them:
// src/scene/parser_fractal.cpp). To add a formula, add an entry to the table in fractal_library.cpp
// (a test renders every one) and a row to docs/scene-format.md, "Named formulas".
#pragma once

#include <string>
#include <vector>

namespace rm {

struct FractalFormula {
  const char* name;
  const char* description;  // one line, for `raymarch info` and the docs
  const char* source;       // who described it, and where
  const char* yaml;         // the fractal's keys: iterations, bailout, estimate, steps, ...
};

const std::vector<FractalFormula>& fractalFormulas();
// nullptr when there is none of that name.
const FractalFormula* findFractalFormula(const std::string& name);

}  // namespace rm
