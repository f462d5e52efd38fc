#include "mesh/cube_table.h"

#include <cassert>
#include <utility>

namespace rm::mesh {

namespace {

struct P3 {
  double x[3];
};

P3 cornerAt(int c) { return {{double(c & 1), double(c >> 1 & 1), double(c >> 2 & 1)}}; }

int edgeBetween(const CubeTable& t, int c0, int c1) {
  for (int e = 0; e < 12; ++e)
    if ((t.edgeCorner[e][0] == c0 && t.edgeCorner[e][1] == c1) ||
        (t.edgeCorner[e][0] == c1 && t.edgeCorner[e][1] == c0))
      return e;
  assert(false);
  return -1;
}

// Whether edges a and b lie on a common face of the cell.
bool sharedFaces(const CubeTable& t, int a, int b) {
  const int ca = t.edgeCorner[a][0], cb = t.edgeCorner[b][0];
  const int axisA = a / 4, axisB = b / 4;
  for (int axis = 0; axis < 3; ++axis) {
    if (axis == axisA || axis == axisB) continue;
    // Both edges lie in the plane of this axis, on the same side.
    if ((ca >> axis & 1) == (cb >> axis & 1)) return true;
  }
  return false;
}

P3 midpoint(const CubeTable& t, int e) {
  const P3 a = cornerAt(t.edgeCorner[e][0]), b = cornerAt(t.edgeCorner[e][1]);
  P3 m;
  for (int i = 0; i < 3; ++i) m.x[i] = 0.5 * (a.x[i] + b.x[i]);
  return m;
}

// The segment p -> q of a face's cut, directed so that the loops it makes wind with the outside
// on their normal's side: seen from outside the cell, the inside corner `ref` lies clockwise of
// the segment.
void addSegment(const CubeTable& t, int p, int q, int ref, int axis, int side, int8_t* next) {
  const P3 a = midpoint(t, p), b = midpoint(t, q), r = cornerAt(ref);
  double d[3], v[3];
  for (int i = 0; i < 3; ++i) d[i] = b.x[i] - a.x[i], v[i] = r.x[i] - 0.5 * (a.x[i] + b.x[i]);
  const double cross[3] = {d[1] * v[2] - d[2] * v[1], d[2] * v[0] - d[0] * v[2],
                           d[0] * v[1] - d[1] * v[0]};
  const double outward = side ? 1.0 : -1.0;
  if (cross[axis] * outward > 0) std::swap(p, q);
  assert(next[p] < 0);
  next[p] = static_cast<int8_t>(q);
}

void buildCase(CubeTable& t, int bits) {
  int8_t next[12];
  for (int8_t& n : next) n = -1;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int b = 1 << (axis + 1) % 3, c = 1 << (axis + 2) % 3, base = side << axis;
      const int corner[4] = {base, base | b, base | b | c, base | c};  // around the face
      int cut[4], n = 0;  // cut[i]: the edge from corner i to corner i + 1, or -1
      for (int i = 0; i < 4; ++i) {
        const int c0 = corner[i], c1 = corner[(i + 1) % 4];
        const bool in0 = bits >> c0 & 1, in1 = bits >> c1 & 1;
        cut[i] = in0 != in1 ? edgeBetween(t, c0, c1) : -1;
        n += cut[i] >= 0;
      }
      if (n == 2) {
        int e[2], k = 0, ref = -1;
        for (int i = 0; i < 4; ++i) {
          if (cut[i] >= 0) e[k++] = cut[i];
          if (bits >> corner[i] & 1) ref = corner[i];
        }
        addSegment(t, e[0], e[1], ref, axis, side, next);
      } else if (n == 4) {
        // The inside corners are diagonal: each is cut off by itself.
        for (int i = 0; i < 4; ++i)
          if (bits >> corner[i] & 1)
            addSegment(t, cut[(i + 3) % 4], cut[i], corner[i], axis, side, next);
      }
    }
  bool seen[12] = {};
  int loops = 0, used = 0;
  for (int start = 0; start < 12; ++start) {
    if (next[start] < 0 || seen[start]) continue;
    int len = 0;
    for (int e = start; !seen[e]; e = next[e]) {
      assert(next[e] >= 0);
      seen[e] = true;
      t.edges[bits][used + len++] = static_cast<uint8_t>(e);
    }
    // Two corners on one face, not neighbours in the loop: the loop needs its middle vertex.
    bool centred = false;
    for (int i = 0; i < len; ++i)
      for (int j = i + 2; j < len; ++j) {
        if (i == 0 && j == len - 1) continue;
        centred = centred || sharedFaces(t, t.edges[bits][used + i], t.edges[bits][used + j]);
      }
    assert(loops < CubeTable::kMaxLoops);
    t.loopLength[bits][loops] = static_cast<uint8_t>(len);
    t.loopCentred[bits][loops] = centred;
    ++loops;
    used += len;
  }
  t.loops[bits] = static_cast<uint8_t>(loops);
}

CubeTable build() {
  CubeTable t{};
  for (int axis = 0, e = 0; axis < 3; ++axis)
    for (int c = 0; c < 8; ++c)
      if (!(c >> axis & 1)) {
        t.edgeCorner[e][0] = static_cast<uint8_t>(c);
        t.edgeCorner[e][1] = static_cast<uint8_t>(c | 1 << axis);
        ++e;
      }
  for (int bits = 0; bits < 256; ++bits) buildCase(t, bits);
  return t;
}

}  // namespace

const CubeTable& cubeTable() {
  static const CubeTable table = build();
  return table;
}

}  // namespace rm::mesh
