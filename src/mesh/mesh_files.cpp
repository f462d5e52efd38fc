#include "mesh/mesh_files.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <vector>

#include "io/atomic_file.h"
#include "mesh/mesh_3mf.h"

namespace rm::mesh {

namespace {

struct SpooledTriangle {
  uint32_t v[3];
};

// One vertex as it is spooled.
struct SpooledVertex {
  float position[3];
  float normal[3];
  uint8_t color[4];
};

// An unnamed temporary file (in `dir` where it can be, else the system's temporary directory),
// written through a buffer and mapped for reading once complete.
class Spool {
 public:
  explicit Spool(const std::filesystem::path& dir) {
    fd_ = ::open(dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
    if (fd_ < 0) {
      std::string name = (std::filesystem::temp_directory_path() / "raymarch-mesh-XXXXXX").string();
      fd_ = ::mkstemp(name.data());
      if (fd_ < 0)
        throw io::FileError(std::string("cannot make a temporary file: ") + std::strerror(errno));
      ::unlink(name.c_str());
    }
  }
  ~Spool() {
    if (fd_ >= 0) ::close(fd_);
  }
  Spool(const Spool&) = delete;
  Spool& operator=(const Spool&) = delete;

  void append(const void* data, size_t n) {
    const char* p = static_cast<const char*>(data);
    buffer_.insert(buffer_.end(), p, p + n);
    size_ += n;
    if (buffer_.size() >= (4u << 20)) flush();
  }
  void flush() {
    if (buffer_.empty()) return;
    io::writeAll(fd_, buffer_.data(), buffer_.size());
    buffer_.clear();
  }
  // Calls fn(records, count) over the spool's records of type T, in order, a few MiB at a time
  // (read, not mapped: a spool of gigabytes never becomes the process's memory).
  template <class T, class Fn>
  void forEach(Fn fn) {
    flush();
    std::vector<T> block((4u << 20) / sizeof(T));
    uint64_t at = 0;
    while (at < size_) {
      const size_t want =
          static_cast<size_t>(std::min<uint64_t>(block.size() * sizeof(T), size_ - at));
      char* p = reinterpret_cast<char*>(block.data());
      for (size_t got = 0; got < want;) {
        const ssize_t n = ::pread(fd_, p + got, want - got, static_cast<off_t>(at + got));
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0)
          throw io::FileError(std::string("cannot read a temporary file back: ") +
                              (n < 0 ? std::strerror(errno) : "it is shorter than written"));
        got += static_cast<size_t>(n);
      }
      fn(block.data(), want / sizeof(T));
      at += want;
    }
  }
  uint64_t size() const { return size_; }

 private:
  int fd_ = -1;
  std::vector<char> buffer_;
  uint64_t size_ = 0;
};

// Buffered writes to the output file.
class Out {
 public:
  explicit Out(int fd) : fd_(fd) { buf_.reserve(kSize); }
  ~Out() = default;
  void put(const void* data, size_t n) {
    const char* p = static_cast<const char*>(data);
    buf_.insert(buf_.end(), p, p + n);
    if (buf_.size() >= kSize) flush();
  }
  void put(const std::string& s) { put(s.data(), s.size()); }
  template <class T>
  void value(const T& v) {
    put(&v, sizeof v);
  }
  void number(float v) {
    char tmp[32];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    put(tmp, static_cast<size_t>(r.ptr - tmp));
  }
  void number(uint64_t v) {
    char tmp[24];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    put(tmp, static_cast<size_t>(r.ptr - tmp));
  }
  void flush() {
    if (buf_.empty()) return;
    io::writeAll(fd_, buf_.data(), buf_.size());
    written_ += buf_.size();
    buf_.clear();
  }
  uint64_t written() const { return written_ + buf_.size(); }

 private:
  static constexpr size_t kSize = 4u << 20;
  int fd_;
  std::vector<char> buf_;
  uint64_t written_ = 0;
};

std::string lowerExtension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

}  // namespace

std::optional<MeshFormat> meshFormatOf(const std::string& path) {
  const std::string e = lowerExtension(path);
  if (e == ".stl") return MeshFormat::Stl;
  if (e == ".ply") return MeshFormat::Ply;
  if (e == ".obj") return MeshFormat::Obj;
  if (e == ".glb") return MeshFormat::Glb;
  if (e == ".3mf") return MeshFormat::ThreeMf;
  return std::nullopt;
}

const char* meshFormatName(MeshFormat f) {
  switch (f) {
    case MeshFormat::Stl:
      return "STL";
    case MeshFormat::Ply:
      return "PLY";
    case MeshFormat::Obj:
      return "OBJ";
    case MeshFormat::Glb:
      return "glTF";
    default:
      return "3MF";
  }
}

bool formatHasNormals(MeshFormat f) {
  return f == MeshFormat::Ply || f == MeshFormat::Obj || f == MeshFormat::Glb;
}
bool formatHasColors(MeshFormat f) {
  return f == MeshFormat::Ply || f == MeshFormat::Obj || f == MeshFormat::Glb;
}

struct MeshFileWriter::State {
  std::string path;
  MeshFormat format;
  bool normals, colors;
  const std::atomic<bool>* cancel;
  std::unique_ptr<Spool> vertices, triangles;
  Mesh memory;  // 3MF
  uint64_t vertexCount = 0, triangleCount = 0;
  float lo[3] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
                 std::numeric_limits<float>::max()};
  float hi[3] = {-std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(),
                 -std::numeric_limits<float>::max()};

