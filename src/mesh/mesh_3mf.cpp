#include "mesh/mesh_3mf.h"

#include <Model/COM/NMR_DLLInterfaces.h>

#include <stdexcept>

namespace rm::mesh {

namespace {

using namespace NMR;

// Releases a lib3mf object at the end of its scope.
struct Held {
  PLib3MFBase* p = nullptr;
  ~Held() {
    if (p) lib3mf_release(p);
  }
};

void check(LIB3MFRESULT r, const char* what) {
  if (r != LIB3MF_OK) throw std::runtime_error(std::string("3MF: ") + what + " failed");
}

}  // namespace

std::vector<uint8_t> threeMfBytes(const Mesh& mesh) {
  Held model, object, item, writer;
  check(lib3mf_createmodel(&model.p), "making a model");
  check(lib3mf_model_addmeshobject(model.p, &object.p), "adding a mesh");
  check(lib3mf_object_setnameutf8(object.p, "raymarch mesh"), "naming the mesh");
  std::vector<MODELMESHVERTEX> v(mesh.vertexCount());
  for (size_t i = 0; i < v.size(); ++i)
    for (int a = 0; a < 3; ++a) v[i].m_fPosition[a] = mesh.positions[3 * i + a];
  std::vector<MODELMESHTRIANGLE> t(mesh.triangleCount());
  for (size_t i = 0; i < t.size(); ++i)
    for (int k = 0; k < 3; ++k) t[i].m_nIndices[k] = mesh.triangles[3 * i + k];
  check(lib3mf_meshobject_setgeometry(object.p, v.data(), static_cast<DWORD>(v.size()), t.data(),
                                      static_cast<DWORD>(t.size())),
        "storing the mesh");
  check(lib3mf_model_addbuilditem(model.p, object.p, nullptr, &item.p), "placing the mesh");
  check(lib3mf_model_querywriter(model.p, "3mf", &writer.p), "making the writer");
  ULONG64 size = 0;
  check(lib3mf_writer_getstreamsize(writer.p, &size), "sizing the file");
  std::vector<uint8_t> bytes(size);
  check(lib3mf_writer_writetobuffer(writer.p, bytes.data(), size), "writing the file");
  return bytes;
}

Mesh readThreeMf(const std::string& path) {
  Held model, reader, iterator;
  check(lib3mf_createmodel(&model.p), "making a model");
  check(lib3mf_model_queryreader(model.p, "3mf", &reader.p), "making the reader");
  check(lib3mf_reader_readfromfileutf8(reader.p, path.c_str()), "reading the file");
  check(lib3mf_model_getmeshobjects(model.p, &iterator.p), "listing the meshes");
  Mesh out;
  BOOL more = false;
  while (lib3mf_resourceiterator_movenext(iterator.p, &more) == LIB3MF_OK && more) {
    Held object;
    check(lib3mf_resourceiterator_getcurrent(iterator.p, &object.p), "reading a mesh");
    DWORD nv = 0, nt = 0;
    check(lib3mf_meshobject_getvertexcount(object.p, &nv), "counting vertices");
    check(lib3mf_meshobject_gettrianglecount(object.p, &nt), "counting triangles");
    std::vector<MODELMESHVERTEX> v(nv);
    std::vector<MODELMESHTRIANGLE> t(nt);
    if (nv) check(lib3mf_meshobject_getvertices(object.p, v.data(), nv, nullptr), "vertices");
    if (nt)
      check(lib3mf_meshobject_gettriangleindices(object.p, t.data(), nt, nullptr), "triangles");
    const uint32_t base = static_cast<uint32_t>(out.vertexCount());
    for (const auto& x : v)
      out.positions.insert(out.positions.end(), x.m_fPosition, x.m_fPosition + 3);
    for (const auto& x : t)
      for (DWORD k : x.m_nIndices) out.triangles.push_back(base + k);
  }
  return out;
}

}  // namespace rm::mesh
