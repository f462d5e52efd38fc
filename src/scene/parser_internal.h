// The scene parser's internals, shared by its files and by nothing else (scene.h is the parser's
// interface):
//   yaml_reader.cpp       Reader and MapReader: YAML values of the expected type and range, and
//                         errors that name the file, line and column (or the edit that put a value)
//   parser.cpp            parseScene/loadScene/defaultScene, the defaults, and SceneParser's
//                         sections: render, camera, environment, lights, materials
//   parser_nodes.cpp      nodes: shapes, combinations, transforms
//   parser_fractal.cpp    the `fractal` shape: formulas merged in, iteration-program steps
//   parser_animation.cpp  the animation section: tracks and camera moves
//   scene_edits.cpp       SceneEdits (--set) applied to the YAML tree before it is read
#pragma once

#include <array>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "anim/animation.h"
#include "scene/scene.h"
#include "sdf/shape_table.h"

namespace rm::parsing {

// Bounds on what a scene may expand to. YAML aliases share nodes, so a small file can describe a
// cycle (`a: &a {union: [*a]}`) or a tree of exponential size ("billion laughs"); the reader walks
// such a graph as a tree, so it counts what it visits and stops at these, with the position.
// Far above any scene the program can hold (512 instructions, 32-deep stacks).
constexpr int kMaxSceneNodes = 10000;  // scene nodes (shapes and combinations)
constexpr int kMaxSceneDepth = 100;    // scene nodes nested in one another
// The largest colour component and light intensity (see Reader::color).
constexpr float kMaxColor = 1e6f;

class Reader;

// One step of an iteration program as the parser reads it, before it is fused with its
// neighbours and encoded (parser_fractal.cpp).
struct ProgramStep {
  int op = 0;
  int repeat = 1, first = 1, last = 1000, every = 1, run = 1;
  std::vector<float> q;  // its parameters
};

// A YAML map whose keys are checked: every key must be asked for, or finish() reports it.
class MapReader {
 public:
  MapReader(Reader& r, const YAML::Node& node, std::string what);
  std::optional<YAML::Node> get(const std::string& key);
  bool has(const std::string& key) const { return entries_.count(key) != 0; }
  const YAML::Node& node() const { return node_; }
  const std::string& what() const { return what_; }
  void finish();

 private:
  Reader& r_;
  YAML::Node node_;
  std::string what_;
  std::map<std::string, std::pair<YAML::Node, YAML::Mark>> entries_;
  std::vector<std::string> asked_;
  std::set<std::string> used_;
};

// What the parser read a value as (scene/fields.h): recorded by a Reader asked to, keyed by the
// value's position in the text.
struct ValueHint {
  enum Kind { Float, Int, Vec3, Color, Choice } kind = Float;
  int line = -1, column = -1;  // 0-based, as YAML::Mark
  float lo = kNoMin, hi = kNoMax;
  std::vector<std::string> choices;
  bool edited = false;  // the value came from an edit (not the text)
};

// The keys the parser asked for in each map it read (given or not), keyed by the map's position.
using AskedKeys = std::map<std::pair<int, int>, std::vector<std::string>>;

// Reads the values of one scene file (and of the edits applied to it); every error is a
// SceneError at the position of what it is about.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  // For scene text made from another file (an imported .fract): the source line of each line
  // of the text (from 0), which errors name instead.
  void setSourceLines(const std::vector<int>* lines) { sourceLines_ = lines; }

  [[noreturn]] void fail(const YAML::Mark& m, const std::string& what) const {
    if (sourceLines_ != nullptr) {
      const int src = m.line >= 0 && m.line < static_cast<int>(sourceLines_->size())
                          ? (*sourceLines_)[static_cast<size_t>(m.line)]
                          : 0;
      throw SceneError(file_, src > 0 ? src : 1, 1, "as imported, " + what);
    }
    throw SceneError(file_, m.line >= 0 ? m.line + 1 : 1, m.column >= 0 ? m.column + 1 : 1, what);
  }
  [[noreturn]] void fail(const YAML::Node& n, const std::string& what) const;
  // Two keys that exclude each other: reported at `second`, or at `first` when an edit (--set)
  // gave it, so that the clash is blamed on the edit that made it.
  [[noreturn]] void failEither(const YAML::Node& first, const YAML::Node& second,
                               const std::string& what) const {
    fail(fromEdit(first) ? first : second, what);
  }
  bool fromEdit(const YAML::Node& n) const;
  // About a key: at its value when an edit put it there, else at the key.
  [[noreturn]] void failAtKey(const YAML::Mark& keyMark, const YAML::Node& value,
                              const std::string& what) const;

