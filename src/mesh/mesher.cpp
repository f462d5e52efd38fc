#include "mesh/mesher.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include "engine/field.h"
#include "mesh/cube_table.h"
#include "mesh/sharp.h"
#include "render/palette.h"
#include "schedule/parallel_for.h"
#include "sdf/evaluate.h"

namespace rm::mesh {

// The pruning rule. A box of grid points with centre c and half-diagonal r holds no surface when
//   |f(c)| * s > r,   f = max(distance - level, distance to the bounds' box),
// because f's true distance to its zero set is at least s |f(c)|: the box-distance is exact, and
// the scene's estimate is trusted only as far as the renderer trusts it (its step factor, at most
// 1), halved again because fractal estimates are bounds that hold only near the surface.
// Meshing with prune = false samples every point, and the tests compare the two.
namespace {

constexpr int kBrick = 32;  // cells along a brick's side: one thread's unit of work
constexpr int kLeaf = 8;    // the smallest block that the rule may skip
constexpr int kSide = kBrick + 1;
constexpr int kPoints = kSide * kSide * kSide;
constexpr uint64_t kInterior = ~uint64_t(0);  // a vertex no other brick shares
constexpr int kKeyBits = 20;                  // grid points along an axis: below 2^20
// A vertex stays this fraction of a voxel off its edge's ends, so that no two coincide.
constexpr double kEdgeMargin = 1.0 / 1024;

struct Grid {
  double origin[3];
  double h;
  int cells[3];
  double clipCenter[3], clipHalf[3];
  float level;
  float trust;        // s in the rule above, outside the solid
  float trustInside;  // inside: s, or 0 where the scene has a fractal
};

}  // namespace

// A fractal's estimate inside the solid bounds nothing (the escape-time estimates are meant for
// the outside; inside, their magnitude can be anything).
bool hasFractal(const Program& p) {
  for (int i = 0; i < p.numInstrs; ++i) switch (p.code[i].op) {
      case Op::Mandelbulb:
      case Op::Menger:
      case Op::Mandelbox:
      case Op::QuaternionJulia:
      case Op::IterationProgram:
        return true;
      default:
        break;
    }
  return false;
}

namespace {

// The field the mesh is the zero set of, from the scene's estimate d at p.
inline double fieldValue(const Grid& g, const double p[3], float d) {
  double q[3], out = 0.0, inMax = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    q[i] = std::abs(p[i] - g.clipCenter[i]) - g.clipHalf[i];
    out += q[i] > 0 ? q[i] * q[i] : 0.0;
    inMax = std::max(inMax, q[i]);
  }
  const double box = std::sqrt(out) + std::min(inMax, 0.0);
  const double v = static_cast<double>(d) - g.level;
  if (std::isnan(v)) return std::max(box, g.h);  // no estimate: outside
  return std::max(v, box);
}

// Reused storage of one thread: nothing allocates per cell.
struct Workspace {
  float value[kPoints];
  uint32_t valueStamp[kPoints] = {};
  uint32_t edgeStamp[3 * kPoints] = {};
  uint32_t edgeVertex[3 * kPoints];
  uint32_t stamp = 0;
  std::vector<float> x, y, z, d;
  std::vector<int> slot;
  std::vector<int> leaves;  // x, y, z of each leaf's first cell, in the brick
  // Each vertex's grid edge: its first point, axis and the field at both ends (axis 3: a loop's
  // middle vertex).
  struct Bracket {
    double p[3];
    int axis;
    float a, b;
  };
  std::vector<Bracket> brackets;
  std::vector<float> normals;  // the field's unit gradient at each vertex
  // With sharp features: each loop as its length, its cell (x, y, z in the brick), whether the
  // table centres it, then its vertices; fanned once the normals are known.
  std::vector<uint32_t> loops;

