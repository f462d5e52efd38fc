// Closed-form measures of a mesh for the tests: its enclosed volume (the divergence theorem:
// signed tetrahedra from the origin) and its area.
#pragma once

#include <cmath>

#include "mesh/mesher.h"

namespace rm::test {

inline double meshVolume(const mesh::Mesh& m) {
  double v = 0;
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    const float* a = &m.positions[3 * m.triangles[3 * t]];
    const float* b = &m.positions[3 * m.triangles[3 * t + 1]];
    const float* c = &m.positions[3 * m.triangles[3 * t + 2]];
    v += (double(a[0]) * (double(b[1]) * c[2] - double(b[2]) * c[1]) -
          double(a[1]) * (double(b[0]) * c[2] - double(b[2]) * c[0]) +
          double(a[2]) * (double(b[0]) * c[1] - double(b[1]) * c[0])) /
         6.0;
  }
  return v;
}

inline double meshArea(const mesh::Mesh& m) {
  double s = 0;
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    const float* a = &m.positions[3 * m.triangles[3 * t]];
    const float* b = &m.positions[3 * m.triangles[3 * t + 1]];
    const float* c = &m.positions[3 * m.triangles[3 * t + 2]];
    double u[3], w[3];
    for (int i = 0; i < 3; ++i) u[i] = double(b[i]) - a[i], w[i] = double(c[i]) - a[i];
    const double x = u[1] * w[2] - u[2] * w[1], y = u[2] * w[0] - u[0] * w[2],
                 z = u[0] * w[1] - u[1] * w[0];
    s += 0.5 * std::sqrt(x * x + y * y + z * z);
  }
  return s;
}

}  // namespace rm::test
