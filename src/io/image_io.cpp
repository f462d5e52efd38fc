#include "io/image_io.h"

#include <png.h>
#include <unistd.h>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>
#include <half.h>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "io/png_deflate.h"

namespace rm::io {
namespace {

// libpng reports errors through a callback that must not return; it longjmps back to writePngTo
// with its message.
struct PngError {
  char message[256] = "libpng failed";
  int savedErrno = 0;
};

void onPngError(png_structp png, png_const_charp msg) {
  auto* err = static_cast<PngError*>(png_get_error_ptr(png));
  err->savedErrno = errno;
  std::snprintf(err->message, sizeof err->message, "%s", msg);
  png_longjmp(png, 1);
}
void onPngWarning(png_structp, png_const_charp) {}

}  // namespace

void writePngTo(int fd, const PngSpec& spec, const RowSource& rows,
                const std::atomic<bool>* cancel) {
  if (spec.bitDepth != 8 && spec.bitDepth != 16) throw FileError("PNG bit depth must be 8 or 16");
  if (spec.channels != 3 && spec.channels != 4) throw FileError("PNG has 3 or 4 channels");
  // The image data first, on all cores (io/png_deflate.h); libpng writes the chunks around it.
  const size_t rowValues = static_cast<size_t>(spec.width) * spec.channels;
  const int bytes = spec.bitDepth / 8;
  const std::vector<unsigned char> idat = deflatePngRows(
      spec.height, rowValues * bytes, spec.channels * bytes,
      [&](int y, unsigned char* out) {
        thread_local std::vector<float> values;  // each compressing thread's row of floats
        values.resize(rowValues);
        rows(y, values.data());
        if (bytes == 1) {
          for (size_t i = 0; i < rowValues; ++i)
            out[i] = static_cast<unsigned char>(pngSample(values[i], 8));
        } else {
          for (size_t i = 0; i < rowValues; ++i) {
            const unsigned q = pngSample(values[i], 16);
            out[2 * i] = static_cast<unsigned char>(q >> 8);
            out[2 * i + 1] = static_cast<unsigned char>(q & 0xff);
          }
        }
      },
      cancel);
  if (idat.empty()) throw Interrupted();
  const int dupFd = ::dup(fd);
  FILE* fp = dupFd >= 0 ? ::fdopen(dupFd, "wb") : nullptr;
  if (!fp) {
    if (dupFd >= 0) ::close(dupFd);
    throw FileError(std::strerror(errno));
  }
  PngError err;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &err, onPngError, onPngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  std::vector<png_text> text(spec.text.size());  // before the setjmp, as every object here
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(fp);
    // A failed write (a full disk) shows as libpng's "Write Error": say why it failed.
    throw FileError(err.savedErrno ? std::string(std::strerror(err.savedErrno))
                                   : std::string(err.message));
  }
  png_init_io(png, fp);
  png_set_IHDR(png, info, spec.width, spec.height, spec.bitDepth,
               spec.channels == 4 ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // The encoded values already carry the display gamma; say it is sRGB-like.
  png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  for (size_t i = 0; i < text.size(); ++i) {
    text[i].compression = PNG_TEXT_COMPRESSION_NONE;
    text[i].key = const_cast<char*>(spec.text[i].first.c_str());
    text[i].text = const_cast<char*>(spec.text[i].second.c_str());
    text[i].text_length = spec.text[i].second.size();
  }
  if (!text.empty()) png_set_text(png, info, text.data(), static_cast<int>(text.size()));
  png_write_info(png, info);  // the signature, IHDR, sRGB, tEXt
  const size_t kChunk = size_t(1) << 22;
  for (size_t at = 0; at < idat.size(); at += kChunk)
    png_write_chunk(png, reinterpret_cast<png_const_bytep>("IDAT"), idat.data() + at,
                    std::min(kChunk, idat.size() - at));
  png_write_chunk(png, reinterpret_cast<png_const_bytep>("IEND"), nullptr, 0);
  png_destroy_write_struct(&png, &info);
  errno = 0;
  if (std::fclose(fp) != 0) throw FileError(std::strerror(errno ? errno : EIO));
}

void writePng(const std::string& path, const PngSpec& spec, const RowSource& rows,
              const std::atomic<bool>* cancel) {
  writeAtomically(
      path, [&](int fd) { writePngTo(fd, spec, rows, cancel); }, cancel);
}

void writePng(const std::string& path, int width, int height, const std::vector<float>& rgb,
              int bitDepth, const std::atomic<bool>* cancel) {
  if (rgb.size() != static_cast<size_t>(width) * height * 3)
    throw FileError("cannot write '" + path + "': the image has the wrong number of values");
  const PngSpec spec{width, height, 3, bitDepth};
  writePng(
      path, spec,
      [&](int y, float* out) {
        std::copy_n(rgb.data() + static_cast<size_t>(y) * width * 3, static_cast<size_t>(width) * 3,
                    out);
      },
      cancel);
}

namespace {

// An OpenEXR output stream on a file descriptor (the writer seeks back to fill in its offsets).
class FdStream : public Imf::OStream {
 public:
  explicit FdStream(int fd) : Imf::OStream("raymarch output"), fd_(fd) {}
  void write(const char c[], int n) override {
    size_t done = 0;
    while (done < static_cast<size_t>(n)) {
      const ssize_t w =
          ::pwrite(fd_, c + done, static_cast<size_t>(n) - done, static_cast<off_t>(pos_ + done));
      if (w < 0) {
        if (errno == EINTR) continue;
        throw FileError(std::strerror(errno));
      }
      done += static_cast<size_t>(w);
    }
    pos_ += static_cast<uint64_t>(n);
  }
  uint64_t tellp() override { return pos_; }
  void seekp(uint64_t pos) override { pos_ = pos; }

