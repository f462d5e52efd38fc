// Image output: PNG round trips, EXR channels, and the no-partial-file guarantee.
#include <gtest/gtest.h>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>
#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>
#include <zlib.h>
#include <cmath>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "engine/film.h"
#include "io/image_io.h"
#include "io/image_output.h"
#include "io/png_deflate.h"

namespace fs = std::filesystem;

namespace {

fs::path tempDir() {
  fs::path d = fs::temp_directory_path() / ("raymarch_io_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::vector<float> gradient(int w, int h) {
  std::vector<float> rgb(static_cast<size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float* p = &rgb[(static_cast<size_t>(y) * w + x) * 3];
      p[0] = x / float(w - 1);
      p[1] = y / float(h - 1);
      p[2] = 0.25f;
    }
  return rgb;
}

size_t filesIn(const fs::path& d) {
  size_t n = 0;
  for (auto it = fs::directory_iterator(d); it != fs::directory_iterator(); ++it) ++n;
  return n;
}

}  // namespace

TEST(ImageIo, Png8RoundTripWithinQuantisation) {
  const fs::path d = tempDir();
  const std::string path = (d / "a.png").string();
  const auto rgb = gradient(17, 9);
  rm::io::writePng(path, 17, 9, rgb, 8);
  const rm::io::Image img = rm::io::readPng(path);
  ASSERT_EQ(img.width, 17);
  ASSERT_EQ(img.height, 9);
  for (size_t i = 0; i < rgb.size(); ++i) EXPECT_NEAR(img.rgb[i], rgb[i], 0.5f / 255.0f + 1e-6f);
  fs::remove_all(d);
}

// The vectorisable rounding of pngSample against std::lround (half away from zero) on the
// product it rounds: at every boundary k + 0.5 and the floats next to it, and on a sweep of
// [0, 1] in steps of 1e-6, for both bit depths.
TEST(ImageIo, PngSampleRoundsAsLround) {
  for (int bits : {8, 16}) {
    const float scale = bits == 16 ? 65535.0f : 255.0f;
    auto reference = [&](float v) {
      return static_cast<unsigned>(std::lround(std::min(std::max(v, 0.0f), 1.0f) * scale));
    };
    std::vector<float> values;
    for (int k = 0; k <= static_cast<int>(scale); ++k) {
      float v = (static_cast<float>(k) + 0.5f) / scale;
      for (int n = 0; n < 4; ++n) v = std::nextafter(v, 0.0f);
      for (int n = 0; n < 9; ++n, v = std::nextafter(v, 2.0f)) values.push_back(v);
    }
    for (int i = 0; i <= 1000000; ++i) values.push_back(static_cast<float>(i) * 1e-6f);
    values.push_back(0.49999997f / scale);
    for (float v : values) ASSERT_EQ(rm::io::pngSample(v, bits), reference(v)) << v << " " << bits;
  }
}

// The band-parallel PNG deflate: one valid zlib stream whose content is every row with the Sub
// filter, across band boundaries (heights of one band, several, a partial last one), 8- and
// 16-bit pixels, the same bytes on 1 and 4 threads.
TEST(ImageIo, PngRowsDeflateToTheSubFilteredRows) {
  for (int height : {1, 17, 700, 1500}) {
    for (int bpp : {3, 8}) {
      const size_t rowBytes = static_cast<size_t>(bpp) * 1021;
      auto sample = [](int y, size_t i) {
        return static_cast<unsigned char>((y * 7 + i * i) % 251);
      };
      const rm::io::PngRowBytes rows = [&](int y, unsigned char* out) {
        for (size_t i = 0; i < rowBytes; ++i) out[i] = sample(y, i);
      };
      const auto one = rm::io::deflatePngRows(height, rowBytes, bpp, rows, nullptr, 1);
      const auto four = rm::io::deflatePngRows(height, rowBytes, bpp, rows, nullptr, 4);
      EXPECT_EQ(one, four);
      std::vector<unsigned char> back((rowBytes + 1) * height + 1);
      uLongf size = back.size();
      ASSERT_EQ(uncompress(back.data(), &size, four.data(), four.size()), Z_OK) << height;
      ASSERT_EQ(size, (rowBytes + 1) * height);
      for (int y = 0; y < height; ++y) {
        const unsigned char* r = &back[(rowBytes + 1) * y];
        ASSERT_EQ(r[0], 1);
        for (size_t i = 0; i < rowBytes; ++i) {
          const unsigned char left = i >= static_cast<size_t>(bpp) ? sample(y, i - bpp) : 0;
          ASSERT_EQ(static_cast<unsigned char>(r[1 + i] + left), sample(y, i)) << y << " " << i;
        }
      }
    }
  }
  std::atomic<bool> stop{true};
  EXPECT_TRUE(rm::io::deflatePngRows(
                  64, 30, 3, [](int, unsigned char* out) { std::memset(out, 0, 30); }, &stop)
                  .empty());
}

// pngSamples' 8-bit values (found among the steps of the transfer function, without a pow a
// value) are pngSample(display.encoded(colour), 8) exactly: for every transfer function and tone
// map, over 3 million colours spread evenly over the floats of [0, 1.25], with NaN, negatives and
// the values on either side of every step.
TEST(ImageIo, EightBitSamplesAreTheDirectForm) {
  const int w = 1024, h = 1024;
  rm::FilmRegion film(w, h);
  uint32_t bits = 0;
  const uint32_t last = 0x3fa00000u;  // 1.25f
  const uint32_t stride = last / (w * h * 3) + 1;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      rm::FilmPixel& p = film.at(x, y);
      p.weight = 1.0f;
      p.hits = (x % 3) ? 1.0f : 0.5f;
      for (int c = 0; c < 3; ++c, bits += stride) {
        float v;
        std::memcpy(&v, &bits, sizeof v);
        p.color[c] = v;
      }
    }
  film.at(0, 0).color[0] = NAN;
  film.at(1, 0).color[1] = -1.0;
  film.at(2, 0).color[2] = INFINITY;
  for (float gamma : {0.0f, 2.2f, 1.0f, 1.8f})
    for (rm::ToneMap tone : {rm::ToneMap::None, rm::ToneMap::Aces})
      for (bool alpha : {false, true}) {
        rm::io::ImageOptions o;
        o.display.gamma = gamma;
        o.display.toneMap = tone;
        o.display.exposure = tone == rm::ToneMap::Aces ? 1.7f : 1.0f;
        o.alpha = alpha;
        const std::vector<uint16_t> fast = rm::io::pngSamples(film, o, 2);
        const int channels = alpha ? 4 : 3;
        size_t differ = 0;
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x) {
            const rm::FilmPixel& p = film.at(x, y);
            const float a = p.hits / p.weight;
            const rm::Vec3f d =
                o.display.encoded(rm::meanColor(p) * (alpha && a > 0.0f ? 1.0f / a : 1.0f));
            const uint16_t* v = &fast[(static_cast<size_t>(y) * w + x) * channels];
            differ += v[0] != rm::io::pngSample(d.x, 8) || v[1] != rm::io::pngSample(d.y, 8) ||
                      v[2] != rm::io::pngSample(d.z, 8) ||
                      (alpha && v[3] != rm::io::pngSample(a, 8));
          }
        EXPECT_EQ(differ, 0u) << "gamma " << gamma << ", tone map " << static_cast<int>(tone)
                              << (alpha ? ", alpha" : "");
      }
}

