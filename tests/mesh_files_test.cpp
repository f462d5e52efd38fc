// Tests of the mesh files: 3MF read back by lib3mf's own reader, the binary layouts of STL and
// PLY checked field by field against the mesh, glTF's header and chunks; an interrupted or empty
// export leaves the earlier file as it was and no temporary behind.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/atomic_file.h"
#include "mesh/mesh_3mf.h"
#include "mesh/mesh_files.h"
#include "scene/scene.h"

namespace rm::mesh {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() /
           ("raymarch-mesh-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  static inline int counter = 0;
};

std::string bytesOf(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Meshed {
  std::unique_ptr<CompiledScene> scene;
  MeshOptions options;
  Mesh mesh;
};

Meshed torus() {
  Meshed m;
  m.scene = compileScene(
      parseScene("object:\n  torus: {major_radius: 1, minor_radius: 0.3}\n", "<test>"));
  EXPECT_TRUE(sceneBounds(*m.scene, m.options.bounds));
  m.options.voxel = 0.05;
  MemorySink sink;
  meshScene(*m.scene, m.options, sink);
  m.mesh = std::move(sink.mesh);
  return m;
}

uint64_t write(const Meshed& m, const fs::path& path, bool normals = true, bool colors = false,
               const std::atomic<bool>* cancel = nullptr) {
  MeshOptions o = m.options;
  o.normals = normals, o.colors = colors;
  o.cancel = cancel;
  MeshFileWriter w(path.string(), *meshFormatOf(path.string()), normals, colors, cancel);
  meshScene(*m.scene, o, w);
  return w.finish();
}

TEST(MeshFiles, FormatsByExtension) {
  EXPECT_EQ(meshFormatOf("a.STL"), MeshFormat::Stl);
  EXPECT_EQ(meshFormatOf("dir.x/a.ply"), MeshFormat::Ply);
  EXPECT_EQ(meshFormatOf("a.obj"), MeshFormat::Obj);
  EXPECT_EQ(meshFormatOf("a.glb"), MeshFormat::Glb);
  EXPECT_EQ(meshFormatOf("a.3mf"), MeshFormat::ThreeMf);
  EXPECT_FALSE(meshFormatOf("a.png"));
  EXPECT_FALSE(meshFormatOf("stl"));
}

TEST(MeshFiles, ThreeMfReadsBackThroughLib3mf) {
  const Meshed m = torus();
  TempDir dir;
  const fs::path p = dir.path / "torus.3mf";
  const uint64_t bytes = write(m, p);
  EXPECT_EQ(bytes, fs::file_size(p));
  const Mesh back = readThreeMf(p.string());
  // 3MF keeps coordinates as decimal text, to lib3mf's six digits or so.
  ASSERT_EQ(back.positions.size(), m.mesh.positions.size());
  for (size_t i = 0; i < back.positions.size(); ++i)
    ASSERT_NEAR(back.positions[i], m.mesh.positions[i], 1e-5) << "coordinate " << i;
  EXPECT_EQ(back.triangles, m.mesh.triangles);
}

TEST(MeshFiles, BinaryStlHoldsEachTriangleWithItsNormal) {
  const Meshed m = torus();
  TempDir dir;
  const fs::path p = dir.path / "torus.stl";
  write(m, p);
  const std::string b = bytesOf(p);
  const size_t n = m.mesh.triangleCount();
  ASSERT_EQ(b.size(), 84 + 50 * n);
  uint32_t count;
  std::memcpy(&count, b.data() + 80, 4);
  EXPECT_EQ(count, n);
  for (size_t t = 0; t < n; t += 97) {
    float rec[12];
    std::memcpy(rec, b.data() + 84 + 50 * t, sizeof rec);
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 3; ++a)
        EXPECT_EQ(rec[3 + 3 * k + a], m.mesh.positions[3 * m.mesh.triangles[3 * t + k] + a]);
    // The facet normal points away from the torus' core circle.
    const float* c = rec + 3;
    const double r = std::sqrt(double(c[0]) * c[0] + double(c[1]) * c[1]);
    const double out[3] = {c[0] - c[0] / r, c[1] - c[1] / r, c[2]};
    EXPECT_GT(rec[0] * out[0] + rec[1] * out[1] + rec[2] * out[2], 0.0) << "triangle " << t;
  }
}

TEST(MeshFiles, BinaryPlyHasTheVerticesNormalsColoursAndFaces) {
  const Meshed m = torus();
  TempDir dir;
  const fs::path p = dir.path / "torus.ply";
  write(m, p, true, true);
  const std::string b = bytesOf(p);
  const size_t end = b.find("end_header\n");
  ASSERT_NE(end, std::string::npos);
  const std::string head = b.substr(0, end);
  EXPECT_NE(head.find("format binary_little_endian 1.0"), std::string::npos);
  EXPECT_NE(head.find("element vertex " + std::to_string(m.mesh.vertexCount()) + "\n"),
            std::string::npos);
  EXPECT_NE(head.find("element face " + std::to_string(m.mesh.triangleCount()) + "\n"),
            std::string::npos);
  const size_t body = end + 11, vertex = 12 + 12 + 3;
  ASSERT_EQ(b.size(), body + vertex * m.mesh.vertexCount() + 13 * m.mesh.triangleCount());
  float x[3];
  std::memcpy(x, b.data() + body + vertex * 5, 12);
  for (int a = 0; a < 3; ++a) EXPECT_EQ(x[a], m.mesh.positions[15 + a]);
  const size_t faces = body + vertex * m.mesh.vertexCount();
  EXPECT_EQ(static_cast<uint8_t>(b[faces]), 3);
  uint32_t f[3];
  std::memcpy(f, b.data() + faces + 1, 12);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(f[k], m.mesh.triangles[k]);
}

TEST(MeshFiles, GlbHasItsHeaderJsonAndBinaryChunks) {
  const Meshed m = torus();
  TempDir dir;
  const fs::path p = dir.path / "torus.glb";
  write(m, p);
  const std::string b = bytesOf(p);
  uint32_t h[5];
  std::memcpy(h, b.data(), sizeof h);
  EXPECT_EQ(h[0], 0x46546C67u);
  EXPECT_EQ(h[1], 2u);
  EXPECT_EQ(h[2], b.size());
  EXPECT_EQ(h[4], 0x4E4F534Au);
  EXPECT_EQ(h[3] % 4, 0u);
  const std::string json = b.substr(20, h[3]);
  EXPECT_NE(json.find("\"count\":" + std::to_string(m.mesh.vertexCount())), std::string::npos);
  EXPECT_NE(json.find("\"count\":" + std::to_string(3 * m.mesh.triangleCount())),
            std::string::npos);
  uint32_t bin[2];
  std::memcpy(bin, b.data() + 20 + h[3], 8);
  EXPECT_EQ(bin[1], 0x004E4942u);
  EXPECT_EQ(bin[0], 24 * m.mesh.vertexCount() + 12 * m.mesh.triangleCount());
}

TEST(MeshFiles, AnInterruptedOrEmptyExportKeepsTheEarlierFile) {
  const Meshed m = torus();
  TempDir dir;
  const fs::path p = dir.path / "torus.ply";
  { std::ofstream(p) << "mine"; }
  std::atomic<bool> cancel{true};
  EXPECT_THROW(write(m, p, true, false, &cancel), Cancelled);  // while meshing
  {                                                            // while writing
    MeshFileWriter w(p.string(), MeshFormat::Ply, true, false, &cancel);
    MeshOptions o = m.options;
    meshScene(*m.scene, o, w);
    EXPECT_THROW(w.finish(), io::Interrupted);
  }
  MeshFileWriter empty(p.string(), MeshFormat::Ply, true, false);
  EXPECT_THROW(empty.finish(), io::FileError);
  EXPECT_EQ(bytesOf(p), "mine");
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir.path)) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);
}

}  // namespace
}  // namespace rm::mesh