  // STL: the last two layers' positions, all a layer's triangles can refer to (a vertex on the
  // plane two layers share is made by the first of them).
  std::vector<float> previous, current;
  uint64_t previousFirst = 0, currentFirst = 0;

  void addStl(const MeshChunk& c);
  void writeStl(Out& out);
  void writePly(Out& out);
  void writeObj(Out& out);
  void writeGlb(Out& out);
};

MeshFileWriter::MeshFileWriter(std::string path, MeshFormat format, bool normals, bool colors,
                               const std::atomic<bool>* cancel)
    : s_(std::make_unique<State>()) {
  s_->path = std::move(path);
  s_->format = format;
  s_->normals = normals && formatHasNormals(format);
  s_->colors = colors && formatHasColors(format);
  s_->cancel = cancel;
  io::checkWritable(s_->path);
  if (format != MeshFormat::ThreeMf) {
    const std::filesystem::path target(io::resolveOutput(s_->path));
    const std::filesystem::path dir =
        target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
    s_->vertices = std::make_unique<Spool>(dir);
    s_->triangles = std::make_unique<Spool>(dir);
  }
}

MeshFileWriter::~MeshFileWriter() = default;

uint64_t MeshFileWriter::memoryBytes() const {
  // The spools' buffers (4 MiB each, at most) and a 3MF's whole mesh (twice, as lib3mf copies it).
  return (8u << 20) +
         2 * (s_->memory.positions.capacity() * 4 + s_->memory.triangles.capacity() * 4);
}

void MeshFileWriter::add(const MeshChunk& c) {
  State& s = *s_;
  const size_t n = c.positions.size() / 3;
  for (size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      s.lo[a] = std::min(s.lo[a], c.positions[3 * i + a]);
      s.hi[a] = std::max(s.hi[a], c.positions[3 * i + a]);
    }
  s.vertexCount += n;
  s.triangleCount += c.triangles.size() / 3;
  if (s.format == MeshFormat::ThreeMf) {
    s.memory.positions.insert(s.memory.positions.end(), c.positions.begin(), c.positions.end());
    s.memory.triangles.insert(s.memory.triangles.end(), c.triangles.begin(), c.triangles.end());
    return;
  }
  if (s.format == MeshFormat::Stl) return s.addStl(c);
  for (size_t i = 0; i < n; ++i) {
    SpooledVertex v{};
    std::copy(&c.positions[3 * i], &c.positions[3 * i] + 3, v.position);
    if (!c.normals.empty()) std::copy(&c.normals[3 * i], &c.normals[3 * i] + 3, v.normal);
    if (!c.colors.empty()) std::copy(&c.colors[3 * i], &c.colors[3 * i] + 3, v.color);
    v.color[3] = 255;
    s.vertices->append(&v, sizeof v);
  }
  s.triangles->append(c.triangles.data(), c.triangles.size() * sizeof(uint32_t));
}

uint64_t MeshFileWriter::finish() {
  State& s = *s_;
  if (s.format == MeshFormat::Stl && s.triangleCount > std::numeric_limits<uint32_t>::max())
    throw io::FileError("cannot write '" + s.path + "': STL holds at most 4294967295 triangles");
  if (s.triangleCount == 0)
    throw io::FileError("cannot write '" + s.path +
                        "': the mesh is empty (no surface inside the bounds)");
  uint64_t bytes = 0;
  io::writeAtomically(
      s.path,
      [&](int fd) {
        if (s.format == MeshFormat::ThreeMf) {
          const std::vector<uint8_t> data = threeMfBytes(s.memory);
          io::writeAll(fd, data.data(), data.size());
          bytes = data.size();
          return;
        }
        Out out(fd);
        switch (s.format) {
          case MeshFormat::Stl:
            s.writeStl(out);
            break;
          case MeshFormat::Ply:
            s.writePly(out);
            break;
          case MeshFormat::Obj:
            s.writeObj(out);
            break;
          default:
            s.writeGlb(out);
            break;
        }
        out.flush();
        bytes = out.written();
      },
      s.cancel);
  return bytes;
}

