#include "mesh/mesh_3mf.h"

#include <Model/COM/NMR_DLLInterfaces.h>
#include <dlfcn.h>

#include <stdexcept>

namespace rm::mesh {

namespace {

using namespace NMR;

// lib3mf is loaded when a 3MF file is first written or read, not when the program starts: its
// libraries (libzip and what it needs) would cost every run of raymarch millions of
// instructions at start-up (the instruction-count guard, docs/PERFORMANCE.md).
struct Lib3mf {
// clang-format off
#define RM_3MF_FUNCTIONS(X)                 \
  X(lib3mf_createmodel)                     \
  X(lib3mf_release)                         \
  X(lib3mf_model_addmeshobject)             \
  X(lib3mf_object_setnameutf8)              \
  X(lib3mf_meshobject_setgeometry)          \
  X(lib3mf_model_addbuilditem)              \
  X(lib3mf_model_querywriter)               \
  X(lib3mf_writer_getstreamsize)            \
  X(lib3mf_writer_writetobuffer)            \
  X(lib3mf_model_queryreader)               \
  X(lib3mf_reader_readfromfileutf8)         \
  X(lib3mf_model_getmeshobjects)            \
  X(lib3mf_resourceiterator_movenext)       \
  X(lib3mf_resourceiterator_getcurrent)     \
  X(lib3mf_meshobject_getvertexcount)       \
  X(lib3mf_meshobject_gettrianglecount)     \
  X(lib3mf_meshobject_getvertices)          \
  X(lib3mf_meshobject_gettriangleindices)
// clang-format on
#define RM_3MF_POINTER(name) decltype(&NMR::name) name = nullptr;
  RM_3MF_FUNCTIONS(RM_3MF_POINTER)
#undef RM_3MF_POINTER
  Lib3mf() {
    void* h = ::dlopen("lib3MF.so.1", RTLD_NOW | RTLD_LOCAL);
    if (!h)
      throw std::runtime_error(std::string("3MF needs lib3mf (Debian's lib3mf1): ") + ::dlerror());
#define RM_3MF_LOAD(name)                                           \
  name = reinterpret_cast<decltype(&NMR::name)>(::dlsym(h, #name)); \
  if (!name) throw std::runtime_error("3MF: lib3mf lacks " + std::string(#name));
    RM_3MF_FUNCTIONS(RM_3MF_LOAD)
#undef RM_3MF_LOAD
  }
};

const Lib3mf& lib() {
  static const Lib3mf l;
  return l;
}

// Releases a lib3mf object at the end of its scope.
struct Held {
  PLib3MFBase* p = nullptr;
  ~Held() {
    if (p) lib().lib3mf_release(p);
  }
};

void check(LIB3MFRESULT r, const char* what) {
  if (r != LIB3MF_OK) throw std::runtime_error(std::string("3MF: ") + what + " failed");
}

}  // namespace

std::vector<uint8_t> threeMfBytes(const Mesh& mesh) {
  const Lib3mf& L = lib();
  Held model, object, item, writer;
  check(L.lib3mf_createmodel(&model.p), "making a model");
  check(L.lib3mf_model_addmeshobject(model.p, &object.p), "adding a mesh");
  check(L.lib3mf_object_setnameutf8(object.p, "raymarch mesh"), "naming the mesh");
  std::vector<MODELMESHVERTEX> v(mesh.vertexCount());
  for (size_t i = 0; i < v.size(); ++i)
    for (int a = 0; a < 3; ++a) v[i].m_fPosition[a] = mesh.positions[3 * i + a];
  std::vector<MODELMESHTRIANGLE> t(mesh.triangleCount());
  for (size_t i = 0; i < t.size(); ++i)
    for (int k = 0; k < 3; ++k) t[i].m_nIndices[k] = mesh.triangles[3 * i + k];
  check(L.lib3mf_meshobject_setgeometry(object.p, v.data(), static_cast<DWORD>(v.size()), t.data(),
                                        static_cast<DWORD>(t.size())),
        "storing the mesh");
  check(L.lib3mf_model_addbuilditem(model.p, object.p, nullptr, &item.p), "placing the mesh");
  check(L.lib3mf_model_querywriter(model.p, "3mf", &writer.p), "making the writer");
  ULONG64 size = 0;
  check(L.lib3mf_writer_getstreamsize(writer.p, &size), "sizing the file");
  std::vector<uint8_t> bytes(size);
  check(L.lib3mf_writer_writetobuffer(writer.p, bytes.data(), size), "writing the file");
  return bytes;
}

Mesh readThreeMf(const std::string& path) {
  const Lib3mf& L = lib();
  Held model, reader, iterator;
  check(L.lib3mf_createmodel(&model.p), "making a model");
  check(L.lib3mf_model_queryreader(model.p, "3mf", &reader.p), "making the reader");
  check(L.lib3mf_reader_readfromfileutf8(reader.p, path.c_str()), "reading the file");
  check(L.lib3mf_model_getmeshobjects(model.p, &iterator.p), "listing the meshes");
  Mesh out;
  BOOL more = false;
  while (L.lib3mf_resourceiterator_movenext(iterator.p, &more) == LIB3MF_OK && more) {
    Held object;
    check(L.lib3mf_resourceiterator_getcurrent(iterator.p, &object.p), "reading a mesh");
    DWORD nv = 0, nt = 0;
    check(L.lib3mf_meshobject_getvertexcount(object.p, &nv), "counting vertices");
    check(L.lib3mf_meshobject_gettrianglecount(object.p, &nt), "counting triangles");
    std::vector<MODELMESHVERTEX> v(nv);
    std::vector<MODELMESHTRIANGLE> t(nt);
    if (nv) check(L.lib3mf_meshobject_getvertices(object.p, v.data(), nv, nullptr), "vertices");
    if (nt)
      check(L.lib3mf_meshobject_gettriangleindices(object.p, t.data(), nt, nullptr), "triangles");
    const uint32_t base = static_cast<uint32_t>(out.vertexCount());
    for (const auto& x : v)
      out.positions.insert(out.positions.end(), x.m_fPosition, x.m_fPosition + 3);
    for (const auto& x : t)
      for (DWORD k : x.m_nIndices) out.triangles.push_back(base + k);
  }
  return out;
}

}  // namespace rm::mesh