TEST(ImageIo, Png16KeepsSixteenBits) {
  const fs::path d = tempDir();
  const std::string path = (d / "b.png").string();
  const auto rgb = gradient(5, 3);
  rm::io::writePng(path, 5, 3, rgb, 16);
  // Read the raw big-endian samples: byte 24 of the IHDR chunk is the bit depth.
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), {});
  ASSERT_GT(bytes.size(), 25u);
  EXPECT_EQ(bytes[24], 16);
  fs::remove_all(d);
}

TEST(ImageIo, NanAndOutOfRangeValuesAreClamped) {
  const fs::path d = tempDir();
  const std::string path = (d / "c.png").string();
  std::vector<float> rgb = {NAN, -1.0f, 2.0f};
  rm::io::writePng(path, 1, 1, rgb, 8);
  const auto img = rm::io::readPng(path);
  EXPECT_EQ(img.rgb[0], 0.0f);
  EXPECT_EQ(img.rgb[1], 0.0f);
  EXPECT_EQ(img.rgb[2], 1.0f);
  fs::remove_all(d);
}

TEST(ImageIo, ExrHasAllChannelsWithValues) {
  const fs::path d = tempDir();
  const std::string path = (d / "d.exr").string();
  const int w = 4, h = 3;
  std::vector<rm::io::Channel> ch;
  for (const char* n : {"R", "G", "B", "Z", "N.X", "steps"}) {
    rm::io::Channel c{n, std::vector<float>(w * h)};
    for (int i = 0; i < w * h; ++i) c.data[i] = float(i) + float(ch.size()) * 100.0f;
    ch.push_back(c);
  }
  rm::io::writeExr(path, w, h, ch);
  Imf::InputFile file(path.c_str());
  const Imf::ChannelList& list = file.header().channels();
  for (const auto& c : ch) EXPECT_NE(list.findChannel(c.name.c_str()), nullptr) << c.name;
  std::vector<float> steps(w * h);
  Imf::FrameBuffer fb;
  fb.insert("steps", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(steps.data()), sizeof(float),
                                sizeof(float) * w));
  file.setFrameBuffer(fb);
  file.readPixels(0, h - 1);
  for (int i = 0; i < w * h; ++i) EXPECT_EQ(steps[i], ch[5].data[i]);
  fs::remove_all(d);
}

