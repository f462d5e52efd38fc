// The `fractal` shape's iteration programs: a named formula merged under the scene's keys, and
// the steps encoded (and fused with the constant added after them) as
// src/sdf/fractals/iteration_program.h reads them.
#include <algorithm>
#include <cmath>

#include "core/suggest.h"
#include "scene/fractal_library.h"
#include "scene/parser_internal.h"
#include "sdf/fractals/iteration_program.h"

namespace rm::parsing {

// A `fractal` with `formula: NAME`: the named formula's keys (src/scene/fractal_library.cpp),
// with those given beside `formula` in their place (`bound` and `box_bound` replace each
// other). Errors about the formula's own keys name it.
YAML::Node SceneParser::withFormula(const ShapeEntry& shape, const YAML::Node& n,
                                    const std::string& path) {
  if (!n.IsMap()) return n;
  MapReader check(r_, n, path);  // rejects a key given twice
  auto name = check.get("formula");
  if (!name) return n;
  r_.plain(*name, path + ".formula");
  const std::string id = name->IsScalar() ? name->Scalar() : std::string();
  const FractalFormula* f = findFractalFormula(id);
  if (f == nullptr) {
    std::string list;
    for (const auto& e : fractalFormulas())
      list += (list.empty() ? "" : ", ") + std::string(e.name);
    r_.fail(*name, path + ".formula: expected a formula name, one of: " + list + "; got " +
                       Reader::show(*name));
  }
  YAML::Node merged = YAML::Load(f->yaml);
  r_.noteEdited(merged, "the built-in formula '" + id + "'");
  std::vector<std::string> known = {"formula", "estimate", "steps", "gradient",
                                    "estimate_constants"};
  for (int i = 0; i < shape.paramCount; ++i) known.emplace_back(shape.params[i].name);
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string key = r_.key(it->first, path);
    if (key == "formula") continue;
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      r_.fail(it->first, "unknown key '" + key + "' in " + path + didYouMean(key, known) +
                             "; expected one of: " + list);
    }
    if (key == "bound" || key == "box_bound") {
      merged.remove("bound");
      merged.remove("box_bound");
    }
    merged[key] = it->second;
  }
  return merged;
}

namespace {

// A formula step's keys (sdf/fractals/mandelbulber/step_api.h) through the parser's checks.
class FormulaArgs : public mbf::StepArgs {
 public:
  FormulaArgs(Reader& r, MapReader& m, const YAML::Node& value, std::string at)
      : r_(r), m_(m), value_(value), at_(std::move(at)) {}
  float number(const char* key, float def, float lo, float hi) override {
    auto v = m_.get(key);
    return v ? r_.number(*v, at_ + "." + key, lo, hi) : def;
  }
  int integer(const char* key, int def, int lo, int hi) override {
    auto v = m_.get(key);
    return v ? r_.integer(*v, at_ + "." + key, lo, hi) : def;
  }
  Vec3f vec3(const char* key, Vec3f def) override {
    auto v = m_.get(key);
    return v ? r_.vec3(*v, at_ + "." + key) : def;
  }
  bool flag(const char* key, bool def) override {
    auto v = m_.get(key);
    return v ? r_.word(*v, at_ + "." + key, {"true", "false"}) == "true" : def;
  }
  [[noreturn]] void fail(const std::string& what) override { r_.fail(value_, at_ + ": " + what); }

