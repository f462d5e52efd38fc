#include "scene/text_outline.h"

#include <ft2build.h>
#include FT_FREETYPE_H
#include FT_OUTLINE_H

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace rm {

namespace {

// FreeType is loaded when a text shape is first read, not when the program starts (its libraries
// would cost every start millions of instructions; the instruction-count guard).
struct FreeType {
// clang-format off
#define RM_FT_FUNCTIONS(X) \
  X(FT_Init_FreeType)      \
  X(FT_Done_FreeType)      \
  X(FT_New_Face)           \
  X(FT_Done_Face)          \
  X(FT_Get_Char_Index)     \
  X(FT_Load_Glyph)         \
  X(FT_Outline_Decompose)
// clang-format on
#define RM_FT_POINTER(name) decltype(&::name) name = nullptr;
  RM_FT_FUNCTIONS(RM_FT_POINTER)
#undef RM_FT_POINTER
  FreeType() {
    void* h = ::dlopen("libfreetype.so.6", RTLD_NOW | RTLD_LOCAL);
    if (!h)
      throw TextOutlineError(std::string("text needs FreeType (Debian's libfreetype6): ") +
                             ::dlerror());
#define RM_FT_LOAD(name)                                         \
  name = reinterpret_cast<decltype(&::name)>(::dlsym(h, #name)); \
  if (!name) throw TextOutlineError("FreeType lacks " + std::string(#name));
    RM_FT_FUNCTIONS(RM_FT_LOAD)
#undef RM_FT_LOAD
  }
};

const FreeType& ft() {
  static const FreeType f;
  return f;
}

constexpr int kCurveSteps = 6;  // segments a curve is flattened into

struct Pen {
  std::vector<float>* edges;
  double scale, dx;
  double x = 0, y = 0;    // the pen, in font units
  double sx = 0, sy = 0;  // the contour's start
  bool open = false;

  void line(double x1, double y1) {
    edges->insert(edges->end(), {float((x + dx) * scale), float(y * scale),
                                 float((x1 + dx) * scale), float(y1 * scale)});
    x = x1, y = y1;
  }
  void close() {
    if (open && (x != sx || y != sy)) line(sx, sy);
    open = false;
  }
};

Pen& pen(void* user) { return *static_cast<Pen*>(user); }

int moveTo(const FT_Vector* to, void* user) {
  Pen& p = pen(user);
  p.close();
  p.x = p.sx = to->x, p.y = p.sy = to->y;
  p.open = true;
  return 0;
}
int lineTo(const FT_Vector* to, void* user) {
  pen(user).line(to->x, to->y);
  return 0;
}
int conicTo(const FT_Vector* c, const FT_Vector* to, void* user) {
  Pen& p = pen(user);
  const double x0 = p.x, y0 = p.y;
  for (int i = 1; i <= kCurveSteps; ++i) {
    const double t = double(i) / kCurveSteps, u = 1 - t;
    p.line(u * u * x0 + 2 * u * t * c->x + t * t * to->x,
           u * u * y0 + 2 * u * t * c->y + t * t * to->y);
  }
  return 0;
}
int cubicTo(const FT_Vector* c1, const FT_Vector* c2, const FT_Vector* to, void* user) {
  Pen& p = pen(user);
  const double x0 = p.x, y0 = p.y;
  for (int i = 1; i <= kCurveSteps; ++i) {
    const double t = double(i) / kCurveSteps, u = 1 - t;
    p.line(u * u * u * x0 + 3 * u * u * t * c1->x + 3 * u * t * t * c2->x + t * t * t * to->x,
           u * u * u * y0 + 3 * u * u * t * c1->y + 3 * u * t * t * c2->y + t * t * t * to->y);
  }
  return 0;
}

// The next code point of UTF-8 text (a malformed byte stands for itself).
unsigned long nextCodePoint(const std::string& s, size_t& i) {
  const unsigned char c = static_cast<unsigned char>(s[i++]);
  int more = c >= 0xF0 ? 3 : c >= 0xE0 ? 2 : c >= 0xC0 ? 1 : 0;
  unsigned long cp = more == 3 ? c & 0x07 : more == 2 ? c & 0x0F : more == 1 ? c & 0x1F : c;
  while (more-- > 0 && i < s.size() && (static_cast<unsigned char>(s[i]) & 0xC0) == 0x80)
    cp = cp << 6 | (static_cast<unsigned char>(s[i++]) & 0x3F);
  return cp;
}

}  // namespace

std::string defaultFontPath() { return "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"; }

std::vector<float> textEdges(const std::string& text, const std::string& fontPath, float size) {
  const FreeType& F = ft();
  FT_Library lib = nullptr;
  if (F.FT_Init_FreeType(&lib)) throw TextOutlineError("cannot start FreeType");
  struct Release {
    const FreeType& f;
    FT_Library lib;
    FT_Face face = nullptr;
    ~Release() {
      if (face) f.FT_Done_Face(face);
      f.FT_Done_FreeType(lib);
    }
  } release{F, lib};
  std::error_code ec;
  if (!std::filesystem::is_regular_file(fontPath, ec))
    throw TextOutlineError("cannot open the font file '" + fontPath + "'");
  if (F.FT_New_Face(lib, fontPath.c_str(), 0, &release.face))
    throw TextOutlineError("'" + fontPath + "' is not a font FreeType reads");
  FT_Face face = release.face;
  if (!(face->face_flags & FT_FACE_FLAG_SCALABLE))
    throw TextOutlineError("'" + fontPath + "' has no outlines (a bitmap font)");
  std::vector<float> edges;
  Pen p{&edges, double(size) / face->units_per_EM, 0.0};
  FT_Outline_Funcs funcs{};
  funcs.move_to = moveTo;
  funcs.line_to = lineTo;
  funcs.conic_to = conicTo;
  funcs.cubic_to = cubicTo;
  double advance = 0;
  for (size_t i = 0; i < text.size();) {
    const unsigned long cp = nextCodePoint(text, i);
    const FT_UInt glyph = F.FT_Get_Char_Index(face, cp);
    if (glyph == 0 && cp != ' ')
      throw TextOutlineError("the font '" + fontPath + "' has no character U+" + [&] {
        char b[16];
        std::snprintf(b, sizeof b, "%04lX", cp);
        return std::string(b);
      }());
    if (F.FT_Load_Glyph(face, glyph, FT_LOAD_NO_SCALE | FT_LOAD_NO_BITMAP))
      throw TextOutlineError("cannot read a glyph of '" + fontPath + "'");
    p.dx = advance;
    if (face->glyph->format == FT_GLYPH_FORMAT_OUTLINE) {
      F.FT_Outline_Decompose(&face->glyph->outline, &funcs, &p);
      p.close();
    }
    advance += face->glyph->advance.x;
  }
  // Centred along the baseline.
  const float shift = float(-0.5 * advance * p.scale);
  for (size_t k = 0; k < edges.size(); k += 2) edges[k] += shift;
  return edges;
}

}  // namespace rm
