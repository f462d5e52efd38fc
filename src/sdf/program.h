// The compiled form of a scene's distance field: a flat, fixed-size, plain-data program (a
// postfix instruction list over a parameter block) that every backend evaluates. Being trivially
// copyable, the same bytes can be copied to GPU constant memory or sent over MPI.
#pragma once

#include <stdint.h>

#include "sdf/features.h"
#include "sdf/registry.h"

namespace rm {

enum class Op : uint16_t {
#define RM_SHAPE_OP(T) T,
  RM_FOR_EACH_SHAPE(RM_SHAPE_OP)
#undef RM_SHAPE_OP
  // Point transforms: PushPoint saves (point, scale); the transforms below change them for the
  // subtree; PopPoint restores them.
  PushPoint,
  PopPoint,
  Translate,  // p -= t                         params: t.xyz
  Rotate,     // p = M p (M = inverse rotation) params: row-major 3x3
  Scale,      // p /= s, distance *= s          params: s
  Repeat,     // p -= c round(p / c) per axis    params: c.xyz (0 = no repetition), limit.xyz
              //                                 (negative = unbounded)
  Mirror,     // p.a = |p.a| per flagged axis    params: flags.xyz
  // Shaping operators (sdf/operators.h), each a point transform like the above.
  Elongate,       // p -= clamp(p, -h, h)                     params: h.xyz
  Twist,          // p.xy turned by -k p.z; scale *= bound    params: k (radians/unit), bound
  Bend,           // p.xz turned by k p.x; scale *= bound     params: k (radians/unit), bound
  ScaleAxes,      // p /= s per axis, distance *= min(s)      params: s.xyz, min(s)
  CircularArray,  // p.xy folded into the sector about +x     params: n, 2 pi / n
  Revolve,        // p = (|p.xy| - r, p.z, 0): a flat shape spun about z   params: r
  // The distance at the top of the stack changed in place.
  Shell,    // |d| - t / 2 (t scaled)                          params: t
  Offset,   // d - r (r scaled)                                params: r
  Extrude,  // a flat shape's prism cut to |p.z| <= h          params: h
  // Combinations pop two distances and push one.
  Union,
  Intersection,
  Subtraction,  // first minus second
  SmoothUnion,  // params: blend radius k
  SmoothIntersection,
  SmoothSubtraction,
  Mix,  // (1 - t) first + t second                           params: t
  Count
};

inline constexpr int kShapeOpCount = static_cast<int>(Op::PushPoint);

struct Instr {
  Op op;
  uint16_t material;  // for shapes: index into Program::materials
  uint32_t param;     // offset into Program::params
};

// What a material's colour follows: nothing (solid), the fractal's orbit trap, its iteration
// count, or the hit point's position (along an axis, or the distance from the origin).
enum class Coloring : int32_t { Solid = 0, OrbitTrap = 1, Iterations = 2, Position = 3 };

// One colour of a palette (render/palette.h): its position in the palette, 0..1, and the inverse
// of the distance from the stop before it (for the first stop: from the last, across the wrap of
// a repeating palette); 1e30 where two stops share a position (a hard edge).
struct PaletteStop {
  float color[3];  // linear light
  float at;
  float invSpan;
};

// Phong: Lambert diffuse and a Blinn-Phong highlight; Pbr: Cook-Torrance with the GGX
// distribution, Smith visibility and Schlick's Fresnel (metallic / roughness).
enum class ShadingModel : int32_t { Phong = 0, Pbr = 1 };

struct Material {
  float color[3];
  float color2[3];  // second colour of the orbit-trap / iteration gradient
  float specular;   // strength of the Blinn-Phong highlight
  float shininess;  // its exponent
  Coloring coloring;
  float colorScale;  // gradient position t = clamp(value * colorScale + colorOffset, 0, 1)
  float colorOffset;
  ShadingModel model;
  float metallic;    // pbr: 0 dielectric, 1 metal (the colour tints reflections)
  float roughness;   // pbr: 0 mirror .. 1 matte; the glossiness of reflections
  float reflection;  // phong: the mirror reflection's weight, 0..1
  // coloring: position: the unit axis the coordinate is taken along; zero: the distance from the
  // origin instead.
  float colorAxis[3];
  // A palette instead of the color -> color2 gradient: paletteCount stops (0: none) from
  // Program::palette[paletteStart]; repeating (cyclic) or clamped at its ends.
  int32_t paletteStart;
  int32_t paletteCount;
  int32_t paletteRepeat;
};

// Trivial: value-initialise (Program p{}) to zero it.
struct Program {
  static constexpr int kMaxInstrs = 512;
  static constexpr int kMaxParams = 4096;
  static constexpr int kMaxMaterials = 64;
  static constexpr int kMaxStack = 32;  // both the distance and the point stack
  // The stops of all the materials' palettes together: two scenes in GPU constant memory (64 KiB)
  // leave room for this many.
  static constexpr int kMaxPaletteStops = 128;

  int32_t numInstrs;
  int32_t numParams;
  int32_t numMaterials;
  uint32_t features;     // Feature bits
  float boundCenter[3];  // a sphere containing every surface of the scene, when boundRadius >= 0
  float boundRadius;     // negative: unbounded (a plane, infinite repetition, ...)
  Instr code[kMaxInstrs];
  float params[kMaxParams];
  Material materials[kMaxMaterials];
  int32_t numPaletteStops;
  PaletteStop palette[kMaxPaletteStops];
};

}  // namespace rm