  uint32_t nextStamp() {
    if (++stamp == 0) {  // wrapped: forget every old stamp
      std::fill(std::begin(valueStamp), std::end(valueStamp), 0u);
      std::fill(std::begin(edgeStamp), std::end(edgeStamp), 0u);
      stamp = 1;
    }
    return stamp;
  }
};

struct BrickOut {
  std::vector<float> positions, normals;
  std::vector<uint8_t> colors;
  std::vector<uint64_t> keys;  // the grid edge of each vertex, or kInterior
  std::vector<uint32_t> triangles;
  std::vector<uint32_t> candidates;  // sharp features: triangles whose chord may flip (sharp.h)
  uint64_t samples = 0;
  bool empty = true;
};

inline int pointIndex(int x, int y, int z) { return (z * kSide + y) * kSide + x; }

class BrickMesher {
 public:
  BrickMesher(const CompiledScene& scene, const Grid& grid, const MeshOptions& o)
      : scene_(scene), prog_(scene.program), g_(grid), o_(o), table_(cubeTable()) {}

  void run(Workspace& w, const int lo[3], BrickOut& out) const;

 private:
  void point(int gx, int gy, int gz, double p[3]) const {
    p[0] = g_.origin[0] + gx * g_.h;
    p[1] = g_.origin[1] + gy * g_.h;
    p[2] = g_.origin[2] + gz * g_.h;
  }
  // Evaluates the field at w.x/y/z (the scene's estimate, then fieldValue) into w.d.
  void evaluate(Workspace& w) const {
    w.d.resize(w.x.size());
    distanceField(prog_, w.x.data(), w.y.data(), w.z.data(), w.x.size(), w.d.data(), 1);
    for (size_t i = 0; i < w.x.size(); ++i) {
      const double p[3] = {w.x[i], w.y[i], w.z[i]};
      w.d[i] = static_cast<float>(fieldValue(g_, p, w.d[i]));
    }
  }
  void gather(Workspace& w, const int lo[3], const int size[3], int bx, int by, int bz,
              int n) const;
  void sample(Workspace& w, const int lo[3], uint64_t& samples) const;
  void cut(Workspace& w, const int lo[3], const int size[3], BrickOut& out) const;
  uint32_t edgeVertex(Workspace& w, const int lo[3], const int size[3], int x, int y, int z,
                      const float v[8], int e, BrickOut& out) const;
  void refine(Workspace& w, BrickOut& out) const;
  void finishVertices(Workspace& w, BrickOut& out) const;
  void emitLoops(Workspace& w, const int lo[3], BrickOut& out) const;