 private:
  Reader& r_;
  MapReader& m_;
  const YAML::Node& value_;
  std::string at_;
};

template <class... S>
void formulaKinds(mbf::StepList<S...>, std::vector<std::pair<std::string, int>>& out) {
  int k = 0;
  ((out.emplace_back(S::kName, iter::kFormulaOps + k++)), ...);
}

template <class... S>
void encodeFormula(mbf::StepList<S...>, int k, mbf::StepArgs& a, std::vector<float>& q) {
  int at = 0;
  ((at++ == k ? (q.assign(S::kFloats, 0.0f), S::encode(a, q.data())) : void()), ...);
}

// The parameters a built-in step takes in the pool.
constexpr int kBuiltInFloats = 11;

bool sameRange(const ProgramStep& a, const ProgramStep& b) {
  return a.repeat == 1 && b.repeat == 1 && a.first == b.first && a.last == b.last &&
         a.every == b.every && a.run == b.run;
}

// A step and the constant added after it, over the same iterations, are one fused step: the
// power map and + k p (Mandelbulb), the quaternion square and + c (Julia set), a scale about the
// origin and + k p (z = s z + k p, the Mandelbox's form), and a sphere fold before that.
void fuse(std::vector<ProgramStep>& steps) {
  using namespace iter;
  std::vector<ProgramStep> out;
  for (ProgramStep& st : steps) {
    ProgramStep* prev = out.empty() ? nullptr : &out.back();
    if (prev != nullptr && sameRange(*prev, st)) {
      if (st.op == kAddC && prev->op == kMandelbulb) {
        prev->op = kMandelbulbAddC;
        prev->q[1] = st.q[0];
        continue;
      }
      if (st.op == kJuliaC && prev->op == kQuaternionSquare) {
        prev->op = kQuaternionJuliaC;
        std::copy(st.q.begin(), st.q.begin() + 4, prev->q.begin());
        continue;
      }
      if (st.op == kAddC && prev->op == kScale && prev->q[1] == 0.0f && prev->q[2] == 0.0f &&
          prev->q[3] == 0.0f) {
        prev->op = kScaleAddC;
        prev->q[1] = st.q[0];
        ProgramStep* before = out.size() > 1 ? &out[out.size() - 2] : nullptr;
        if (before != nullptr && before->op == kSphereFold && sameRange(*before, *prev)) {
          before->op = kSphereScaleAddC;
          before->q[3] = prev->q[0];
          before->q[4] = prev->q[1];
          out.pop_back();
        }
        continue;
      }
    }
    out.push_back(std::move(st));
  }
  steps = std::move(out);
}

}  // namespace

// An iteration program (`fractal`): its estimate and its steps, encoded as
// src/sdf/fractals/iteration_program.h reads them. Without `steps`, the Mandelbox's.
std::vector<float> SceneParser::iterationProgram(MapReader& m, const std::string& path) {
  using namespace iter;
  std::vector<float> out(kProgramFloats, 0.0f);
  out[0] = kLinear;
  if (auto v = m.get("estimate")) {
    static const std::vector<std::string> kEstimates = {
        "linear", "log", "box", "sphere", "kleinian", "plane", "max_axis", "jos_kleinian"};
    const std::string e = r_.word(*v, path + ".estimate", kEstimates);
    for (size_t i = 0; i < kEstimates.size(); ++i)
      if (e == kEstimates[i]) out[0] = static_cast<float>(i);
  }
  if (auto v = m.get("gradient"))
    out[4] = r_.word(*v, path + ".gradient", {"true", "false"}) == "true" ? 1.0f : 0.0f;
  if (auto v = m.get("estimate_constants")) {
    const auto c = r_.vector(*v, path + ".estimate_constants", 3);
    out[5] = c[0], out[6] = c[1], out[7] = c[2];
  }
  auto list = m.get("steps");
  YAML::Node steps;
  if (list) {
    r_.plain(*list, path + ".steps");
    if (!list->IsSequence() || list->size() == 0)
      r_.fail(*list, path +
                         ".steps: expected a list of steps such as [{box_fold: {}}, "
                         "{sphere_fold: {}}, {scale: {factor: 2}}, {add_c: {}}], got " +
                         Reader::show(*list));
    if (list->size() > static_cast<size_t>(kMaxSteps))
      r_.fail(*list, path + ".steps: at most " + std::to_string(kMaxSteps) + " steps, got " +
                         std::to_string(list->size()));
    steps = *list;
  } else {
    steps = YAML::Load("[{box_fold: {}}, {sphere_fold: {}}, {scale: {factor: 2}}, {add_c: {}}]");
  }
  std::vector<ProgramStep> program;
  for (size_t k = 0; k < steps.size(); ++k)
    program.push_back(programStep(steps[k], path + ".steps[" + std::to_string(k) + "]"));
  fuse(program);
  int pool = 0;
  for (size_t k = 0; k < program.size(); ++k) {
    const ProgramStep& st = program[k];
    float* e = out.data() + kEntries + static_cast<int>(k) * kEntryFloats;
    e[0] = static_cast<float>(st.op);
    e[1] = static_cast<float>(st.repeat);
    e[2] = static_cast<float>(st.first);
    e[3] = static_cast<float>(st.last);
    e[4] = static_cast<float>(st.every);
    e[5] = static_cast<float>(st.run);
    e[kEntryParams] = static_cast<float>(pool);
    if (pool + static_cast<int>(st.q.size()) > kPoolFloats)
      r_.fail(*list, path + ".steps: the steps' parameters take more than " +
                         std::to_string(kPoolFloats) + " numbers; use fewer steps");
    std::copy(st.q.begin(), st.q.end(), out.begin() + kPool + pool);
    pool += static_cast<int>(st.q.size());
  }
  out[1] = static_cast<float>(program.size());
  return out;
}