TEST(ImageIo, MissingDirectoryIsAClearErrorAndWritesNothing) {
  const fs::path d = tempDir();
  const std::string path = (d / "no_such_dir" / "x.png").string();
  try {
    rm::io::writePng(path, 2, 2, gradient(2, 2), 8);
    FAIL() << "expected an ImageError";
  } catch (const rm::io::FileError& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_EQ(filesIn(d), 0u);
  fs::remove_all(d);
}

TEST(ImageIo, FailedWriteLeavesNoPartialFileAndKeepsTheOldOne) {
  const fs::path d = tempDir();
  const std::string path = (d / "keep.png").string();
  rm::io::writePng(path, 2, 2, gradient(2, 2), 8);
  const auto before = fs::file_size(path);
  auto failing = [](int fd) {
    rm::io::writeAll(fd, "partial", 7);
    throw rm::io::FileError("disk full (simulated)");
  };
  try {
    rm::io::writeAtomically(path, failing);
    FAIL() << "expected a FileError";
  } catch (const rm::io::FileError& e) {
    // The user's path and the reason, never the temporary's name.
    EXPECT_EQ(std::string(e.what()), "cannot write '" + path + "': disk full (simulated)");
  }
  EXPECT_EQ(fs::file_size(path), before);
  EXPECT_EQ(filesIn(d), 1u);  // no temporary left behind
  fs::remove_all(d);
}

// A film pixel holding one sample of the given colour.
rm::FilmPixel onePixel(rm::Vec3f color) {
  rm::FilmPixel p = rm::emptyFilmPixel();
  rm::SampleResult<float> s{};
  s.color = color;
  s.normal = rm::Vec3f(0.0f, 0.0f, 1.0f);
  s.depth = 2.0f;
  s.hit = true;
  rm::RayCounters c{};
  rm::addSample(p, 0, s, c);
  return p;
}

TEST(Film, DisplayAppliesExposureClampAndGamma) {
  rm::FilmRegion film(2, 1);
  film.at(0, 0) = onePixel(rm::Vec3f(0.25f, 0.5f, 4.0f));
  film.at(1, 0) = onePixel(rm::Vec3f(0.0f, 1.0f, 0.1f));
  const auto rgb = film.displayRgb(2.0f, 2.0f);
  EXPECT_NEAR(rgb[0], std::sqrt(0.5f), 1e-6f);
  EXPECT_NEAR(rgb[1], 1.0f, 1e-6f);
  EXPECT_NEAR(rgb[2], 1.0f, 1e-6f);
  EXPECT_NEAR(rgb[3], 0.0f, 1e-6f);
  EXPECT_NEAR(rgb[5], std::sqrt(0.2f), 1e-6f);
}

// The sRGB transfer function (IEC 61966-2-1): its published breakpoints and a mid value.
TEST(Display, SrgbEncodingIsTheStandardCurve) {
  rm::Display d;
  d.gamma = 0.0f;
  EXPECT_NEAR(d.encode(0.0f), 0.0f, 1e-7f);
  EXPECT_NEAR(d.encode(0.0031308f), 0.04045f, 1e-5f);  // the linear segment's end
  EXPECT_NEAR(d.encode(0.001f), 0.01292f, 1e-6f);
  EXPECT_NEAR(d.encode(0.5f), 0.735357f, 1e-5f);
  EXPECT_NEAR(d.encode(0.214041f), 0.5f, 1e-5f);
  EXPECT_NEAR(d.encode(1.0f), 1.0f, 1e-6f);
  // Not the pure 2.2 power it replaces (the dark end differs most).
  EXPECT_GT(std::fabs(d.encode(0.001f) - std::pow(0.001f, 1.0f / 2.2f)), 0.02f);
  d.gamma = 2.2f;
  EXPECT_NEAR(d.encode(0.001f), std::pow(0.001f, 1.0f / 2.2f), 1e-6f);
}

// ACES (Hill's fit) against the same curve in double, at the grey that it keeps, and its roll-off:
// monotonic, no clipping below about 10, where clamping clips at 1.
TEST(Display, AcesKeepsGreyAndRollsOffHighlights) {
  auto curve = [](double v) {
    return (v * (v + 0.0245786) - 0.000090537) / (v * (0.983729 * v + 0.4329510) + 0.238081);
  };
  EXPECT_NEAR(curve(0.18 * rm::Display::kAcesGrey), 0.18, 2e-5);
  rm::Display d;
  d.toneMap = rm::ToneMap::Aces;
  const rm::Vec3f grey = d.toneMapped(rm::Vec3f(0.18f));
  EXPECT_NEAR(grey.x, 0.18f, 2e-3f);
  EXPECT_NEAR(grey.y, 0.18f, 2e-3f);
  EXPECT_NEAR(grey.z, 0.18f, 2e-3f);
  float last = -1.0f;
  for (float v = 0.0f; v < 8.0f; v += 0.01f) {
    const float y = d.toneMapped(rm::Vec3f(v)).y;
    EXPECT_GE(y, last) << v;
    EXPECT_LT(y, 1.0f) << v;
    last = y;
  }
  EXPECT_GT(d.toneMapped(rm::Vec3f(4.0f)).y, 0.9f);
  EXPECT_NEAR(d.toneMapped(rm::Vec3f(1.0f)).y, curve(rm::Display::kAcesGrey), 3e-3);
  // Saturated highlights keep their hue ordering instead of clipping to white.
  const rm::Vec3f hot = d.toneMapped(rm::Vec3f(6.0f, 2.0f, 0.5f));
  EXPECT_GT(hot.x, hot.y);
  EXPECT_GT(hot.y, hot.z);
  rm::Display none;
  none.toneMap = rm::ToneMap::None;
  EXPECT_EQ(none.toneMapped(rm::Vec3f(6.0f, 2.0f, 0.5f)).y, 1.0f);
}

// White balance from a colour temperature: the Planckian locus approximation against CIE
// illuminant A (a Planckian radiator at 2856 K, x = 0.44757, y = 0.40745), the gains neutralise
// the light they are for, and 6504 K changes nothing.
TEST(Display, WhiteBalanceNeutralisesItsLight) {
  const double x = 0.44757, y = 0.40745, X = x / y, Z = (1 - x - y) / y;
  const double r = 3.2404542 * X - 1.5371385 - 0.4985314 * Z;
  const double g = -0.9692660 * X + 1.8760108 + 0.0415560 * Z;
  const double b = 0.0556434 * X - 0.2040259 + 1.0572252 * Z;
  const rm::Vec3f a = rm::planckianRgb(2856.0f);
  EXPECT_NEAR(a.x, r / g, 0.01 * r / g);
  EXPECT_NEAR(a.z, b / g, 0.02 * b / g);
  for (float k : {2000.0f, 3200.0f, 5000.0f, 9000.0f, 15000.0f}) {
    const rm::Vec3f light = rm::planckianRgb(k), gain = rm::whiteBalanceGains(k);
    const rm::Vec3f d65 = rm::planckianRgb(6504.0f);
    EXPECT_NEAR(light.x * gain.x, d65.x, 1e-5f) << k;
    EXPECT_NEAR(light.z * gain.z, d65.z, 1e-5f) << k;
  }
  const rm::Vec3f same = rm::whiteBalanceGains(6504.0f);
  EXPECT_NEAR(same.x, 1.0f, 1e-6f);
  EXPECT_NEAR(same.z, 1.0f, 1e-6f);
  const rm::Vec3f warm = rm::whiteBalanceGains(3200.0f);  // tungsten light: blue up, red down
  EXPECT_GT(warm.z, 1.5f);
  EXPECT_LT(warm.x, 0.8f);
}

// The EXR layout: every channel, in order, with the film's values.
TEST(ImageOutput, ExrChannelsCarryTheFilmsValues) {
  rm::FilmRegion film(3, 2, {1, 0, 3, 2});
  for (int y = 0; y < 2; ++y)
    for (int x = 1; x < 3; ++x) film.at(x, y) = onePixel(rm::Vec3f(float(x), float(y), 0.5f));
  rm::Display twice;
  twice.exposure = 2.0f;
  const auto ch = rm::io::exrChannels(film, twice);
  std::vector<std::string> names;
  for (const auto& c : ch) names.push_back(c.name);
  EXPECT_EQ(names, (std::vector<std::string>{"R", "G", "B", "A", "Z", "N.X", "N.Y", "N.Z", "steps",
                                             "iterations"}));
  ASSERT_EQ(ch[0].data.size(), 4u);
  EXPECT_EQ(ch[0].data[1], 4.0f);  // pixel (2, 0): R = 2 * exposure 2
  EXPECT_EQ(ch[1].data[2], 2.0f);  // pixel (1, 1): G = 1 * 2
  EXPECT_EQ(ch[3].data[0], 1.0f);  // alpha: the sample hit
  EXPECT_EQ(ch[4].data[0], 2.0f);  // depth
  EXPECT_EQ(ch[7].data[3], 1.0f);  // N.Z
}

// The sky's Z: a large finite depth by default (compositors' depth of field and blur break on
// +inf), +inf when asked for; --half: the colour channels 16-bit, the data channels 32-bit.
TEST(ImageOutput, TheSkysDepthIsFiniteAndHalfColourIsSixteenBit) {
  const fs::path d = tempDir();
  rm::FilmRegion film(2, 1);
  film.at(0, 0) = onePixel(rm::Vec3f(0.3f, 0.6f, 0.9f));
  rm::FilmPixel sky = rm::emptyFilmPixel();
  sky.weight = 1.0f;  // a sample that hit nothing
  film.at(1, 0) = sky;
  auto read = [](const std::string& path, const char* channel) {
    Imf::InputFile file(path.c_str());
    std::vector<float> v(2);
    Imf::FrameBuffer fb;
    fb.insert(channel, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(v.data()), sizeof(float),
                                  2 * sizeof(float)));
    file.setFrameBuffer(fb);
    file.readPixels(0, 0);
    return v;
  };
  const std::string plain = (d / "plain.exr").string(), inf = (d / "inf.exr").string(),
                    half = (d / "half.exr").string();
  rm::io::ImageOptions o;
  rm::io::writeImage(plain, film, o);
  EXPECT_EQ(read(plain, "Z")[0], 2.0f);  // onePixel's depth
  EXPECT_EQ(read(plain, "Z")[1], 1e10f);
  o.skyDepth = INFINITY;
  rm::io::writeImage(inf, film, o);
  EXPECT_TRUE(std::isinf(read(inf, "Z")[1]));
  o = {};
  o.halfColour = true;
  rm::io::writeImage(half, film, o);
  Imf::InputFile file(half.c_str());
  for (const char* c : {"R", "G", "B", "A"})
    EXPECT_EQ(file.header().channels().findChannel(c)->type, Imf::HALF) << c;
  for (const char* c : {"Z", "N.X", "steps"})
    EXPECT_EQ(file.header().channels().findChannel(c)->type, Imf::FLOAT) << c;
  EXPECT_NEAR(read(half, "G")[0], 0.6f, 0.6f / 1024);  // within half's precision
  EXPECT_EQ(read(half, "Z")[1], 1e10f);
  EXPECT_LT(fs::file_size(half), fs::file_size(plain));
  fs::remove_all(d);
}

