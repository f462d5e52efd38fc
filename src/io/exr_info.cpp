#include "io/exr_info.h"

#include <ImfAttribute.h>
#include <ImfChannelList.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfStringAttribute.h>

#include <map>
#include <sstream>
#include <vector>

#include "io/image_io.h"

namespace rm::io {
namespace {

const char* typeName(Imf::PixelType t) {
  switch (t) {
    case Imf::HALF:
      return "16-bit float";
    case Imf::FLOAT:
      return "32-bit float";
    case Imf::UINT:
      return "32-bit unsigned";
    default:
      return "unknown type";
  }
}

const char* compressionName(Imf::Compression c) {
  switch (c) {
    case Imf::NO_COMPRESSION:
      return "none";
    case Imf::RLE_COMPRESSION:
      return "RLE";
    case Imf::ZIPS_COMPRESSION:
      return "ZIPS";
    case Imf::ZIP_COMPRESSION:
      return "ZIP";
    case Imf::PIZ_COMPRESSION:
      return "PIZ";
    case Imf::PXR24_COMPRESSION:
      return "PXR24";
    case Imf::B44_COMPRESSION:
      return "B44";
    case Imf::B44A_COMPRESSION:
      return "B44A";
    case Imf::DWAA_COMPRESSION:
      return "DWAA";
    case Imf::DWAB_COMPRESSION:
      return "DWAB";
    default:
      return "other";
  }
}

}  // namespace

std::string describeExr(const std::string& path) {
  try {
    Imf::InputFile in(path.c_str());
    const Imf::Header& h = in.header();
    const Imath::Box2i dw = h.dataWindow();
    std::ostringstream out;
    out << path << ": OpenEXR, " << (dw.max.x - dw.min.x + 1) << " x " << (dw.max.y - dw.min.y + 1)
        << " pixels, " << compressionName(h.compression()) << " compression"
        << (in.isComplete() ? "" : ", INCOMPLETE (cut short)") << "\n";
    // Channels by layer: the part of the name before its last dot ("diffuse.R": layer diffuse;
    // "R": the main layer), as Nuke and Blender group them.
    std::map<std::string, std::vector<std::string>> layers;
    for (auto it = h.channels().begin(); it != h.channels().end(); ++it) {
      const std::string name = it.name();
      const size_t dot = name.rfind('.');
      const std::string layer = dot == std::string::npos ? "" : name.substr(0, dot);
      layers[layer].push_back(name + " (" + typeName(it.channel().type) + ")");
    }
    out << "channels:\n";
    for (const auto& [layer, names] : layers) {
      out << "  " << (layer.empty() ? "(main layer)" : layer) << ":";
      for (const std::string& n : names) out << " " << n;
      out << "\n";
    }
    out << "attributes:\n";
    for (auto it = h.begin(); it != h.end(); ++it) {
      const auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute());
      out << "  " << it.name() << ": "
          << (s ? s->value() : std::string("(") + it.attribute().typeName() + ")") << "\n";
    }
    return out.str();
  } catch (const std::exception& e) {
    throw FileError("cannot read '" + path + "' as an OpenEXR image: " + e.what());
  }
}

}  // namespace rm::io
