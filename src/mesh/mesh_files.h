// Mesh files: binary STL, binary PLY (with normals and colours), OBJ, glTF binary (.glb) by our
// own streaming writers, and 3MF through lib3mf. The streaming writers spool each layer's vertices
// and triangles to unnamed temporary files beside the target as the mesher makes them, so a mesh
// larger than memory can be written; the file itself is assembled at finish() and put in place
// atomically (io/atomic_file.h): an interrupted or failed export leaves nothing behind and any
// earlier file at the path as it was. 3MF is a zipped XML document that lib3mf builds in memory.
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include "mesh/mesher.h"

namespace rm::mesh {

enum class MeshFormat { Stl, Ply, Obj, Glb, ThreeMf };

// From the path's extension (.stl .ply .obj .glb .3mf, any case); nullopt for any other.
std::optional<MeshFormat> meshFormatOf(const std::string& path);
const char* meshFormatName(MeshFormat f);
// What a format keeps of a vertex besides its position.
bool formatHasNormals(MeshFormat f);
bool formatHasColors(MeshFormat f);

class MeshFileWriter : public MeshSink {
 public:
  // colors/normals: what the chunks carry (a format that cannot store them drops them).
  MeshFileWriter(std::string path, MeshFormat format, bool normals, bool colors,
                 const std::atomic<bool>* cancel = nullptr);
  ~MeshFileWriter() override;
  void add(const MeshChunk& chunk) override;
  uint64_t memoryBytes() const override;
  // Writes the file (throws io::FileError, io::Interrupted); returns its size in bytes.
  uint64_t finish();

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace rm::mesh