TEST(ImageOutput, UnknownExtensionIsRefusedBeforeWriting) {
  const fs::path d = tempDir();
  const std::string path = (d / "x.bmp").string();
  try {
    rm::io::checkImagePath(path);
    FAIL() << "expected a FileError";
  } catch (const rm::io::FileError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown image type '.bmp'"), std::string::npos);
  }
  EXPECT_TRUE(rm::io::imageFormatOf("A.PNG").has_value());
  EXPECT_EQ(*rm::io::imageFormatOf("a.Exr"), rm::io::ImageFormat::Exr);
  EXPECT_EQ(filesIn(d), 0u);
  fs::remove_all(d);
}

TEST(AtomicFile, TextFileReplacesTheOldOneAndLeavesNoTemporary) {
  const fs::path d = tempDir();
  const std::string path = (d / "t.json").string();
  rm::io::writeTextFile(path, "first");
  rm::io::writeTextFile(path, "second");
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(text, "second");
  EXPECT_EQ(filesIn(d), 1u);
  EXPECT_THROW(rm::io::writeTextFile(d.string(), "x"), rm::io::FileError);  // a directory
  fs::remove_all(d);
}

// While a file is being written, nothing new is visible in its directory (an unnamed O_TMPFILE
// temporary, where the file system has them, as /tmp here); a cancelled write leaves nothing and
// keeps the old file.
TEST(AtomicFile, TheTemporaryIsUnnamedAndACancelLeavesNothing) {
  const fs::path d = tempDir();
  const std::string path = (d / "img.png").string();
  rm::io::writePng(path, 2, 2, gradient(2, 2), 8);
  const auto before = fs::file_size(path);
  size_t during = 0;
  rm::io::writeAtomically(path, [&](int fd) {
    rm::io::writeAll(fd, "new", 3);
    during = filesIn(d);
  });
  EXPECT_EQ(during, 1u) << "a named temporary was visible during the write";
  EXPECT_EQ(fs::file_size(path), 3u);

  rm::io::writePng(path, 2, 2, gradient(2, 2), 8);
  std::atomic<bool> cancel{true};
  const rm::io::PngSpec spec{64, 64, 3, 8};
  EXPECT_THROW(rm::io::writePng(
                   path, spec, [](int, float* out) { std::fill_n(out, 64 * 3, 0.5f); }, &cancel),
               rm::io::Interrupted);
  EXPECT_EQ(fs::file_size(path), before);
  EXPECT_EQ(filesIn(d), 1u);

  // A signal after the last row, while the data goes to disk, still discards the file, with both
  // kinds of temporary.
  for (const char* named : {"0", "1"}) {
    setenv("RAYMARCH_NO_TMPFILE", named, 1);
    cancel = false;
    EXPECT_THROW(rm::io::writeAtomically(
                     path,
                     [&](int fd) {
                       rm::io::writeAll(fd, "complete", 8);
                       cancel = true;
                     },
                     &cancel),
                 rm::io::Interrupted)
        << "RAYMARCH_NO_TMPFILE=" << named;
    EXPECT_EQ(fs::file_size(path), before);
    EXPECT_EQ(filesIn(d), 1u);
  }
  unsetenv("RAYMARCH_NO_TMPFILE");
  fs::remove_all(d);
}