// One step of an iteration program: its kind, the iterations it runs on, its parameters.
ProgramStep SceneParser::programStep(const YAML::Node& n, const std::string& what) {
  std::string kind;
  YAML::Node value;
  ProgramStep st;
  st.op = stepHead(n, what, st, kind, value);
  const std::string at = what + "." + kind;
  MapReader p(r_, value, at);
  if (st.op >= iter::kFormulaOps) {
    FormulaArgs a(r_, p, value, at);
    encodeFormula(mbf::Steps{}, st.op - iter::kFormulaOps, a, st.q);
  } else {
    st.q.assign(kBuiltInFloats, 0.0f);
    if (!foldStep(st.op, p, value, at, st.q.data()))
      transformStep(st.op, p, value, at, st.q.data());
  }
  p.finish();
  return st;
}

// A step's kind (its one key of the kinds' table) and the keys beside it (repeat, iterations,
// every, run) into st; returns the kind's code, with its name and value in kind and value.
int SceneParser::stepHead(const YAML::Node& n, const std::string& what, ProgramStep& st,
                          std::string& kind, YAML::Node& value) {
  using namespace iter;
  static const std::vector<std::pair<std::string, int>> kKinds = [] {
    std::vector<std::pair<std::string, int>> k = {{"box_fold", kBoxFold},
                                                  {"sphere_fold", kSphereFold},
                                                  {"abs_fold", kAbsFold},
                                                  {"plane_fold", kPlaneFold},
                                                  {"rotate", kRotate},
                                                  {"scale", kScale},
                                                  {"translate", kTranslate},
                                                  {"menger_fold", kMengerFold},
                                                  {"sierpinski_fold", kSierpinskiFold},
                                                  {"octahedral_fold", kOctahedralFold},
                                                  {"mandelbulb", kMandelbulb},
                                                  {"add_c", kAddC},
                                                  {"julia_c", kJuliaC},
                                                  {"quaternion_square", kQuaternionSquare},
                                                  {"invert", kInvert},
                                                  {"mod_fold", kModFold}};
    formulaKinds(mbf::Steps{}, k);
    return k;
  }();
  if (!n.IsMap())
    r_.fail(n, what + ": expected a step (a map such as {box_fold: {limit: 1}}), got " +
                   Reader::show(n));
  MapReader m(r_, n, what);
  int op = kNone;
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string key = r_.key(it->first, what);
    for (const auto& k : kKinds)
      if (key == k.first) {
        if (!kind.empty())
          r_.fail(it->first, what + ": a step has one kind, but both '" + kind + "' and '" + key +
                                 "' are given");
        kind = key, op = k.second, value = it->second;
      }
  }
  if (kind.empty()) {
    std::string list;
    for (const auto& k : kKinds) list += (list.empty() ? "" : ", ") + k.first;
    r_.fail(n, what + ": expected a step kind, one of: " + list);
  }
  m.get(kind);
  if (auto v = m.get("repeat")) st.repeat = r_.integer(*v, what + ".repeat", 1, 16);
  if (auto v = m.get("iterations")) {
    const auto r = r_.vector(*v, what + ".iterations", 2, 1.0f, 1000.0f);
    if (r[0] != std::floor(r[0]) || r[1] != std::floor(r[1]) || r[1] < r[0])
      r_.fail(*v,
              what + ".iterations: expected [first, last], whole numbers from 1, first <= last");
    st.first = static_cast<int>(r[0]), st.last = static_cast<int>(r[1]);
  }
  if (auto v = m.get("every")) st.every = r_.integer(*v, what + ".every", 1, 1000);
  if (auto v = m.get("run")) st.run = r_.integer(*v, what + ".run", 1, 1000);
  m.finish();
  return op;
}