  const CompiledScene& scene_;
  const Program& prog_;
  const Grid& g_;
  const MeshOptions& o_;
  const CubeTable& table_;
};

// The leaves of the block of n cells at (bx, by, bz) in the brick that may hold surface: the
// block is tested, then its eight halves, down to leaves.
void BrickMesher::gather(Workspace& w, const int lo[3], const int size[3], int bx, int by, int bz,
                         int n) const {
  const int b[3] = {bx, by, bz};
  int ext[3];
  for (int i = 0; i < 3; ++i) ext[i] = std::min(n, size[i] - b[i]);
  if (ext[0] <= 0 || ext[1] <= 0 || ext[2] <= 0) return;
  if (o_.prune) {
    double c[3];
    for (int i = 0; i < 3; ++i) c[i] = g_.origin[i] + (lo[i] + b[i] + 0.5 * ext[i]) * g_.h;
    const Vec3<float> cf(static_cast<float>(c[0]), static_cast<float>(c[1]),
                         static_cast<float>(c[2]));
    const double v = fieldValue(g_, c, distanceAt(prog_, cf));
    const double r =
        0.5 * g_.h *
        std::sqrt(double(ext[0]) * ext[0] + double(ext[1]) * ext[1] + double(ext[2]) * ext[2]);
    if (v * (v > 0 ? g_.trust : -g_.trustInside) > r * 1.0001 + 1e-7 * g_.h) return;
  }
  if (n == kLeaf) {
    w.leaves.insert(w.leaves.end(), {bx, by, bz});
    return;
  }
  const int m = n / 2;
  for (int k = 0; k < 8; ++k)
    gather(w, lo, size, bx + (k & 1) * m, by + (k >> 1 & 1) * m, bz + (k >> 2 & 1) * m, m);
}

// The field at every point of the gathered leaves, once each.
void BrickMesher::sample(Workspace& w, const int lo[3], uint64_t& samples) const {
  const uint32_t stamp = w.nextStamp();
  w.x.clear(), w.y.clear(), w.z.clear(), w.slot.clear();
  for (size_t l = 0; l < w.leaves.size(); l += 3)
    for (int z = w.leaves[l + 2]; z <= w.leaves[l + 2] + kLeaf && z <= kBrick; ++z)
      for (int y = w.leaves[l + 1]; y <= w.leaves[l + 1] + kLeaf && y <= kBrick; ++y)
        for (int x = w.leaves[l]; x <= w.leaves[l] + kLeaf && x <= kBrick; ++x) {
          const int s = pointIndex(x, y, z);
          if (w.valueStamp[s] == stamp) continue;
          w.valueStamp[s] = stamp;
          double p[3];
          point(lo[0] + x, lo[1] + y, lo[2] + z, p);
          w.x.push_back(static_cast<float>(p[0]));
          w.y.push_back(static_cast<float>(p[1]));
          w.z.push_back(static_cast<float>(p[2]));
          w.slot.push_back(s);
        }
  evaluate(w);
  for (size_t i = 0; i < w.slot.size(); ++i) w.value[w.slot[i]] = w.d[i];
  samples += w.slot.size();
}

// Marching cubes over the gathered leaves' cells.
void BrickMesher::cut(Workspace& w, const int lo[3], const int size[3], BrickOut& out) const {
  w.brackets.clear();
  w.loops.clear();
  for (size_t l = 0; l < w.leaves.size(); l += 3) {
    const int x0 = w.leaves[l], y0 = w.leaves[l + 1], z0 = w.leaves[l + 2];
    const int x1 = std::min(x0 + kLeaf, size[0]), y1 = std::min(y0 + kLeaf, size[1]),
              z1 = std::min(z0 + kLeaf, size[2]);
    for (int z = z0; z < z1; ++z)
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
          float v[8];
          int bits = 0;
          for (int c = 0; c < 8; ++c) {
            v[c] = w.value[pointIndex(x + (c & 1), y + (c >> 1 & 1), z + (c >> 2 & 1))];
            bits |= (v[c] < 0.0f) << c;
          }
          int loopVertex[12];
          for (int t = 0, first = 0; t < table_.loops[bits];
               first += table_.loopLength[bits][t++]) {
            const int len = table_.loopLength[bits][t];
            for (int k = 0; k < len; ++k)
              loopVertex[k] = static_cast<int>(
                  edgeVertex(w, lo, size, x, y, z, v, table_.edges[bits][first + k], out));
            if (o_.sharpAngle > 0) {  // fanned by emitLoops
              w.loops.insert(w.loops.end(), {uint32_t(len), uint32_t(x), uint32_t(y), uint32_t(z),
                                             uint32_t(table_.loopCentred[bits][t])});
              w.loops.insert(w.loops.end(), loopVertex, loopVertex + len);
              continue;
            }
            if (!table_.loopCentred[bits][t]) {
              for (int k = 1; k + 1 < len; ++k)
                out.triangles.insert(out.triangles.end(),
                                     {uint32_t(loopVertex[0]), uint32_t(loopVertex[k]),
                                      uint32_t(loopVertex[k + 1])});
              continue;
            }
            // The loop's own vertex, at its corners' mean (finishVertices moves it onto the
            // surface).
            const uint32_t c = static_cast<uint32_t>(out.keys.size());
            double m[3] = {0, 0, 0};
            for (int k = 0; k < len; ++k)
              for (int i = 0; i < 3; ++i) m[i] += out.positions[3 * loopVertex[k] + i] / len;
            for (double mi : m) out.positions.push_back(static_cast<float>(mi));
            out.keys.push_back(kInterior);
            w.brackets.push_back({{m[0], m[1], m[2]}, 3, 0.0f, 0.0f});
            for (int k = 0; k < len; ++k)
              out.triangles.insert(out.triangles.end(), {c, uint32_t(loopVertex[k]),
                                                         uint32_t(loopVertex[(k + 1) % len])});
          }
        }
  }
}