 private:
  int fd_;
  uint64_t pos_ = 0;
};

Imath::M44f matrix(const float* m) {
  return Imath::M44f(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8], m[9], m[10], m[11],
                     m[12], m[13], m[14], m[15]);
}

constexpr int kBandRows = 64;

}  // namespace

void writeExr(const std::string& path, const ExrSpec& spec, const BandSource& bands,
              const std::atomic<bool>* cancel) {
  writeAtomically(
      path,
      [&](int fd) {
        const size_t w = static_cast<size_t>(spec.width);
        std::vector<std::vector<float>> buffers(spec.channels.size(),
                                                std::vector<float>(w * kBandRows));
        std::vector<float*> out;
        for (auto& b : buffers) out.push_back(b.data());
        // The 16-bit channels: each band converted from its floats (OpenEXR writes a channel
        // only from a slice of its own type).
        std::vector<std::vector<Imath::half>> halves(spec.channels.size());
        for (size_t c = 0; c < spec.channels.size(); ++c)
          if (std::find(spec.halfChannels.begin(), spec.halfChannels.end(), spec.channels[c]) !=
              spec.halfChannels.end())
            halves[c].resize(w * kBandRows);
        try {
          Imf::Header header(spec.width, spec.height);
          for (size_t c = 0; c < spec.channels.size(); ++c)
            header.channels().insert(spec.channels[c],
                                     Imf::Channel(halves[c].empty() ? Imf::FLOAT : Imf::HALF));
          for (const auto& [key, value] : spec.strings)
            header.insert(key, Imf::StringAttribute(value));
          if (spec.hasCamera) {
            Imf::addWorldToCamera(header, matrix(spec.worldToCamera));
            Imf::addWorldToNDC(header, matrix(spec.worldToNDC));
          }
          FdStream stream(fd);
          Imf::OutputFile file(stream, header);
          for (int y0 = 0; y0 < spec.height; y0 += kBandRows) {
            checkCancel(cancel);
            const int rows = std::min(kBandRows, spec.height - y0);
            bands(y0, rows, out);
            // Slices addressed by absolute row: base - y0 rows is where row 0 would be (the OpenEXR
            // idiom for writing a band at a time).
            Imf::FrameBuffer fb;
            for (size_t c = 0; c < spec.channels.size(); ++c) {
              const bool half = !halves[c].empty();
              const size_t size = half ? sizeof(Imath::half) : sizeof(float);
              char* base = reinterpret_cast<char*>(out[c]);
              if (half) {
                for (size_t i = 0; i < w * static_cast<size_t>(rows); ++i)
                  halves[c][i] = Imath::half(out[c][i]);
                base = reinterpret_cast<char*>(halves[c].data());
              }
              fb.insert(spec.channels[c], Imf::Slice(half ? Imf::HALF : Imf::FLOAT,
                                                     base - static_cast<ptrdiff_t>(y0) *
                                                                static_cast<ptrdiff_t>(w * size),
                                                     size, size * w));
            }
            file.setFrameBuffer(fb);
            file.writePixels(rows);
          }
        } catch (const FileError&) {
          throw;
        } catch (const std::exception& e) {
          throw FileError(e.what());
        }
      },
      cancel);
}

