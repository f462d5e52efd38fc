// The list of shapes the scene language knows. Adding a shape: write its file (parameters,
// distance estimator, source) and add it here; the parser, the program and every backend follow.
#pragma once

#include "sdf/fractals/iteration_program.h"
#include "sdf/fractals/mandelbox.h"
#include "sdf/fractals/mandelbulb.h"
#include "sdf/fractals/menger.h"
#include "sdf/fractals/quaternion_julia.h"
#include "sdf/primitives/primitives.h"
#include "sdf/primitives/shapes2d.h"
#include "sdf/primitives/solids.h"

#define RM_FOR_EACH_SHAPE(X) \
  X(Sphere)                  \
  X(Plane)                   \
  X(Box)                     \
  X(Torus)                   \
  X(Cylinder)                \
  X(Capsule)                 \
  X(Cone)                    \
  X(CappedCone)              \
  X(Ellipsoid)               \
  X(RoundedCylinder)         \
  X(Pyramid)                 \
  X(Tetrahedron)             \
  X(Octahedron)              \
  X(Dodecahedron)            \
  X(Icosahedron)             \
  X(Slab)                    \
  X(Circle)                  \
  X(Rectangle)               \
  X(Polygon)                 \
  X(Text)                    \
  X(Mandelbulb)              \
  X(Menger)                  \
  X(Mandelbox)               \
  X(QuaternionJulia)         \
  X(IterationProgram)
