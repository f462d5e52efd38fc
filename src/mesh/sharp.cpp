#include "mesh/sharp.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace rm::mesh {

namespace {

// Eigenvalues w and eigenvectors (the columns of v) of the symmetric 3x3 matrix a, by Jacobi
// rotations.
void eigenSymmetric(double a[3][3], double w[3], double v[3][3]) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) v[i][j] = i == j;
  for (int sweep = 0; sweep < 32; ++sweep) {
    const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    if (off < 1e-30) break;
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        if (std::abs(a[p][q]) < 1e-300) continue;
        const double theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        const double t = (theta >= 0 ? 1 : -1) / (std::abs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1 / std::sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < 3; ++k) {  // a = J^T a J
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; ++k) {
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
  }
  for (int i = 0; i < 3; ++i) w[i] = a[i][i];
}

}  // namespace

bool isFeature(const float* n, int count, float cosAngle) {
  for (int i = 0; i < count; ++i)
    for (int j = i + 1; j < count; ++j)
      if (n[3 * i] * n[3 * j] + n[3 * i + 1] * n[3 * j + 1] + n[3 * i + 2] * n[3 * j + 2] <
          cosAngle)
        return true;
  return false;
}

void featurePoint(const float* p, const float* n, int count, const double lo[3], const double hi[3],
                  double out[3]) {
  double m[3] = {0, 0, 0};
  for (int i = 0; i < count; ++i)
    for (int k = 0; k < 3; ++k) m[k] += p[3 * i + k] / count;
  // A = sum n n^T, b = sum n (n . (p - m)): solve A y = b for y = x - m.
  double a[3][3] = {}, b[3] = {};
  for (int i = 0; i < count; ++i) {
    const double ni[3] = {n[3 * i], n[3 * i + 1], n[3 * i + 2]};
    const double d =
        ni[0] * (p[3 * i] - m[0]) + ni[1] * (p[3 * i + 1] - m[1]) + ni[2] * (p[3 * i + 2] - m[2]);
    for (int r = 0; r < 3; ++r) {
      b[r] += ni[r] * d;
      for (int c = 0; c < 3; ++c) a[r][c] += ni[r] * ni[c];
    }
  }
  double w[3], v[3][3];
  eigenSymmetric(a, w, v);
  const double top = std::max({w[0], w[1], w[2]});
  double y[3] = {0, 0, 0};
  for (int e = 0; e < 3; ++e) {
    if (!(w[e] > 0.1 * top) || top <= 0) continue;
    const double proj = (v[0][e] * b[0] + v[1][e] * b[1] + v[2][e] * b[2]) / w[e];
    for (int k = 0; k < 3; ++k) y[k] += proj * v[k][e];
  }
  for (int k = 0; k < 3; ++k) out[k] = std::clamp(m[k] + y[k], lo[k], hi[k]);
}

void FeatureFlips::layer(std::vector<uint32_t>& tri, const std::vector<uint32_t>& candidates,
                         const std::function<bool(uint32_t)>& onNextPlane) {
  constexpr uint32_t kDead = ~uint32_t(0);
  auto edgeKey = [](uint32_t a, uint32_t b) {
    return uint64_t(std::min(a, b)) << 32 | std::max(a, b);
  };
  std::vector<uint32_t> revived;  // triangles held back before, given with this layer
  for (uint32_t t : candidates) {
    uint32_t* T = &tri[3 * t];
    const uint64_t key = edgeKey(T[1], T[2]);
    auto it = open_.find(key);
    if (it == open_.end()) {
      open_.emplace(key, Open{t, false});
      continue;
    }
    uint32_t* P = it->second.held ? &held_[3 * it->second.triangle] : &tri[3 * it->second.triangle];
    const uint32_t c = T[0], a = T[1], b = T[2], c2 = P[0];
    // P is (c2, b, a); flip the shared chord a-b to c-c2, once per pair of feature points.
    if (P[1] != b || P[2] != a || c == c2 || !flipped_.insert(edgeKey(c, c2)).second) {
      open_.erase(it);
      continue;
    }
    T[0] = c, T[1] = a, T[2] = c2;
    P[0] = c, P[1] = c2, P[2] = b;
    if (it->second.held) {
      revived.insert(revived.end(), P, P + 3);
      P[0] = kDead;
    }
    open_.erase(it);
  }
  // What is left open: this layer's triangles on the next plane wait for it; the rest, and those
  // held from before, go out as they are.
  std::vector<uint32_t> keep;
  std::unordered_map<uint64_t, Open> next;
  for (const auto& [key, o] : open_) {
    if (o.held) {
      uint32_t* P = &held_[3 * o.triangle];
      if (P[0] != kDead) revived.insert(revived.end(), P, P + 3);
      continue;
    }
    uint32_t* T = &tri[3 * o.triangle];
    if (onNextPlane(T[1]) && onNextPlane(T[2])) {
      next.emplace(key, Open{static_cast<uint32_t>(keep.size() / 3), true});
      keep.insert(keep.end(), T, T + 3);
      T[0] = kDead;
    }
  }
  size_t w = 0;
  for (size_t i = 0; i < tri.size(); i += 3)
    if (tri[i] != kDead) tri[w++] = tri[i], tri[w++] = tri[i + 1], tri[w++] = tri[i + 2];
  tri.resize(w);
  tri.insert(tri.end(), revived.begin(), revived.end());
  held_ = std::move(keep);
  open_ = std::move(next);
  flipped_.clear();
}

}  // namespace rm::mesh