// The vertex of edge e of the cell at (x, y, z) (corner values v), made on its first use.
uint32_t BrickMesher::edgeVertex(Workspace& w, const int lo[3], const int size[3], int x, int y,
                                 int z, const float v[8], int e, BrickOut& out) const {
  const int axis = e / 4, c0 = table_.edgeCorner[e][0], c1 = table_.edgeCorner[e][1];
  const int q[3] = {x + (c0 & 1), y + (c0 >> 1 & 1), z + (c0 >> 2 & 1)};
  const int slot = axis * kPoints + pointIndex(q[0], q[1], q[2]);
  if (w.edgeStamp[slot] == w.stamp) return w.edgeVertex[slot];
  w.edgeStamp[slot] = w.stamp;
  const uint32_t index = static_cast<uint32_t>(out.keys.size());
  w.edgeVertex[slot] = index;
  // Where the field crosses zero along the edge, linearly (finishVertices refines it).
  const double a = v[c0], b = v[c1];
  double p[3];
  point(lo[0] + q[0], lo[1] + q[1], lo[2] + q[2], p);
  w.brackets.push_back({{p[0], p[1], p[2]}, axis, v[c0], v[c1]});
  p[axis] += std::clamp(a / (a - b), kEdgeMargin, 1.0 - kEdgeMargin) * g_.h;
  for (double c : p) out.positions.push_back(static_cast<float>(c));
  const int o1 = (axis + 1) % 3, o2 = (axis + 2) % 3;
  const bool shared = q[o1] == 0 || q[o1] == size[o1] || q[o2] == 0 || q[o2] == size[o2];
  const uint64_t gq[3] = {uint64_t(lo[0] + q[0]), uint64_t(lo[1] + q[1]), uint64_t(lo[2] + q[2])};
  out.keys.push_back(shared ? uint64_t(axis) << (3 * kKeyBits) | gq[2] << (2 * kKeyBits) |
                                  gq[1] << kKeyBits | gq[0]
                            : kInterior);
  return index;
}

// Each edge vertex moved closer to the field's zero by false position on its edge (two rounds:
// the estimate of a fractal is far from linear across a voxel).
void BrickMesher::refine(Workspace& w, BrickOut& out) const {
  const size_t n = w.brackets.size();
  std::vector<double> t0(n, 0.0), t1(n, 1.0), t(n);
  for (size_t i = 0; i < n; ++i) {
    const auto& br = w.brackets[i];
    t[i] = br.axis < 3 ? std::clamp(double(br.a) / (double(br.a) - br.b), 0.0, 1.0) : 0.0;
  }
  for (int round = 0; round < 2; ++round) {
    w.x.clear(), w.y.clear(), w.z.clear();
    for (size_t i = 0; i < n; ++i) {
      const auto& br = w.brackets[i];
      double p[3] = {br.p[0], br.p[1], br.p[2]};
      if (br.axis < 3) p[br.axis] += t[i] * g_.h;
      w.x.push_back(float(p[0])), w.y.push_back(float(p[1])), w.z.push_back(float(p[2]));
    }
    evaluate(w);
    for (size_t i = 0; i < n; ++i) {
      auto& br = w.brackets[i];
      if (br.axis == 3) continue;
      const float f = w.d[i];
      if (!std::isfinite(f)) continue;
      // Keep the end whose sign differs from f's.
      if ((f < 0.0f) == (br.a < 0.0f))
        t0[i] = t[i], br.a = f;
      else
        t1[i] = t[i], br.b = f;
      const double a = br.a, b = br.b;
      t[i] = a != b ? t0[i] + (t1[i] - t0[i]) * (a / (a - b)) : t[i];
    }
  }
  for (size_t i = 0; i < n; ++i) {
    const auto& br = w.brackets[i];
    if (br.axis == 3) continue;
    const double f = std::clamp(t[i], kEdgeMargin, 1.0 - kEdgeMargin);
    out.positions[3 * i + br.axis] = static_cast<float>(br.p[br.axis] + f * g_.h);
  }
}

