// The marching-cubes case table: for each of the 256 sign patterns of a cell's corners, the
// triangles of the surface inside it, as cell edges. The table is built by rule, not typed in:
// on each face of the cell the crossings are joined by one fixed rule that sees only that face's
// four corners (where the inside corners are diagonal, each is cut off on its own), so the two
// cells that share a face always cut it alike and the mesh has no cracks; the joined crossings
// form closed loops around the cell, each a fan of triangles wound so that its normal points to
// the outside. (The face rule is Lorensen and Cline's marching cubes, 1987, made consistent as
// in Nielson and Hamann's asymptotic-decider papers, with the decision fixed instead of
// interpolated.)
#pragma once

#include <cstdint>

namespace rm::mesh {

// Corner c of a cell is at (c & 1, c >> 1 & 1, c >> 2 & 1). Edge e runs along axis e / 4 from
// corner kEdgeCorner[e][0] to kEdgeCorner[e][1] (the second has the axis' bit set).
//
// A loop whose corners include two on the same face of the cell that the loop does not join
// (at a face whose inside corners are diagonal) is marked: a fan across it would put a triangle
// side on that face that the neighbouring cell may make too, so it gets a vertex of its own in
// the middle instead (the mesh stays a manifold).
struct CubeTable {
  static constexpr int kMaxLoops = 4;
  uint8_t edgeCorner[12][2];
  uint8_t loops[256];                   // loops of the case
  uint8_t loopLength[256][kMaxLoops];   // corners of each
  uint8_t loopCentred[256][kMaxLoops];  // 1: triangles fan from a vertex in the middle
  uint8_t edges[256][12];               // the loops' corners, as edges, one loop after another
};

// Built on first use (thread-safe).
const CubeTable& cubeTable();

}  // namespace rm::mesh