  // The nodes of an edit's value, so that errors about them name the edit.
  void noteEdited(const YAML::Node& value, const std::string& origin);

  // An empty value (`key:` and nothing) carries the mark of the next token, often on a later line;
  // errors about it point at its key instead.
  void noteValue(const YAML::Node& value, const YAML::Mark& keyMark) {
    if (value.IsNull()) nullValues_.emplace_back(value, keyMark);
  }

  // What a node is, for messages; long scalars are cut.
  static std::string show(const YAML::Node& n);

  // Scene values are plain YAML: no quotes, no tags (docs/scene-format.md, "Values").
  void plain(const YAML::Node& n, const std::string& what) const;

  // A map key: a plain name.
  std::string key(const YAML::Node& k, const std::string& what) const;

  float number(const YAML::Node& n, const std::string& what, float lo = kNoMin, float hi = kNoMax,
               bool exclusiveLo = false) const;
  int integer(const YAML::Node& n, const std::string& what, int lo, int hi) const;
  std::string word(const YAML::Node& n, const std::string& what,
                   const std::vector<std::string>& allowed) const;
  std::vector<float> vector(const YAML::Node& n, const std::string& what, int count,
                            float lo = kNoMin, float hi = kNoMax, bool exclusiveLo = false) const;

  Vec3f vec3(const YAML::Node& n, const std::string& what, float lo = kNoMin,
             float hi = kNoMax) const {
    const auto v = vector(n, what, 3, lo, hi);
    return Vec3f(v[0], v[1], v[2]);
  }

  // Any non-zero length; normalised in double, so a tiny vector keeps its direction.
  Vec3f direction(const YAML::Node& n, const std::string& what) const;

  // Colours and light intensities: at most kMaxColor, so that no product the shading forms
  // (colour x intensity x albedo x exposure, summed over the lights) can overflow a float.
  Vec3f color(const YAML::Node& n, const std::string& what) const {
    const size_t at = hints_ ? hints_->size() : 0;  // the list's own hint, before its numbers'
    const Vec3f c = vec3(n, what, 0.0f, kMaxColor);
    if (hints_ && at < hints_->size()) (*hints_)[at].kind = ValueHint::Color;
    return c;
  }

  // Records what each value is read as into `hints`, and the keys asked for in each map into
  // `asked` (null: records nothing).
  void recordHints(std::vector<ValueHint>* hints, AskedKeys* asked = nullptr) {
    hints_ = hints;
    asked_ = asked;
  }
  void noteAsked(const YAML::Node& map, const std::string& key) {
    if (asked_ && map.IsMap()) (*asked_)[{map.Mark().line, map.Mark().column}].push_back(key);
  }

  const std::string& file() const { return file_; }
  // The origins of edits whose values were read as integers.
  const std::set<std::string>& integerOrigins() const { return integerOrigins_; }

 private:
  void checkRange(const YAML::Node& n, const std::string& what, double v, float lo, float hi,
                  bool exclusiveLo) const;
  void hint(const YAML::Node& n, ValueHint::Kind kind, float lo, float hi,
            const std::vector<std::string>* choices = nullptr) const;

  std::string file_;
  const std::vector<int>* sourceLines_ = nullptr;
  std::vector<std::pair<YAML::Node, YAML::Mark>> nullValues_;
  // The nodes of edits' values, each with its edit's origin (an index into origins_: a value of
  // N nodes costs N entries, not N copies of its text).
  std::vector<std::pair<YAML::Node, size_t>> edited_;
  std::vector<std::string> origins_;
  mutable std::set<std::string> integerOrigins_;
  std::vector<ValueHint>* hints_ = nullptr;
  AskedKeys* asked_ = nullptr;
};