// Normals (the field's gradient, by a tetrahedron of differences) and colours.
void BrickMesher::finishVertices(Workspace& w, BrickOut& out) const {
  const size_t n = out.keys.size();
  if (n > 0) {
    static constexpr float k[4][3] = {{1, -1, -1}, {-1, -1, 1}, {-1, 1, -1}, {1, 1, 1}};
    // A quarter voxel smooths a fractal's normals; sharp features need the faces' own normals
    // right up to the edge, so a hundredth there.
    const float e = static_cast<float>((o_.sharpAngle > 0 ? 0.01 : 0.25) * g_.h);
    w.x.resize(4 * n), w.y.resize(4 * n), w.z.resize(4 * n);
    for (size_t i = 0; i < n; ++i)
      for (int j = 0; j < 4; ++j) {
        w.x[4 * i + j] = out.positions[3 * i] + e * k[j][0];
        w.y[4 * i + j] = out.positions[3 * i + 1] + e * k[j][1];
        w.z[4 * i + j] = out.positions[3 * i + 2] + e * k[j][2];
      }
    evaluate(w);
    w.normals.resize(3 * n);
    std::vector<size_t> moved;
    std::vector<float> target, before;
    for (size_t i = 0; i < n; ++i) {
      // sum k_j f(p + e k_j) = 4 e grad f, to second order; the mean of the four is f(p).
      double gr[3] = {0, 0, 0}, f = 0;
      for (int j = 0; j < 4; ++j) {
        f += 0.25 * w.d[4 * i + j];
        for (int a = 0; a < 3; ++a) gr[a] += k[j][a] * static_cast<double>(w.d[4 * i + j]);
      }
      const double len = std::sqrt(gr[0] * gr[0] + gr[1] * gr[1] + gr[2] * gr[2]);
      const bool ok = len > 0 && std::isfinite(len) && std::isfinite(f);
      for (int a = 0; a < 3; ++a)
        w.normals[3 * i + a] = ok ? static_cast<float>(gr[a] / len) : (a == 2 ? 1.f : 0.f);
      if (ok && w.brackets[i].axis == 3) {
        // A loop's middle vertex: one Newton step toward the surface, at most half a voxel,
        // kept where it brings the field closer to zero.
        const double g = len / (4 * e), step = std::clamp(-f / g, -0.5 * g_.h, 0.5 * g_.h);
        moved.push_back(i);
        for (int a = 0; a < 3; ++a) {
          target.push_back(out.positions[3 * i + a] + static_cast<float>(step * gr[a] / len));
        }
        before.push_back(static_cast<float>(f));
      }
    }
    if (!moved.empty()) {
      w.x.clear(), w.y.clear(), w.z.clear();
      for (size_t j = 0; j < moved.size(); ++j)
        w.x.push_back(target[3 * j]), w.y.push_back(target[3 * j + 1]),
            w.z.push_back(target[3 * j + 2]);
      evaluate(w);
      for (size_t j = 0; j < moved.size(); ++j)
        if (std::abs(w.d[j]) < std::abs(before[j]))
          std::copy(&target[3 * j], &target[3 * j] + 3, &out.positions[3 * moved[j]]);
    }
  }
  if (o_.colors && n > 0) {
    out.colors.resize(3 * n);
    for (size_t i = 0; i < n; ++i) {
      const Vec3<float> p = Vec3<float>::load(&out.positions[3 * i]);
      const SdfSample<float> s = rm::evaluate<true>(prog_, p);
      const int m =
          std::clamp(static_cast<int>(s.material), 0, std::max(prog_.numMaterials - 1, 0));
      Vec3<float> c(0.8f);
      if (prog_.numMaterials > 0) {
        const Material& mt = prog_.materials[m];
        c = mt.coloring == Coloring::Solid ? Vec3<float>::load(mt.color)
                                           : coloredColor(prog_, mt, s.info, p);
      }
      const float lin[3] = {c.x, c.y, c.z};
      for (int a = 0; a < 3; ++a) {
        const float u = std::clamp(lin[a], 0.0f, 1.0f);
        const float srgb = u <= 0.0031308f ? 12.92f * u : 1.055f * std::pow(u, 1 / 2.4f) - 0.055f;
        out.colors[3 * i + a] = static_cast<uint8_t>(std::lround(srgb * 255.0f));
      }
    }
  }
}