namespace {

void faceNormal(const float* a, const float* b, const float* c, float n[3]) {
  const double u[3] = {double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2]};
  const double v[3] = {double(c[0]) - a[0], double(c[1]) - a[1], double(c[2]) - a[2]};
  const double x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2],
               z = u[0] * v[1] - u[1] * v[0];
  const double len = std::sqrt(x * x + y * y + z * z);
  const double k = len > 0 ? 1.0 / len : 0.0;
  n[0] = float(x * k), n[1] = float(y * k), n[2] = float(z * k);
}

}  // namespace

// Each triangle as STL's 50 bytes (facet normal, corners, no attribute), spooled as it comes.
void MeshFileWriter::State::addStl(const MeshChunk& c) {
  previous.swap(current);
  previousFirst = currentFirst;
  current = c.positions;
  currentFirst = c.firstVertex;
  auto at = [&](uint32_t v) -> const float* {
    if (v >= currentFirst) return &current[3 * (v - currentFirst)];
    if (v < previousFirst) throw std::logic_error("a triangle refers to a vertex two layers back");
    return &previous[3 * (v - previousFirst)];
  };
  char rec[50] = {};
  for (size_t i = 0; i < c.triangles.size(); i += 3) {
    const float *a = at(c.triangles[i]), *b = at(c.triangles[i + 1]), *d = at(c.triangles[i + 2]);
    float f[12];
    faceNormal(a, b, d, f);
    std::copy(a, a + 3, f + 3);
    std::copy(b, b + 3, f + 6);
    std::copy(d, d + 3, f + 9);
    std::memcpy(rec, f, sizeof f);
    triangles->append(rec, sizeof rec);
  }
}

void MeshFileWriter::State::writeStl(Out& out) {
  char header[80] = {};
  std::snprintf(header, sizeof header, "raymarch mesh, binary STL");
  out.put(header, sizeof header);
  out.value(static_cast<uint32_t>(triangleCount));
  struct Record {
    char bytes[50];
  };
  triangles->forEach<Record>([&](const Record* r, size_t n) {
    io::checkCancel(cancel);
    out.put(r, n * sizeof(Record));
  });
}

void MeshFileWriter::State::writePly(Out& out) {
  std::string h =
      "ply\nformat binary_little_endian 1.0\ncomment made by raymarch\nelement vertex " +
      std::to_string(vertexCount) + "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals) h += "property float nx\nproperty float ny\nproperty float nz\n";
  if (colors) h += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  h += "element face " + std::to_string(triangleCount) +
       "\nproperty list uchar int vertex_indices\nend_header\n";
  out.put(h);
  vertices->forEach<SpooledVertex>([&](const SpooledVertex* v, size_t n) {
    io::checkCancel(cancel);
    for (size_t i = 0; i < n; ++i) {
      out.put(v[i].position, 12);
      if (normals) out.put(v[i].normal, 12);
      if (colors) out.put(v[i].color, 3);
    }
  });
  triangles->forEach<SpooledTriangle>([&](const SpooledTriangle* t, size_t n) {
    io::checkCancel(cancel);
    for (size_t i = 0; i < n; ++i) {
      out.value(uint8_t(3));
      out.put(t[i].v, 12);
    }
  });
}

void MeshFileWriter::State::writeObj(Out& out) {
  out.put("# made by raymarch\n");
  vertices->forEach<SpooledVertex>([&](const SpooledVertex* v, size_t n) {
    io::checkCancel(cancel);
    for (size_t i = 0; i < n; ++i) {
      out.put("v", 1);
      for (float x : v[i].position) out.put(" ", 1), out.number(x);
      if (colors)  // the common extension: r g b, 0..1, after the position
        for (int a = 0; a < 3; ++a) out.put(" ", 1), out.number(v[i].color[a] / 255.0f);
      out.put("\n", 1);
    }
  });
  if (normals)
    vertices->forEach<SpooledVertex>([&](const SpooledVertex* v, size_t n) {
      io::checkCancel(cancel);
      for (size_t i = 0; i < n; ++i) {
        out.put("vn", 2);
        for (float x : v[i].normal) out.put(" ", 1), out.number(x);
        out.put("\n", 1);
      }
    });
  triangles->forEach<SpooledTriangle>([&](const SpooledTriangle* t, size_t n) {
    io::checkCancel(cancel);
    for (size_t i = 0; i < n; ++i) {
      out.put("f", 1);
      for (int k = 0; k < 3; ++k) {
        const uint64_t v = uint64_t(t[i].v[k]) + 1;
        out.put(" ", 1);
        out.number(v);
        if (normals) out.put("//", 2), out.number(v);
      }
      out.put("\n", 1);
    }
  });
}

