// Host-side table of the registered shapes (name, opcode, parameter specs, optional hooks), made
// from the registry list; the scene parser, the compiler and the documentation tests read it.
#pragma once

#include <stdint.h>

#include <iterator>
#include <string>

#include "sdf/program.h"

namespace rm {

struct ShapeEntry {
  const char* name;
  Op op;
  const ParamSpec* params;
  int paramCount;
  int paramFloats;  // floats the parsed parameters take in the parameter block
  // The optional hooks of sdf/shape.h, or their defaults. A shape's block in the program is
  // paramFloats parsed floats followed by extraParams that prepare() fills.
  int extraParams;                                    // kExtraParams, else 0
  void (*prepare)(float* params, uint32_t features);  // else does nothing
  std::string (*check)(const float* params);          // else accepts any values in range
  float (*boundingRadius)(const float* params);       // else unbounded (-1)
  // kVariableExtras: the extras are as many as the parser gives (a polygon's edges), not fixed.
  bool variableExtras;
  // Flat shapes (kFlat, sdf/primitives/shapes2d.h): the radius of a disc about the origin in the
  // xy plane holding the outline (the prism's bound across z), else null.
  float (*flatRadius)(const float* params);
};

namespace detail {

template <class T>
constexpr int paramFloatsOf() {
  int n = 0;
  for (const ParamSpec& p : T::kParams) n += paramFloatCount(p.type);
  return n;
}
template <class T>
constexpr int extraParamsOf() {
  if constexpr (requires { T::kExtraParams; })
    return T::kExtraParams;
  else
    return 0;
}
template <class T>
void prepareOf(float* params, uint32_t features) {
  if constexpr (requires { T::prepare(params, features); }) T::prepare(params, features);
}
template <class T>
std::string checkOf(const float* params) {
  if constexpr (requires { T::check(params); })
    return T::check(params);
  else
    return {};
}
template <class T>
float boundingRadiusOf(const float* params) {
  if constexpr (requires { T::boundingRadius(params); })
    return T::boundingRadius(params);
  else
    return -1.0f;
}

template <class T>
constexpr bool variableExtrasOf() {
  if constexpr (requires { T::kVariableExtras; })
    return T::kVariableExtras;
  else
    return false;
}
template <class T>
constexpr float (*flatRadiusOf())(const float*) {
  if constexpr (requires { T::kFlat; })
    return &T::flatRadius;
  else
    return nullptr;
}

}  // namespace detail

#define RM_SHAPE_ENTRY(T)                   \
  {T::kName,                                \
   Op::T,                                   \
   T::kParams,                              \
   static_cast<int>(std::size(T::kParams)), \
   detail::paramFloatsOf<T>(),              \
   detail::extraParamsOf<T>(),              \
   &detail::prepareOf<T>,                   \
   &detail::checkOf<T>,                     \
   &detail::boundingRadiusOf<T>,            \
   detail::variableExtrasOf<T>(),           \
   detail::flatRadiusOf<T>()},
inline constexpr ShapeEntry kShapeTable[] = {RM_FOR_EACH_SHAPE(RM_SHAPE_ENTRY)};
#undef RM_SHAPE_ENTRY

// The entry of a shape opcode (the table is in opcode order).
inline const ShapeEntry& shapeEntry(Op op) { return kShapeTable[static_cast<int>(op)]; }
static_assert([] {
  for (int i = 0; i < kShapeOpCount; ++i)
    if (static_cast<int>(kShapeTable[i].op) != i) return false;
  return static_cast<int>(std::size(kShapeTable)) == kShapeOpCount;
}());

inline const ShapeEntry* findShape(const char* name) {
  for (const ShapeEntry& e : kShapeTable) {
    const char *a = e.name, *b = name;
    while (*a && *a == *b) ++a, ++b;
    if (*a == 0 && *b == 0) return &e;
  }
  return nullptr;
}

}  // namespace rm