// Sharp features: each loop whose normals turn by more than the angle (and each the table
// centres) fans around its feature point; the others fan from their first corner.
void BrickMesher::emitLoops(Workspace& w, const int lo[3], BrickOut& out) const {
  const float cosAngle = std::cos(o_.sharpAngle * 3.14159265f / 180.0f);
  float p[36], n[36];
  for (size_t at = 0; at < w.loops.size();) {
    const int len = static_cast<int>(w.loops[at]);
    const uint32_t* v = &w.loops[at + 5];
    for (int k = 0; k < len; ++k)
      for (int a = 0; a < 3; ++a)
        p[3 * k + a] = out.positions[3 * v[k] + a], n[3 * k + a] = w.normals[3 * v[k] + a];
    const bool feature = isFeature(n, len, cosAngle);
    if (!w.loops[at + 4] && !feature) {
      for (int k = 1; k + 1 < len; ++k)
        out.triangles.insert(out.triangles.end(), {v[0], v[k], v[k + 1]});
    } else {
      double cell[3], hi[3], x[3];
      for (int a = 0; a < 3; ++a) {
        cell[a] = g_.origin[a] + (lo[a] + int(w.loops[at + 1 + a])) * g_.h;
        hi[a] = cell[a] + g_.h;
      }
      featurePoint(p, n, len, cell, hi, x);
      const uint32_t c = static_cast<uint32_t>(out.keys.size());
      double mean[3] = {0, 0, 0};
      for (int k = 0; k < len; ++k)
        for (int a = 0; a < 3; ++a) mean[a] += n[3 * k + a];
      const double ml = std::sqrt(mean[0] * mean[0] + mean[1] * mean[1] + mean[2] * mean[2]);
      for (int a = 0; a < 3; ++a) {
        out.positions.push_back(static_cast<float>(x[a]));
        w.normals.push_back(ml > 0 ? static_cast<float>(mean[a] / ml) : n[a]);
      }
      if (o_.colors) {
        const uint8_t rgb[3] = {out.colors[3 * v[0]], out.colors[3 * v[0] + 1],
                                out.colors[3 * v[0] + 2]};
        out.colors.insert(out.colors.end(), rgb, rgb + 3);
      }
      out.keys.push_back(kInterior);
      for (int k = 0; k < len; ++k) {
        if (feature) out.candidates.push_back(static_cast<uint32_t>(out.triangles.size() / 3));
        out.triangles.insert(out.triangles.end(), {c, v[k], v[(k + 1) % len]});
      }
    }
    at += 5 + len;
  }
}

void BrickMesher::run(Workspace& w, const int lo[3], BrickOut& out) const {
  int size[3];
  for (int i = 0; i < 3; ++i) size[i] = std::min(kBrick, g_.cells[i] - lo[i]);
  w.leaves.clear();
  gather(w, lo, size, 0, 0, 0, kBrick);
  if (w.leaves.empty()) return;
  out.empty = false;
  sample(w, lo, out.samples);
  cut(w, lo, size, out);
  refine(w, out);
  finishVertices(w, out);
  if (o_.sharpAngle > 0) emitLoops(w, lo, out);
  if (o_.normals) out.normals = w.normals;
}

int bricksAlong(int cells) { return (cells + kBrick - 1) / kBrick; }

}  // namespace

uint64_t MemorySink::memoryBytes() const {
  return mesh.positions.capacity() * 4 + mesh.normals.capacity() * 4 + mesh.colors.capacity() +
         mesh.triangles.capacity() * 4;
}

uint64_t workspaceBytes(int threads) {
  return uint64_t(threads > 0 ? threads : schedule::hardwareThreads()) *
         (sizeof(Workspace) + (1u << 20));
}

void MemorySink::add(const MeshChunk& c) {
  mesh.positions.insert(mesh.positions.end(), c.positions.begin(), c.positions.end());
  mesh.normals.insert(mesh.normals.end(), c.normals.begin(), c.normals.end());
  mesh.colors.insert(mesh.colors.end(), c.colors.begin(), c.colors.end());
  mesh.triangles.insert(mesh.triangles.end(), c.triangles.begin(), c.triangles.end());
}