// glTF 2.0, binary: a JSON chunk describing one mesh and a binary chunk with its positions,
// normals, colours and indices, each tightly packed. glTF's up is +y, the scene's +z: the node
// turns the mesh a quarter turn about x.
void MeshFileWriter::State::writeGlb(Out& out) {
  const uint64_t n = vertexCount, m = triangleCount;
  const uint64_t posBytes = 12 * n, nrmBytes = normals ? 12 * n : 0, colBytes = colors ? 4 * n : 0,
                 idxBytes = 12 * m;
  const uint64_t binBytes = posBytes + nrmBytes + colBytes + idxBytes;
  auto num = [](double x) {
    char tmp[32];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, static_cast<float>(x));
    return std::string(tmp, r.ptr);
  };
  std::string views, accessors, attributes;
  uint64_t offset = 0;
  int index = 0;
  auto view = [&](uint64_t bytes, int target) {
    if (!views.empty()) views += ",";
    views += "{\"buffer\":0,\"byteOffset\":" + std::to_string(offset) +
             ",\"byteLength\":" + std::to_string(bytes) + ",\"target\":" + std::to_string(target) +
             "}";
    offset += bytes;
    return index++;
  };
  auto accessor = [&](int v, int component, uint64_t count, const char* type,
                      const std::string& extra) {
    if (!accessors.empty()) accessors += ",";
    accessors += "{\"bufferView\":" + std::to_string(v) +
                 ",\"componentType\":" + std::to_string(component) +
                 ",\"count\":" + std::to_string(count) + ",\"type\":\"" + type + "\"" + extra + "}";
  };
  accessor(view(posBytes, 34962), 5126, n, "VEC3",
           ",\"min\":[" + num(lo[0]) + "," + num(lo[1]) + "," + num(lo[2]) + "],\"max\":[" +
               num(hi[0]) + "," + num(hi[1]) + "," + num(hi[2]) + "]");
  attributes = "\"POSITION\":0";
  int next = 1;
  if (normals) {
    accessor(view(nrmBytes, 34962), 5126, n, "VEC3", "");
    attributes += ",\"NORMAL\":" + std::to_string(next++);
  }
  if (colors) {
    accessor(view(colBytes, 34962), 5121, n, "VEC4", ",\"normalized\":true");
    attributes += ",\"COLOR_0\":" + std::to_string(next++);
  }
  accessor(view(idxBytes, 34963), 5125, 3 * m, "SCALAR", "");
  std::string json =
      "{\"asset\":{\"version\":\"2.0\",\"generator\":\"raymarch\"},\"scene\":0,"
      "\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0,\"rotation\":[-0.70710678,0,0,"
      "0.70710678]}],\"meshes\":[{\"primitives\":[{\"attributes\":{" +
      attributes + "},\"indices\":" + std::to_string(next) +
      ",\"mode\":4}]}],\"buffers\":[{\"byteLength\":" + std::to_string(binBytes) +
      "}],\"bufferViews\":[" + views + "],\"accessors\":[" + accessors + "]}";
  while (json.size() % 4) json += ' ';
  const uint64_t total = 12 + 8 + json.size() + 8 + binBytes;
  if (total > std::numeric_limits<uint32_t>::max())
    throw io::FileError("a glTF binary file holds at most 4 GiB; give a larger voxel");
  out.value(uint32_t(0x46546C67));  // "glTF"
  out.value(uint32_t(2));
  out.value(static_cast<uint32_t>(total));
  out.value(static_cast<uint32_t>(json.size()));
  out.value(uint32_t(0x4E4F534A));  // "JSON"
  out.put(json);
  out.value(static_cast<uint32_t>(binBytes));
  out.value(uint32_t(0x004E4942));  // "BIN"
  auto pass = [&](auto field) {
    vertices->forEach<SpooledVertex>([&](const SpooledVertex* v, size_t count) {
      io::checkCancel(cancel);
      for (size_t i = 0; i < count; ++i) field(v[i]);
    });
  };
  pass([&](const SpooledVertex& v) { out.put(v.position, 12); });
  if (normals) pass([&](const SpooledVertex& v) { out.put(v.normal, 12); });
  if (colors) pass([&](const SpooledVertex& v) { out.put(v.color, 4); });
  triangles->forEach<uint32_t>([&](const uint32_t* t, size_t count) {
    io::checkCancel(cancel);
    out.put(t, count * 4);
  });
}

}  // namespace rm::mesh