// An output naming a named pipe (or a character device such as /dev/null, or a link to one) is
// written into, never replaced by a regular file; a pipe nobody reads fails at once, without a
// wait and without a file; a socket is refused. (Tested with pipes and a socket of our own: a
// regression must not replace the machine's /dev/null.)
TEST(AtomicFile, APipeOrDeviceIsWrittenIntoNeverReplaced) {
  const fs::path d = tempDir();
  const fs::path fifo = d / "stats.fifo", link = d / "link.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  fs::create_symlink(fifo, link);
  for (const fs::path& target : {fifo, link}) {
    // A reader first (the text fits in the pipe's buffer, so no thread is needed).
    const int rfd = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
    ASSERT_GE(rfd, 0);
    rm::io::writeTextFile(target.string(), "{\"render_seconds\": 1}");
    char buf[256];
    const ssize_t n = ::read(rfd, buf, sizeof buf);
    ::close(rfd);
    EXPECT_EQ(std::string(buf, n > 0 ? static_cast<size_t>(n) : 0), "{\"render_seconds\": 1}")
        << target;
    EXPECT_TRUE(fs::is_fifo(fifo)) << "the pipe was replaced through " << target;
  }
  EXPECT_EQ(filesIn(d), 2u);  // no temporary, no new file
  // Nobody reads the pipe now: an error naming it, at once.
  try {
    rm::io::writeTextFile(fifo.string(), "x");
    ADD_FAILURE() << "a pipe without a reader was written";
  } catch (const rm::io::FileError& e) {
    EXPECT_NE(std::string(e.what()).find("no process reads"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_fifo(fifo));
  // A socket is refused before anything is written.
  const fs::path sock = d / "s.sock";
  const int sfd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", sock.c_str());
  ASSERT_EQ(::bind(sfd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  EXPECT_THROW(rm::io::checkWritable(sock.string()), rm::io::FileError);
  EXPECT_THROW(rm::io::writeTextFile(sock.string(), "x"), rm::io::FileError);
  EXPECT_TRUE(fs::is_socket(sock));
  ::close(sfd);
  fs::remove_all(d);
}

// The EXR carries what a compositor wants to know: the program, the scene, the settings and the
// camera (OpenEXR's standard worldToCamera and worldToNDC matrices).
TEST(ImageOutput, ExrHeaderHasTheMetadata) {
  const fs::path d = tempDir();
  const std::string path = (d / "m.exr").string();
  rm::FilmRegion film(4, 2);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) film.at(x, y) = onePixel(rm::Vec3f(0.5f));
  rm::io::ImageOptions o;
  o.metadata = {{"software", "raymarch test"}, {"raymarch.scene", "scene.yaml"}};
  o.hasCamera = true;
  for (int i = 0; i < 16; ++i) o.worldToCamera[i] = o.worldToNDC[i] = i % 5 == 0 ? 1.0f : 0.0f;
  o.worldToCamera[12] = 3.0f;  // a translation
  rm::io::writeImage(path, film, o);
  Imf::InputFile file(path.c_str());
  const Imf::Header& h = file.header();
  const auto* software = h.findTypedAttribute<Imf::StringAttribute>("software");
  ASSERT_NE(software, nullptr);
  EXPECT_EQ(software->value(), "raymarch test");
  ASSERT_NE(h.findTypedAttribute<Imf::StringAttribute>("raymarch.scene"), nullptr);
  ASSERT_TRUE(Imf::hasWorldToCamera(h));
  EXPECT_EQ(Imf::worldToCamera(h)[3][0], 3.0f);
  ASSERT_TRUE(Imf::hasWorldToNDC(h));
  // Every documented channel.
  for (const std::string& c : rm::io::exrChannelNames())
    EXPECT_NE(h.channels().findChannel(c.c_str()), nullptr) << c;
  fs::remove_all(d);
}
