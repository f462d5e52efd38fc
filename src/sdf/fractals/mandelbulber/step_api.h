// What a formula step of an iteration program declares: the steps that reproduce Mandelbulber 2's
// formulas (each in a file of its own beside this one, with the source of its mathematics) are
// structs of this form, listed in steps.h. The parser (src/scene/parser_fractal.cpp) reads a
// step `{NAME: {keys...}}` through encode(), and the iteration-program estimator
// (sdf/fractals/iteration_program.h) calls apply() on every backend.
//
//   static constexpr const char* kName;   the step's kind in scene files ("mandelbox")
//   static constexpr const char* kDoc;    one line for the formula library's docs
//   static constexpr int kFloats;         the floats encode() writes (at most kMaxStepFloats)
//   static constexpr bool kUsesW;         the step reads or writes the orbit's fourth component
//   static void encode(StepArgs& a, float* q);
//                                         host only: the step's keys into q[0..kFloats) (zeroed
//                                         before), each through a's range checks
//   template <bool kW, class F>
//   RM_HD static void apply(const float* q, Vec3<F>& z, F& w, F& dr, const Vec3<F>& c, int i);
//                                         one application on the orbit z (and w, when kW), with
//                                         dr the running derivative as Mandelbulber's aux.DE
//                                         (scalar: the estimate is r / dr or 0.5 r log r / dr),
//                                         c the point the orbit started from (Mandelbulber's
//                                         aux.const_c) and i the iteration, counted from 0 as
//                                         Mandelbulber counts it
//
// A step adds no constant of its own unless Mandelbulber's formula does it inside: the importer
// (src/import/) follows it with an add_c or julia_c step where Mandelbulber adds c after it.
#pragma once

#include <array>
#include <string>

#include "core/vec.h"
#include "sdf/shape.h"

namespace rm::mbf {

constexpr int kMaxStepFloats = 64;

// A step's keys, as the parser reads them: each call takes one key (absent: the default), checks
// its range and fails at its position; keys no call took are errors ("unknown key").
class StepArgs {
 public:
  virtual ~StepArgs() = default;
  virtual float number(const char* key, float def, float lo = kNoMin, float hi = kNoMax) = 0;
  virtual int integer(const char* key, int def, int lo, int hi) = 0;
  virtual Vec3f vec3(const char* key, Vec3f def) = 0;
  virtual bool flag(const char* key, bool def) = 0;
  // Fails at the step: for constraints between keys.
  [[noreturn]] virtual void fail(const std::string& what) = 0;
};

// Mandelbulber's rotation of a vector by Euler angles in degrees (its CRotationMatrix
// SetRotation2 order, as its formulas use for "rotation" keys), row-major, for encode().
std::array<float, 9> mandelbulberRotation(Vec3f degrees);

}  // namespace rm::mbf
