// For tests/mpi_behaviour.sh: exits 0 when two OpenEXR files have the same channels with the same
// pixels, bit for bit (their headers, which name the backend, may differ), else 1 and says where.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>

#include <cstdio>
#include <cstring>
#include <exception>
#include <map>
#include <string>
#include <vector>

namespace {

std::map<std::string, std::vector<float>> readChannels(const char* path, int& w, int& h) {
  Imf::InputFile file(path);
  const Imath::Box2i dw = file.header().dataWindow();
  w = dw.max.x - dw.min.x + 1;
  h = dw.max.y - dw.min.y + 1;
  std::map<std::string, std::vector<float>> out;
  Imf::FrameBuffer fb;
  for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it) {
    std::vector<float>& v = out[it.name()];
    v.resize(static_cast<size_t>(w) * h);
    fb.insert(it.name(),
              Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(v.data() - dw.min.x - dw.min.y * w),
                         sizeof(float), sizeof(float) * w));
  }
  file.setFrameBuffer(fb);
  file.readPixels(dw.min.y, dw.max.y);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: exr_same_pixels A.exr B.exr\n");
    return 2;
  }
  try {
    int wa = 0, ha = 0, wb = 0, hb = 0;
    const auto a = readChannels(argv[1], wa, ha), b = readChannels(argv[2], wb, hb);
    if (wa != wb || ha != hb || a.size() != b.size()) {
      std::fprintf(stderr, "different sizes or channel counts\n");
      return 1;
    }
    for (const auto& [name, va] : a) {
      const auto it = b.find(name);
      if (it == b.end()) {
        std::fprintf(stderr, "channel %s only in %s\n", name.c_str(), argv[1]);
        return 1;
      }
      if (std::memcmp(va.data(), it->second.data(), va.size() * sizeof(float)) != 0) {
        std::fprintf(stderr, "channel %s differs\n", name.c_str());
        return 1;
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return 0;
}
