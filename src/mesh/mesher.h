// Meshes of a scene's surface: the distance field sampled on a grid and cut by marching cubes
// (cube_table.h), in bricks of cells that threads take in turn, one layer of bricks at a time, so
// that memory grows with the surface, never with the grid. A brick the distance estimate proves
// empty is never sampled (the rule is in mesher.cpp and docs/mesh.md). Vertices are welded (one
// per cut grid edge, shared by every triangle that uses it) and numbered in the order they are
// made; each layer's new vertices and triangles go to a MeshSink (a file writer, or memory).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <vector>

#include "render/compiled_scene.h"

namespace rm::mesh {

struct Bounds {
  double lo[3], hi[3];
};

struct MeshOptions {
  // The region meshed: the mesh is the scene's solid intersected with this box (where the solid
  // reaches the box, the box's faces close it).
  Bounds bounds{};
  double voxel = 0.0;   // the grid's spacing, in scene units (> 0)
  float level = 0.0f;   // the surface is where the distance is this (> 0: a thicker solid)
  bool prune = true;    // skip bricks the estimate proves empty (false: sample every point)
  bool normals = true;  // vertex normals from the field's gradient
  bool colors = false;  // vertex colours from the materials
  // > 0: where the surface turns by more than this many degrees within a cell (an edge or corner
  // of a CSG part), a vertex on the edge itself (sharp.h); 0: plain marching cubes.
  float sharpAngle = 0.0f;
  int threads = 0;  // 0: all
  // The most memory the mesher and its sink may hold (0: no limit); above it, MemoryLimit.
  uint64_t maxMemory = 0;
  const std::atomic<bool>* cancel = nullptr;  // checked between bricks; raised: Cancelled
  std::function<void(double fraction)> progress;
};

// One layer's new vertices (numbered from `firstVertex` on) and its triangles, whose corners may
// also be vertices of earlier layers.
struct MeshChunk {
  uint64_t firstVertex = 0;
  std::vector<float> positions;     // x, y, z per vertex
  std::vector<float> normals;       // x, y, z per vertex (empty without normals)
  std::vector<uint8_t> colors;      // r, g, b per vertex, sRGB (empty without colours)
  std::vector<uint32_t> triangles;  // three vertex numbers per triangle, counter-clockwise seen
                                    // from outside
};

class MeshSink {
 public:
  virtual ~MeshSink() = default;
  virtual void add(const MeshChunk& chunk) = 0;
  // What the sink holds in memory (a streaming writer: its buffers only).
  virtual uint64_t memoryBytes() const { return 0; }
};

// The whole mesh in memory (Python, 3MF, tests).
struct Mesh {
  std::vector<float> positions, normals;
  std::vector<uint8_t> colors;
  std::vector<uint32_t> triangles;
  size_t vertexCount() const { return positions.size() / 3; }
  size_t triangleCount() const { return triangles.size() / 3; }
};

class MemorySink : public MeshSink {
 public:
  void add(const MeshChunk& chunk) override;
  uint64_t memoryBytes() const override;
  Mesh mesh;
};

struct MeshStats {
  int cells[3] = {0, 0, 0};      // the grid: cells along each axis,
  double origin[3] = {0, 0, 0};  // its first point,
  double voxel = 0.0;            // its spacing
  uint64_t vertices = 0, triangles = 0;
  uint64_t samples = 0;  // distance evaluations on the grid (the normals' are not counted)
  uint64_t bricks = 0, emptyBricks = 0;  // bricks of the grid; of those, skipped as empty
  double seconds = 0.0;
};

class Cancelled : public std::exception {
 public:
  const char* what() const noexcept override { return "interrupted"; }
};

// The mesh would need more memory than MeshOptions::maxMemory; what() says how much it held.
class MemoryLimit : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Whether the program has a fractal (their estimates bound the distance only outside the set).
bool hasFractal(const Program& program);

// The memory the mesher holds besides the surface: each thread's brick workspace.
uint64_t workspaceBytes(int threads);

// The box a bounded scene's surface lies in (from the program's bounding sphere); false for an
// unbounded scene (a plane, an endless repetition), which needs bounds given.
bool sceneBounds(const CompiledScene& scene, Bounds& out);

// The grid's cells along each axis for the options' bounds and voxel (with a one-cell margin
// on every side, where the bounds' faces close the solid).
void gridCells(const MeshOptions& o, int cells[3]);

// Throws std::invalid_argument for bounds that are empty or not finite, a voxel that is not
// positive, or a grid above 2^20 cells on a side.
MeshStats meshScene(const CompiledScene& scene, const MeshOptions& options, MeshSink& sink);

}  // namespace rm::mesh