// A node's path for a message, its middle elided when deep nesting makes it long.
std::string shortPath(const std::string& what);

// A rotation written as {axis: [x, y, z], angle: degrees} (the caller has checked it is a map):
// the unit axis and the angle.
struct AxisAngle {
  Vec3f axis;
  float degrees;
};
AxisAngle axisAngle(Reader& r, const YAML::Node& n, const std::string& what);

// The scene from its YAML tree, section by section.
class SceneParser {
 public:
  explicit SceneParser(Reader& r) : r_(r) {}

  Scene parse(const YAML::Node& root);

 private:
  // The sections (parser.cpp).
  void render(const YAML::Node& n, RenderSettings& s);
  void adaptive(const YAML::Node& n, RenderSettings& s);
  void camera(const YAML::Node& n, CameraSpec& c);
  void environmentMap(const YAML::Node& n, Scene& s);
  void environment(const YAML::Node& n, Scene& s);
  void lights(const YAML::Node& n, std::vector<Light>& out);
  Material material(const YAML::Node& n, const std::string& what);
  void coloring(MapReader& m, Material& mt);
  void palette(const YAML::Node& n, const std::string& what, bool repeat, Material& mt);
  void materials(const YAML::Node& n, Scene& s);
  void addMaterial(Scene& s, const Material& m, const YAML::Node& at);
  int materialRef(const YAML::Node& n, const std::string& what, Scene& s);

  // Nodes (parser_nodes.cpp).
  SceneNode combinationOf(const YAML::Node& list, const std::string& what, Op op);
  SceneNode node(const YAML::Node& n, const std::string& what);
  void param(MapReader& m, const ParamSpec& spec, const std::string& path, std::vector<float>& out);
  std::array<float, 9> rotation(const YAML::Node& n, const std::string& what);
  std::array<float, 3> mirror(const YAML::Node& n, const std::string& what);
  std::array<float, 6> repeat(const YAML::Node& n, const std::string& what);

  // Iteration programs (parser_fractal.cpp).
  YAML::Node withFormula(const ShapeEntry& shape, const YAML::Node& n, const std::string& path);
  std::vector<float> iterationProgram(MapReader& m, const std::string& path);
  // A polygon's and a text's outline edges (after their count), as the shapes take them.
  static constexpr int kMaxOutlineEdges = 900;
  std::vector<float> polygonEdges(MapReader& m, const std::string& path);
  std::vector<float> textOutline(MapReader& m, const std::string& path, float size);
  ProgramStep programStep(const YAML::Node& n, const std::string& what);
  int stepHead(const YAML::Node& n, const std::string& what, ProgramStep& st, std::string& kind,
               YAML::Node& value);
  bool foldStep(int op, MapReader& p, const YAML::Node& value, const std::string& at, float* q);
  void transformStep(int& op, MapReader& p, const YAML::Node& value, const std::string& at,
                     float* q);
  float stepNumber(MapReader& p, const std::string& at, const char* key, float def,
                   float lo = kNoMin, float hi = kNoMax, bool excl = false);
  Vec3f stepVector(MapReader& p, const std::string& at, const char* key, Vec3f def);

  // The animation section (parser_animation.cpp).
  anim::Animation animation(const YAML::Node& n);
  anim::Track track(const YAML::Node& n, const std::string& what, double fps);
  void trackInterpolation(MapReader& m, const std::string& what, anim::Track& t);
  double keyTime(const YAML::Node& k, const std::string& at, const std::string& what, double fps);
  std::vector<double> keyValue(const YAML::Node& v, const std::string& what, const anim::Track& t);
  std::optional<anim::Vec3d> point(MapReader& m, const std::string& key, const std::string& what);
  anim::CameraMove cameraMove(const YAML::Node& n, const anim::Animation&);

  Reader& r_;
  std::map<std::string, int> named_;
  Scene* scene_ = nullptr;
  int nodes_ = 0, depth_ = 0;
};

// Applies the edits to the document, in order, and notes their values' nodes in `r` (so that
// errors about them name the edit) (scene_edits.cpp).
void applyEdits(YAML::Node& root, const std::vector<SceneEdit>& edits, Reader& r);

}  // namespace rm::parsing