void writeExr(const std::string& path, int width, int height,
              const std::vector<Channel>& channels) {
  ExrSpec spec;
  spec.width = width;
  spec.height = height;
  for (const Channel& c : channels) {
    if (c.data.size() != static_cast<size_t>(width) * height)
      throw FileError("cannot write '" + path + "': channel " + c.name +
                      " has the wrong number of values");
    spec.channels.push_back(c.name);
  }
  writeExr(path, spec, [&](int y0, int rows, const std::vector<float*>& out) {
    for (size_t c = 0; c < channels.size(); ++c)
      std::copy_n(channels[c].data.data() + static_cast<size_t>(y0) * width,
                  static_cast<size_t>(rows) * width, out[c]);
  });
}

Image readPng(const std::string& path) {
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path.c_str()))
    throw FileError("cannot read '" + path + "': " + img.message);
  img.format = PNG_FORMAT_RGB;
  std::vector<unsigned char> buf(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, buf.data(), 0, nullptr))
    throw FileError("cannot read '" + path + "': " + img.message);
  Image out;
  out.width = static_cast<int>(img.width);
  out.height = static_cast<int>(img.height);
  out.rgb.resize(buf.size());
  for (size_t i = 0; i < buf.size(); ++i) out.rgb[i] = buf[i] / 255.0f;
  return out;
}

namespace {

// Reads the whole PNG from fp (every chunk and its checksum), checking its size and the frame it
// names; false with the reason in err.message. `row` lives outside this function, so that the
// longjmp of a libpng error leaves no local of this one changed since the setjmp.
bool readPngChecked(FILE* fp, PngError& err, std::vector<unsigned char>& row, int width, int height,
                    int frame) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &err, onPngError, onPngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_init_io(png, fp);
  png_read_info(png, info);
  const int w = static_cast<int>(png_get_image_width(png, info));
  const int h = static_cast<int>(png_get_image_height(png, info));
  if (w != width || h != height) {
    std::snprintf(err.message, sizeof err.message, "%d x %d pixels, not %d x %d", w, h, width,
                  height);
    png_longjmp(png, 1);
  }
  png_textp text = nullptr;
  const int texts = png_get_text(png, info, &text, nullptr);
  for (int i = 0; i < texts; ++i) {
    if (std::strcmp(text[i].key, "raymarch.frame") != 0) continue;
    char* end = nullptr;
    const long named = std::strtol(text[i].text, &end, 10);
    if (end == text[i].text || *end != '\0' || named != frame) {
      std::snprintf(err.message, sizeof err.message, "it holds frame %.40s", text[i].text);
      png_longjmp(png, 1);
    }
  }
  row.resize(png_get_rowbytes(png, info));
  const int passes = png_set_interlace_handling(png);
  for (int p = 0; p < passes; ++p)
    for (int y = 0; y < h; ++y) png_read_row(png, row.data(), nullptr);
  png_read_end(png, nullptr);  // the chunks after the image, and their checksums
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

// The problem with a PNG that should be a width x height image of frame `frame`, or "".
std::string pngProblem(const std::string& path, int width, int height, int frame) {
  FILE* fp = std::fopen(path.c_str(), "rb");
  if (!fp) return std::strerror(errno);
  PngError err;
  std::vector<unsigned char> row;
  const bool ok = readPngChecked(fp, err, row, width, height, frame);
  std::fclose(fp);
  return ok ? "" : err.message;
}

std::string exrProblem(const std::string& path, int width, int height, int frame) {
  try {
    Imf::InputFile in(path.c_str());
    const Imath::Box2i dw = in.header().dataWindow();
    const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
    if (w != width || h != height)
      return std::to_string(w) + " x " + std::to_string(h) + " pixels, not " +
             std::to_string(width) + " x " + std::to_string(height);
    const auto* f = in.header().findTypedAttribute<Imf::StringAttribute>("raymarch.frame");
    if (f && f->value() != std::to_string(frame)) return "it holds frame " + f->value();
    if (!in.isComplete()) return "it is incomplete";
    return "";
  } catch (const std::exception& e) {
    return e.what();
  }
}

}  // namespace

std::string frameFileProblem(const std::string& path, int width, int height, int frame) {
  const std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : "";
  if (ext == ".png" || ext == ".PNG") return pngProblem(path, width, height, frame);
  if (ext == ".exr" || ext == ".EXR") return exrProblem(path, width, height, frame);
  return "";
}

}  // namespace rm::io
