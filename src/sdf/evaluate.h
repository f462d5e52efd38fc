// Evaluator of a Program at a point: a stack machine written once for every lane type. No heap,
// no virtual calls; its stacks have the fixed depth the compiler guarantees.
#pragma once

#include "sdf/operators.h"
#include "sdf/program.h"

namespace rm {

template <class F>
struct SdfSample {
  F distance;
  F material;  // index into Program::materials, as a float lane
  SurfaceInfo<F> info;
};

template <class F>
RM_HD inline F smoothMin(F a, F b, float k) {
  // Polynomial smooth minimum (Inigo Quilez, "Smooth minimum").
  const F h = max(F(k) - abs(a - b), F(0.0f)) * F(1.0f / k);
  return min(a, b) - h * h * F(k * 0.25f);
}

template <class F>
RM_HD inline F repeatAxis(F v, float period, float limit) {
  if (period <= 0.0f) return v;
  F cell = round(v * F(1.0f / period));
  if (limit >= 0.0f) cell = clamp(cell, F(-limit), F(limit));
  return v - F(period) * cell;
}

// kInfo = false: distance only (marching). kInfo = true: also the material and surface info of the
// nearest shape (shading).
template <bool kInfo, class F>
RM_HD inline SdfSample<F> evaluate(const Program& prog, Vec3<F> p) {
  F dist[Program::kMaxStack];
  F mat[kInfo ? Program::kMaxStack : 1];
  SurfaceInfo<F> info[kInfo ? Program::kMaxStack : 1];
  Vec3<F> points[Program::kMaxStack];
  float scales[Program::kMaxStack];
  int sp = 0, psp = 0;
  float scale = 1.0f;
  for (int pc = 0; pc < prog.numInstrs; ++pc) {
    const Instr in = prog.code[pc];
    const float* prm = prog.params + in.param;
    switch (in.op) {
#define RM_SHAPE_CASE(T)                                           \
  case Op::T: {                                                    \
    SurfaceInfo<F> si;                                             \
    dist[sp] = T::template distance<kInfo>(p, prm, si) * F(scale); \
    if (kInfo) {                                                   \
      mat[sp] = F(static_cast<float>(in.material));                \
      info[sp] = si;                                               \
    }                                                              \
    ++sp;                                                          \
    break;                                                         \
  }
      RM_FOR_EACH_SHAPE(RM_SHAPE_CASE)
#undef RM_SHAPE_CASE
      case Op::PushPoint:
        points[psp] = p;
        scales[psp] = scale;
        ++psp;
        break;
      case Op::PopPoint:
        --psp;
        p = points[psp];
        scale = scales[psp];
        break;
      case Op::Translate:
        p = p - Vec3<F>::load(prm);
        break;
      case Op::Rotate:
        p = applyMat3(prm, p);
        break;
      case Op::Scale:
        p = p * F(1.0f / prm[0]);
        scale *= prm[0];
        break;
      case Op::Repeat:
        p = Vec3<F>(repeatAxis(p.x, prm[0], prm[3]), repeatAxis(p.y, prm[1], prm[4]),
                    repeatAxis(p.z, prm[2], prm[5]));
        break;
      case Op::Mirror:
        if (prm[0] != 0.0f) p.x = abs(p.x);
        if (prm[1] != 0.0f) p.y = abs(p.y);
        if (prm[2] != 0.0f) p.z = abs(p.z);
        break;
      case Op::Elongate:
        p = ops::elongate(p, prm);
        break;
      case Op::Twist:
        p = ops::twist(p, prm[0]);
        scale *= prm[1];
        break;
      case Op::Bend:
        p = ops::bend(p, prm[0]);
        scale *= prm[1];
        break;
      case Op::ScaleAxes:
        p = Vec3<F>(p.x * F(1.0f / prm[0]), p.y * F(1.0f / prm[1]), p.z * F(1.0f / prm[2]));
        scale *= prm[3];
        break;
      case Op::CircularArray:
        p = ops::circularArray(p, prm[1]);
        break;
      case Op::Revolve:
        p = Vec3<F>(sqrt(p.x * p.x + p.y * p.y) - F(prm[0]), p.z, F(0.0f));
        break;
      case Op::Extrude: {
        // The flat distance (world units) against the slab's, in the node's frame.
        const F a = dist[sp - 1], b = (abs(p.z) - F(prm[0])) * F(scale);
        const F ox = max(a, F(0.0f)), oy = max(b, F(0.0f));
        dist[sp - 1] = min(max(a, b), F(0.0f)) + sqrt(ox * ox + oy * oy);
        break;
      }
      case Op::Shell:
        dist[sp - 1] = abs(dist[sp - 1]) - F(0.5f * prm[0] * scale);
        break;
      case Op::Offset:
        dist[sp - 1] = dist[sp - 1] - F(prm[0] * scale);
        break;
      default: {
        // Binary combinations. The distances are in world units (scaled at the shapes), so a
        // blend radius, given in the node's own frame, is scaled the same way.
        --sp;
        const F a = dist[sp - 1], b = dist[sp];
        F d;
        MaskOf<F> takeB;  // which operand's material and info the result carries
        switch (in.op) {
          case Op::Union:
            d = min(a, b);
            takeB = b < a;
            break;
          case Op::Intersection:
            d = max(a, b);
            takeB = b > a;
            break;
          case Op::Subtraction:
            d = max(a, -b);
            takeB = a != a;  // always false: carving keeps the carved object's material
            break;
          case Op::SmoothUnion:
            d = smoothMin(a, b, prm[0] * scale);
            takeB = b < a;
            break;
          case Op::SmoothIntersection:
            d = -smoothMin(-a, -b, prm[0] * scale);
            takeB = b > a;
            break;
          case Op::Mix:
            d = mix(a, b, F(prm[0]));
            takeB = F(prm[0]) > F(0.5f);
            break;
          default:  // Op::SmoothSubtraction
            d = -smoothMin(-a, b, prm[0] * scale);
            takeB = a != a;
            break;
        }
        dist[sp - 1] = d;
        if (kInfo) {
          mat[sp - 1] = select(takeB, mat[sp], mat[sp - 1]);
          info[sp - 1].trap = select(takeB, info[sp].trap, info[sp - 1].trap);
          info[sp - 1].iterations = select(takeB, info[sp].iterations, info[sp - 1].iterations);
        }
        break;
      }
    }
  }
  SdfSample<F> out;
  out.distance = dist[0];
  if (kInfo) {
    out.material = mat[0];
    out.info = info[0];
  } else {
    out.material = F(0.0f);
  }
  return out;
}

template <class F>
RM_HD inline F distanceAt(const Program& prog, const Vec3<F>& p) {
  return evaluate<false>(prog, p).distance;
}

}  // namespace rm