bool sceneBounds(const CompiledScene& scene, Bounds& out) {
  const Program& p = scene.program;
  if (!(p.boundRadius >= 0.0f) || !std::isfinite(p.boundRadius)) return false;
  for (int i = 0; i < 3; ++i) {
    out.lo[i] = p.boundCenter[i] - p.boundRadius;
    out.hi[i] = p.boundCenter[i] + p.boundRadius;
  }
  return true;
}

void gridCells(const MeshOptions& o, int cells[3]) {
  for (int i = 0; i < 3; ++i) {
    const double n = std::ceil((o.bounds.hi[i] - o.bounds.lo[i]) / o.voxel - 1e-9) + 2;
    cells[i] = n < double(1 << kKeyBits) ? static_cast<int>(std::max(n, 2.0)) : (1 << kKeyBits);
  }
}

namespace {

void checkOptions(const MeshOptions& o) {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(o.bounds.lo[i]) || !std::isfinite(o.bounds.hi[i]) ||
        !(o.bounds.hi[i] > o.bounds.lo[i]))
      throw std::invalid_argument("the bounds must be finite and each maximum above its minimum");
  if (!(o.voxel > 0.0) || !std::isfinite(o.voxel))
    throw std::invalid_argument("the voxel size must be a number above 0");
  for (int i = 0; i < 3; ++i)
    if ((o.bounds.hi[i] - o.bounds.lo[i]) / o.voxel + 2 >= double(1 << kKeyBits) - 1)
      throw std::invalid_argument("the grid would have more than " +
                                  std::to_string((1 << kKeyBits) - 2) +
                                  " cells on a side; give a larger voxel");
  if (!std::isfinite(o.level)) throw std::invalid_argument("the level must be a finite number");
}

// Welds one layer's bricks (in their order) into a chunk: a vertex on a grid edge that another
// brick shares is looked up in `front` (the edges of this layer's bricks' sides and of the plane
// it shares with the layer before); every other vertex is new.
void weldLayer(std::vector<BrickOut>& bricks, std::unordered_map<uint64_t, uint32_t>& front,
               uint64_t& nextVertex, MeshChunk& chunk, std::vector<uint32_t>& candidates,
               bool normals, bool colors) {
  chunk.firstVertex = nextVertex;
  std::vector<uint32_t> remap;
  for (BrickOut& b : bricks) {
    const size_t n = b.keys.size();
    remap.resize(n);
    for (size_t i = 0; i < n; ++i) {
      if (b.keys[i] != kInterior) {
        auto [it, added] = front.try_emplace(b.keys[i], static_cast<uint32_t>(nextVertex));
        remap[i] = it->second;
        if (!added) continue;
      } else {
        remap[i] = static_cast<uint32_t>(nextVertex);
      }
      if (++nextVertex > std::numeric_limits<uint32_t>::max())
        throw std::length_error("the mesh has more than 4294967295 vertices; give a larger voxel");
      chunk.positions.insert(chunk.positions.end(), &b.positions[3 * i], &b.positions[3 * i] + 3);
      if (normals)
        chunk.normals.insert(chunk.normals.end(), &b.normals[3 * i], &b.normals[3 * i] + 3);
      if (colors) chunk.colors.insert(chunk.colors.end(), &b.colors[3 * i], &b.colors[3 * i] + 3);
    }
    const uint32_t first = static_cast<uint32_t>(chunk.triangles.size() / 3);
    for (uint32_t t : b.candidates) candidates.push_back(first + t);
    for (uint32_t t : b.triangles) chunk.triangles.push_back(remap[t]);
    b = BrickOut();
  }
}

}  // namespace

