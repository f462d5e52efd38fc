// Vertices on sharp edges and corners, for meshes of CSG parts: where the normals around a
// cell's loop turn by more than the feature angle, the loop fans around the point that best fits
// the tangent planes at its vertices instead of being cut straight across. This is the extended
// marching cubes of Kobbelt, Botsch, Schwanecke and Seidel, "Feature sensitive surface extraction
// from volume data", SIGGRAPH 2001 (without its edge flips); the fit is the quadric error function
// of dual contouring (Ju, Losasso, Schaefer and Warren, SIGGRAPH 2002), solved by a truncated
// pseudo-inverse about the loop's mean, so that directions the planes leave free stay there.
#pragma once

#include <cstdint>
#include <functional>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace rm::mesh {

// Whether some two of the n unit normals (3 floats each) are further apart than the angle whose
// cosine is given.
bool isFeature(const float* normals, int n, float cosAngle);

// The point x minimising sum_i (n_i . (x - p_i))^2 for the n positions and normals, nearest the
// positions' mean among the minimisers (eigenvalues below a tenth of the largest are dropped),
// clamped to the box lo..hi.
void featurePoint(const float* positions, const float* normals, int n, const double lo[3],
                  const double hi[3], double out[3]);

// Extended marching cubes' edge flips: two cells on either side of a sharp edge each fan around
// their feature point, and the two fans meet along a chord of the loop that cuts the edge off;
// flipping that chord to join the two feature points lays the edge itself into the mesh. Triangles
// are handed over layer by layer (the mesher's chunks), so a pair whose second half is in the next
// layer waits for it: those triangles are held back and given with the next layer's.
class FeatureFlips {
 public:
  // triangles: the layer's triangles (3 vertex numbers each); candidates: those that fan from a
  // feature point (their first corner) across a chord on a cell face (their second and third).
  // onNextPlane(v): whether vertex v lies on the plane this layer shares with the next (false
  // everywhere for the last layer). Flips pairs in place, takes out the triangles to hold back
  // and puts in those held back from the layer before.
  void layer(std::vector<uint32_t>& triangles, const std::vector<uint32_t>& candidates,
             const std::function<bool(uint32_t)>& onNextPlane);

 private:
  struct Open {
    uint32_t triangle;  // in this layer's list, or in held_
    bool held;
  };
  std::unordered_map<uint64_t, Open> open_;
  std::vector<uint32_t> held_;            // 3 per triangle
  std::unordered_set<uint64_t> flipped_;  // feature-point pairs already joined
};

}  // namespace rm::mesh
