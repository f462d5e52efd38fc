// 3MF through lib3mf (Debian's lib3mf-dev, the 3MF Consortium's library): a mesh as the bytes of
// a .3mf file, and a .3mf file read back (for tests). One scene unit is one millimetre, 3MF's
// default unit.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mesh/mesher.h"

namespace rm::mesh {

// Throws std::runtime_error with lib3mf's message.
std::vector<uint8_t> threeMfBytes(const Mesh& mesh);
// Every mesh object's vertices and triangles, one after another.
Mesh readThreeMf(const std::string& path);

}  // namespace rm::mesh