float SceneParser::stepNumber(MapReader& p, const std::string& at, const char* key, float def,
                              float lo, float hi, bool excl) {
  auto v = p.get(key);
  return v ? r_.number(*v, at + "." + key, lo, hi, excl) : def;
}

Vec3f SceneParser::stepVector(MapReader& p, const std::string& at, const char* key, Vec3f def) {
  auto v = p.get(key);
  return v ? r_.vec3(*v, at + "." + key) : def;
}

// The parameters of the fold steps (box, sphere, abs, plane, mod folds and inversions) into q;
// false for another kind of step.
bool SceneParser::foldStep(int op, MapReader& p, const YAML::Node& value, const std::string& at,
                           float* q) {
  using namespace iter;
  switch (op) {
    case kBoxFold: {  // one limit, or one per axis
      auto v = p.get("limit");
      if (v && v->IsSequence()) {
        const auto l = r_.vector(*v, at + ".limit", 3, 0.0f, kNoMax, true);
        q[0] = l[0], q[1] = l[1], q[2] = l[2];
      } else {
        q[0] = q[1] = q[2] = v ? r_.number(*v, at + ".limit", 0.0f, kNoMax, true) : 1.0f;
      }
      return true;
    }
    case kInvert: {
      const float r = stepNumber(p, at, "radius", 1.0f, 0.0f, 1e3f, true);
      q[0] = r * r;
      return true;
    }
    case kModFold: {  // one period, or one per axis (0: that axis left alone)
      auto v = p.get("period");
      if (v && v->IsSequence()) {
        const auto l = r_.vector(*v, at + ".period", 3, 0.0f, kNoMax);
        q[0] = l[0], q[1] = l[1], q[2] = l[2];
      } else {
        q[0] = q[1] = q[2] = v ? r_.number(*v, at + ".period", 0.0f, kNoMax, true) : 2.0f;
      }
      for (int i = 0; i < 3; ++i) q[3 + i] = q[i] > 0.0f ? 1.0f / q[i] : 0.0f;
      return true;
    }
    case kSphereFold: {
      const float mn = stepNumber(p, at, "min_radius", 0.5f, 0.0f, kNoMax, true);
      const float fx = stepNumber(p, at, "fixed_radius", 1.0f, 0.0f, kNoMax, true);
      if (fx / mn > 1e3f) r_.fail(value, at + ": fixed_radius / min_radius at most 1000");
      q[0] = mn * mn, q[1] = fx * fx, q[2] = (fx * fx) / (mn * mn);
      return true;
    }
    case kAbsFold: {
      q[0] = q[1] = q[2] = 1.0f;
      if (auto v = p.get("axes")) {
        q[0] = q[1] = q[2] = 0.0f;
        const std::array<float, 3> a = mirror(*v, at + ".axes");
        q[0] = a[0], q[1] = a[1], q[2] = a[2];
      }
      return true;
    }
    case kPlaneFold: {
      auto v = p.get("normal");
      const Vec3f nn = v ? r_.direction(*v, at + ".normal") : Vec3f(1.0f, 0.0f, 0.0f);
      q[0] = nn.x, q[1] = nn.y, q[2] = nn.z;
      q[3] = stepNumber(p, at, "offset", 0.0f);
      return true;
    }
    default:
      return false;
  }
}