MeshStats meshScene(const CompiledScene& scene, const MeshOptions& o, MeshSink& sink) {
  checkOptions(o);
  const auto start = std::chrono::steady_clock::now();
  Grid g{};
  g.h = o.voxel;
  gridCells(o, g.cells);
  for (int i = 0; i < 3; ++i) {
    // The grid centred on the bounds, a cell's margin beyond them on each side at least.
    const double span = g.cells[i] * g.h;
    g.origin[i] = 0.5 * (o.bounds.lo[i] + o.bounds.hi[i]) - 0.5 * span;
    g.clipCenter[i] = 0.5 * (o.bounds.lo[i] + o.bounds.hi[i]);
    g.clipHalf[i] = 0.5 * (o.bounds.hi[i] - o.bounds.lo[i]);
  }
  g.level = o.level;
  const float stepFactor = scene.settings.stepFactor > 0 ? scene.settings.stepFactor : 1.0f;
  g.trust = 0.5f * std::min(stepFactor, 1.0f);
  g.trustInside = hasFractal(scene.program) ? 0.0f : g.trust;

  MeshStats stats;
  for (int i = 0; i < 3; ++i) stats.cells[i] = g.cells[i], stats.origin[i] = g.origin[i];
  stats.voxel = g.h;
  const int nb[3] = {bricksAlong(g.cells[0]), bricksAlong(g.cells[1]), bricksAlong(g.cells[2])};
  stats.bricks = uint64_t(nb[0]) * nb[1] * nb[2];
  const BrickMesher mesher(scene, g, o);
  std::unordered_map<uint64_t, uint32_t> front;
  FeatureFlips flips;
  uint64_t nextVertex = 0;
  const int64_t perLayer = int64_t(nb[0]) * nb[1];
  for (int bz = 0; bz < nb[2]; ++bz) {
    std::vector<BrickOut> bricks(static_cast<size_t>(perLayer));
    schedule::parallelFor(perLayer, o.threads, [&](int64_t i) {
      if (o.cancel && o.cancel->load(std::memory_order_relaxed)) throw Cancelled();
      thread_local std::unique_ptr<Workspace> w;
      if (!w) w = std::make_unique<Workspace>();
      const int lo[3] = {int(i % nb[0]) * kBrick, int(i / nb[0]) * kBrick, bz * kBrick};
      mesher.run(*w, lo, bricks[static_cast<size_t>(i)]);
    });
    if (o.cancel && o.cancel->load(std::memory_order_relaxed)) throw Cancelled();
    for (const BrickOut& b : bricks) {
      stats.samples += b.samples;
      stats.emptyBricks += b.empty;
    }
    uint64_t held = workspaceBytes(o.threads) + front.size() * 48 + sink.memoryBytes();
    for (const BrickOut& b : bricks)
      held += b.positions.size() * 4 + b.normals.size() * 4 + b.colors.size() + b.keys.size() * 8 +
              b.triangles.size() * 4;
    if (o.maxMemory && 2 * held > o.maxMemory)  // the layer's chunk copies it
      throw MemoryLimit("the mesh held " + std::to_string(held >> 20) + " MiB at " +
                        std::to_string(100 * bz / nb[2]) + " % of the grid");
    MeshChunk chunk;
    std::vector<uint32_t> candidates;
    weldLayer(bricks, front, nextVertex, chunk, candidates, o.normals, o.colors);
    // Only the plane this layer shares with the next keeps its vertices.
    const uint64_t top = uint64_t(std::min((bz + 1) * kBrick, g.cells[2]));
    for (auto it = front.begin(); it != front.end();) {
      const uint64_t axis = it->first >> (3 * kKeyBits),
                     z = it->first >> (2 * kKeyBits) & ((1u << kKeyBits) - 1);
      it = axis != 2 && z == top ? std::next(it) : front.erase(it);
    }
    if (o.sharpAngle > 0) {
      std::unordered_set<uint32_t> next;
      if (bz + 1 < nb[2])
        for (const auto& [key, v] : front) next.insert(v);
      flips.layer(chunk.triangles, candidates, [&](uint32_t v) { return next.count(v) > 0; });
    }
    stats.triangles += chunk.triangles.size() / 3;
    sink.add(chunk);
    if (o.progress) o.progress(double(bz + 1) / nb[2]);
  }
  stats.vertices = nextVertex;
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return stats;
}

}  // namespace rm::mesh