// The parameters of the other steps into q.
void SceneParser::transformStep(int& op, MapReader& p, const YAML::Node& value,
                                const std::string& at, float* q) {
  using namespace iter;
  switch (op) {
    case kRotate: {
      // The rotate modifier's forms: [x, y, z] degrees or {axis, angle}.
      auto v = p.get("angles");
      auto axis = p.get("axis");
      auto angle = p.get("angle");
      std::array<float, 9> r{1, 0, 0, 0, 1, 0, 0, 0, 1};
      if (v && (axis || angle)) r_.fail(value, at + ": give angles, or axis and angle");
      if (v) r = rotation(*v, at + ".angles");
      if (axis || angle) {
        YAML::Node aa;
        if (axis) aa["axis"] = *axis;
        if (angle) aa["angle"] = *angle;
        if (!axis || !angle) r_.fail(value, at + ": expected 'axis' and 'angle' (degrees)");
        r = rotation(aa, at);
      }
      for (int i = 0; i < 9; ++i) q[i] = r[static_cast<size_t>(i)];
      break;
    }
    case kScale: {
      const float f = stepNumber(p, at, "factor", 2.0f, -100.0f, 100.0f);
      if (f == 0.0f) r_.fail(value, at + ".factor: expected a non-zero number");
      const Vec3f c = stepVector(p, at, "center", Vec3f(0.0f));
      q[0] = f, q[1] = (f - 1.0f) * c.x, q[2] = (f - 1.0f) * c.y, q[3] = (f - 1.0f) * c.z;
      break;
    }
    case kTranslate: {
      const Vec3f t = stepVector(p, at, "offset", Vec3f(0.0f));
      q[0] = t.x, q[1] = t.y, q[2] = t.z;
      break;
    }
    case kMengerFold: {
      const float f = stepNumber(p, at, "scale", 3.0f, 1.0f, 100.0f, true);
      const Vec3f o = stepVector(p, at, "offset", Vec3f(1.0f));
      q[0] = f, q[1] = (f - 1.0f) * o.x, q[2] = (f - 1.0f) * o.y, q[3] = (f - 1.0f) * o.z;
      q[4] = -0.5f * q[3];
      break;
    }
    case kMandelbulb:
      q[0] = stepNumber(p, at, "power", 8.0f, 2.0f, 64.0f);
      break;
    case kAddC: {
      // derivative: false leaves dr as the step before set it (Mandelbulber's formulas add
      // their 1 themselves); then the scale may differ per axis.
      auto d = p.get("derivative");
      const bool plain = d && r_.word(*d, at + ".derivative", {"true", "false"}) == "false";
      auto v = p.get("scale");
      if (plain) {
        const Vec3f k = v && v->IsSequence()
                            ? r_.vec3(*v, at + ".scale", -100.0f, 100.0f)
                            : Vec3f(v ? r_.number(*v, at + ".scale", -100.0f, 100.0f) : 1.0f);
        q[0] = k.x, q[1] = k.y, q[2] = k.z;
        op = kAddCPlain;
        return;
      }
      q[0] = v ? r_.number(*v, at + ".scale", -100.0f, 100.0f) : 1.0f;
      break;
    }
    case kJuliaC: {
      auto v = p.get("c");
      if (!v) r_.fail(value, at + ": expected c, the constant: [x, y, z] or [x, y, z, w]");
      r_.plain(*v, at + ".c");
      const int count = v->IsSequence() && v->size() == 4 ? 4 : 3;
      const auto c = r_.vector(*v, at + ".c", count);
      for (int i = 0; i < count; ++i) q[i] = c[static_cast<size_t>(i)];
      break;
    }
    default:  // sierpinski_fold, octahedral_fold, quaternion_square: no parameters
      break;
  }
}

}  // namespace rm::parsing

namespace rm::mbf {

// Mandelbulber's SetRotation2: M = Rz Ry Rx (angles in degrees), applied as M v.
std::array<float, 9> mandelbulberRotation(Vec3f degrees) {
  const double k = 3.14159265358979323846 / 180.0;
  const double cx = std::cos(degrees.x * k), sx = std::sin(degrees.x * k);
  const double cy = std::cos(degrees.y * k), sy = std::sin(degrees.y * k);
  const double cz = std::cos(degrees.z * k), sz = std::sin(degrees.z * k);
  const double rz[9] = {cz, -sz, 0, sz, cz, 0, 0, 0, 1};
  const double ry[9] = {cy, 0, sy, 0, 1, 0, -sy, 0, cy};
  const double rx[9] = {1, 0, 0, 0, cx, -sx, 0, sx, cx};
  const auto mul = [](const double* a, const double* b, double* o) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        o[i * 3 + j] = a[i * 3] * b[j] + a[i * 3 + 1] * b[3 + j] + a[i * 3 + 2] * b[6 + j];
  };
  double t[9], m[9];
  mul(rz, ry, t);
  mul(t, rx, m);
  std::array<float, 9> out{};
  for (int i = 0; i < 9; ++i) out[static_cast<size_t>(i)] = static_cast<float>(m[i]);
  return out;
}

}  // namespace rm::mbf
