// The importer: a .fract file's formulas, hybrid sequence and main parameters as scene text.
// The sequence follows Mandelbulber 2.20's cNineFractals::CreateSequence (Krzysztof Marczak,
// src/nine_fractals.cpp): with the hybrid on, iteration i uses one formula slot, each slot in
// turn for formula_iterations_N iterations, slots that are off or outside their
// [formula_start_iteration_N, formula_stop_iteration_N] skipped, and after slot 9 the turn
// starts again at repeat_from. Each slot's iterations become the iteration ranges (first, last,
// every, run) of its steps.
#include "import/fract_import.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <memory>

#include "import/fract_scene.h"

namespace rm::fract {

namespace {

constexpr int kSlots = 9;
constexpr int kMaxProgramSteps = 24;  // as the iteration program holds (iteration_program.h)
constexpr int kMaxIterations = 1000;

// A slot's iterations (counted from 1) as ranges: from `first` to `last`, `run` iterations in a
// row every `every`.
struct Range {
  int first, last, every, run;
};

std::vector<Range> ranges(const std::vector<int>& its) {
  std::vector<Range> out;
  size_t k = 0;
  while (k < its.size()) {
    size_t r = 1;  // the run at k
    while (k + r < its.size() && its[k + r] == its[k] + static_cast<int>(r)) ++r;
    if (k + r == its.size()) {
      out.push_back({its[k], its[k] + static_cast<int>(r) - 1, 1, 1});
      break;
    }
    const int every = its[k + r] - its[k];
    // How far the pattern (r in a row, every `every`) goes on.
    size_t end = k + r;
    int last = its[k + r - 1];
    while (true) {
      size_t j = end;
      bool whole = true;
      for (size_t q = 0; q < r; ++q)
        if (j + q >= its.size() || its[j + q] != its[end - r] + every + static_cast<int>(q))
          whole = false;
      if (!whole) break;
      last = its[j + r - 1];
      end = j + r;
    }
    out.push_back({its[k], last, every, static_cast<int>(r)});
    k = end;
  }
  return out;
}

std::string withRange(const std::string& step, const Range& r, int iterations) {
  std::string s = step.substr(0, step.size() - 1);  // without its closing brace
  if (r.first != 1 || r.last < iterations)
    s += ", iterations: [" + std::to_string(r.first) + ", " + std::to_string(r.last) + "]";
  if (r.every != 1) s += ", every: " + std::to_string(r.every);
  if (r.run != 1 && r.run < r.every) s += ", run: " + std::to_string(r.run);
  return s + "}";
}

struct Slot {
  int id = 0;
  const FormulaMapping* map = nullptr;
  std::vector<std::string> steps;  // its own, then add_c or julia_c
  int count = 1, start = 0, stop = 250;
  int line = 0;
};

bool endsWith(const std::string& s, const std::string& tail) {
  if (s.size() < tail.size()) return false;
  for (size_t i = 0; i < tail.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - tail.size() + i])) != tail[i])
      return false;
  return true;
}

const char* estimateWord(Estimate e, bool hybrid) {
  switch (e) {
    case Estimate::Log:
      return "log";
    case Estimate::Ifs:
      return hybrid ? "linear" : "sphere";
    case Estimate::PseudoKleinian:
      return "kleinian";
    case Estimate::JosKleinian:
      return "jos_kleinian";
    case Estimate::MaxAxis:
      return "max_axis";
    default:
      return "linear";
  }
}

}  // namespace

bool isFractFile(const std::string& path, const std::string& text) {
  return endsWith(path, ".fract") || looksLikeFract(text);
}

bool toSceneText(std::string& text, std::string& name) {
  if (!isFractFile(name, text)) return false;
  text = importFract(text, name).yaml;
  const size_t dot = name.rfind('.');
  const size_t slash = name.find_last_of('/');
  name =
      (dot != std::string::npos && (slash == std::string::npos || dot > slash) ? name.substr(0, dot)
                                                                               : name) +
      ".yaml";
  return true;
}

std::vector<std::string> noteLines(const FractImport& im, const std::string& file) {
  std::vector<std::string> out;
  for (const ImportNote& n : im.notes)
    out.push_back(file + ":" + std::to_string(n.line) + ": " + n.key + ": " +
                  (n.ignored ? "left out: " : "approximated: ") + n.what);
  if (!im.unused.empty()) {
    std::string keys;
    for (const std::string& k : im.unused) keys += (keys.empty() ? "" : ", ") + k;
    out.push_back(file + ": settings that do not change a still picture, not imported: " + keys);
  }
  return out;
}

namespace {

// Files of older versions, as Mandelbulber 2.20 reads them (cSettings::Compatibility and
// Compatibility2, src/settings.cpp): keys renamed since, values whose meaning changed.
void upgrade(FractFile& f, double version) {
  const auto rename = [](std::string& k, const std::string& from, const std::string& to) {
    const size_t at = k.find(from);
    if (at != std::string::npos) k.replace(at, from.size(), to);
  };
  for (FractSection& sec : f.sections) {
    std::map<std::string, FractValue> keys;
    std::vector<std::string> order;
    for (const std::string& key : sec.order) {
      std::string k = key;
      FractValue v = sec.keys.at(key);
      if (version <= 2.01) {
        rename(k, "aux_light_predefined", "aux_light");
        if (k == "volumetric_light_intensity_0") k = "main_light_volumetric_intensity";
        if (k == "volumetric_light_enabled_0") k = "main_light_volumetric_enabled";
        rename(k, "volumetric_light", "aux_light_volumetric");
      }
      if (version <= 2.04 && k == "fractal_constant_factor" &&
          v.text.find(' ') == std::string::npos)
        v.text = v.text + " " + v.text + " " + v.text;
      if (version <= 2.06 && k == "linear_DE_mode") k = "delta_DE_function", v.text = "1";
      if (version <= 2.071) {
        for (const char* name :
             {"shading", "specular", "transparency_of_surface", "transparency_of_interior",
              "transparency_index_of_refraction", "transparency_interior_color",
              "fresnel_reflectance", "coloring_random_seed", "coloring_saturation",
              "coloring_speed", "coloring_palette_size", "coloring_palette_offset",
              "surface_color_palette", "fractal_coloring_algorithm",
              "fractal_coloring_sphere_radius", "fractal_coloring_line_direction"})
          if (k == name) k = std::string("mat1_") + name;
        if (k == "reflect") k = "mat1_reflectance";
        if (k == "fractal_color") k = "mat1_use_colors_from_palette";
      }
      if (version < 2.09 && k == "delta_DE_function")
        v.text = v.text == "0" ? "2" : v.text == "2" ? "0" : v.text;
      if (version < 2.12) rename(k, "gpu_", "opencl_");
      if (keys.count(k) != 0) continue;  // an old name beside its new one: the new one stands
      keys[k] = v;
      order.push_back(k);
    }
    sec.keys = std::move(keys);
    sec.order = std::move(order);
  }
  FractSection* main = nullptr;
  for (FractSection& sec : f.sections)
    if (sec.name == "main_parameters") main = &sec;
  if (main == nullptr) return;
  const auto set = [&](const std::string& k, const std::string& v) {
    if (main->keys.count(k) == 0) main->order.push_back(k);
    main->keys[k] = FractValue{v, main->keys.count(k) ? main->keys[k].line : main->line, 1};
  };
  auto function = main->keys.find("delta_DE_function");
  if (version <= 2.06 && function != main->keys.end() && function->second.text != "1")
    set("delta_DE_function", "2");
  auto method = main->keys.find("delta_DE_method");
  if (version < 2.20 && (method == main->keys.end() || method->second.text == "0"))
    set("delta_DE_function", "0");
  if (version <= 2.06)
    for (FractSection& sec : f.sections)
      if (sec.name.rfind("fractal_", 0) == 0 && sec.keys.count("IFS_rotation_enabled") == 0) {
        sec.keys["IFS_rotation_enabled"] = FractValue{"true", sec.line, 1};
        sec.order.push_back("IFS_rotation_enabled");
      }
}

// The slots' formulas and their keys, each slot's steps with its constant after them.
std::vector<Slot> readSlots(const FractFile& f, SectionValues& m, std::vector<ImportNote>& notes,
                            std::vector<std::unique_ptr<SectionValues>>& sections, bool hybrid) {
  std::vector<Slot> slots(kSlots);
  const bool julia = m.flag("julia_mode", false);
  const Vec3d juliaC = m.vec3("julia_c", Vec3d(0.0));
  const Vec3d factor = m.vec3("fractal_constant_factor", Vec3d(1.0));
  for (int k = 0; k < kSlots; ++k) {
    const std::string n = std::to_string(k + 1);
    Slot& s = slots[static_cast<size_t>(k)];
    s.id = m.integer("formula_" + n, k == 0 ? 2 : 0);
    s.line = m.line("formula_" + n);
    const bool enabled = m.flag("fractal_enable_" + n, true);
    s.count = std::max(1, m.integer("formula_iterations_" + n, 1));
    s.start = m.integer("formula_start_iteration_" + n, 0);
    s.stop = m.integer("formula_stop_iteration_" + n, 250);
    const double weight = m.number("formula_weight_" + n, 1.0);
    const bool bailoutCheck = m.flag("check_for_bailout_" + n, true);
    const bool dontAdd = m.flag("dont_add_c_constant_" + n, false);
    if ((!hybrid && k > 0) || !enabled) s.id = 0;
    auto section = std::make_unique<SectionValues>(f, f.section("fractal_" + n), notes);
    if (s.id != 0) {
      const char* name = mandelbulberFormulaName(s.id);
      s.map = findFormulaMapping(s.id);
      if (s.map == nullptr) {
        const FractValue* v = nullptr;
        if (const FractSection* mainSec = f.section("main_parameters")) {
          auto it = mainSec->keys.find("formula_" + n);
          if (it != mainSec->keys.end()) v = &it->second;
        }
        throw FractError(f.file, v ? v->line : 1, v ? v->column : 1,
                         "formula_" + n + ": Mandelbulber's formula " + std::to_string(s.id) +
                             (name ? std::string(" (") + name + ")" : std::string(" (unknown)")) +
                             " is not one raymarch can draw yet; docs/mandelbulber.md lists "
                             "those it can");
      }
      try {
        s.map->steps(*section, s.steps);
      } catch (const FormulaUnsupported& u) {
        throw FractError(f.file, section->line(u.key), 1,
                         "[fractal_" + n + "] " + u.key + ": " + u.why);
      }
      const bool add = s.map->cpixel == 2 ? false : s.map->cpixel == 1 ? dontAdd : !dontAdd;
      if (add) {
        if (julia)
          s.steps.push_back("{julia_c: {c: " + vec(juliaC * factor) + "}}");
        else
          s.steps.push_back("{add_c: {scale: " + vec(factor) + ", derivative: false}}");
      }
      if (hybrid && weight < 1.0)
        section->approximate("formula_weight_" + n, "the formula is applied at full weight");
      if (hybrid && !bailoutCheck)
        m.approximate("check_for_bailout_" + n, "the bailout is checked after every formula");
    } else {
      // An empty slot's section (Mandelbulber writes them) is nothing to report.
      if (const FractSection* sec = f.section("fractal_" + n))
        for (const std::string& key : sec->order) section->skip(key);
    }
    sections.push_back(std::move(section));
  }
  return slots;
}

// Mandelbulber's sequence: the slot of each iteration (from 0).
std::vector<int> sequence(const std::vector<Slot>& slots, int iterations, int repeatFrom,
                          bool hybrid) {
  std::vector<int> seq(static_cast<size_t>(iterations), 0);
  if (!hybrid) return seq;
  int slot = 0, counter = 0;
  for (int i = 0; i < iterations; ++i) {
    ++counter;
    int tries = 0;
    while ((slots[static_cast<size_t>(slot)].id == 0 ||
            i < slots[static_cast<size_t>(slot)].start ||
            i > slots[static_cast<size_t>(slot)].stop) &&
           tries < kSlots) {
      ++slot;
      if (slot >= kSlots) slot = repeatFrom - 1;
      ++tries;
    }
    seq[static_cast<size_t>(i)] = slots[static_cast<size_t>(slot)].id == 0 ? -1 : slot;
    if (counter >= slots[static_cast<size_t>(slot)].count) {
      counter = 0;
      ++slot;
      if (slot >= kSlots) slot = repeatFrom - 1;
    }
  }
  return seq;
}

}  // namespace

namespace {

// The box of Mandelbulber's limits, from limit_min to limit_max: the node's lines.
std::vector<std::string> limitsBox(SectionValues& m) {
  const Vec3d lo = m.vec3("limit_min", Vec3d(-10.0)), hi = m.vec3("limit_max", Vec3d(10.0));
  Vec3d half((hi.x - lo.x) / 2.0, (hi.y - lo.y) / 2.0, (hi.z - lo.z) / 2.0);
  if (!(half.x > 0.0) || !(half.y > 0.0) || !(half.z > 0.0)) {
    m.approximate("limit_max", "the box of the limits is empty: a very thin one is used");
    half = Vec3d(std::max(half.x, 1e-6), std::max(half.y, 1e-6), std::max(half.z, 1e-6));
  }
  const Vec3d centre((hi.x + lo.x) / 2.0, (hi.y + lo.y) / 2.0, (hi.z + lo.z) / 2.0);
  return {"box: {size: " + vec(half) + "}  # limit_min, limit_max", "translate: " + vec(centre)};
}

// A combination around the fractal: its kind, the children listed before what it holds and those
// after.
struct Level {
  std::string op;
  std::vector<std::vector<std::string>> before, after;
  int source = 0;
};

// What the fractal is combined with, outermost first: the limits' box (which cuts everything),
// then the primitives, the last in the calculation order outermost, those of one kind in a row
// together.
std::vector<Level> combinations(SectionValues& m) {
  std::vector<Level> inner;  // innermost first
  for (const PrimitiveNode& p : readPrimitives(m)) {
    if (p.reversed) {
      inner.push_back(Level{p.op, {p.lines}, {}, p.source});
    } else if (!inner.empty() && inner.back().op == p.op && inner.back().before.empty()) {
      inner.back().after.push_back(p.lines);
    } else {
      inner.push_back(Level{p.op, {}, {p.lines}, p.source});
    }
  }
  if (m.flag("limits_enabled", false))
    inner.push_back(Level{"intersection", {}, {limitsBox(m)}, m.line("limits_enabled")});
  else {
    m.skip("limit_min");
    m.skip("limit_max");
  }
  return std::vector<Level>(inner.rbegin(), inner.rend());
}

// A child node of the combination at depth j: a list item at column 4 (j + 1).
void writeChild(SceneWriter& out, size_t j, const std::vector<std::string>& lines, int source) {
  const std::string pad(4 * (j + 1), ' ');
  for (size_t i = 0; i < lines.size(); ++i)
    out.line(pad + (i == 0 ? "- " : "  ") + lines[i], source);
}

// Mandelbulber's global box and spherical foldings (its "basic folding" settings), which its
// Compute loop applies at the start of every iteration, before the iteration's formula: steps
// ahead of the formulas' own, running every iteration.
void globalFolds(SectionValues& m, std::vector<std::string>& steps, std::vector<int>& lines) {
  std::vector<std::string> folds;
  std::vector<int> foldLines;
  if (m.flag("box_folding", false)) {
    folds.push_back("{box_fold_value: {limit: " + num(m.number("box_folding_limit", 1.0)) +
                    ", value: " + num(m.number("box_folding_value", 2.0)) + "}}");
    foldLines.push_back(m.line("box_folding"));
  } else {
    m.skip("box_folding_limit");
    m.skip("box_folding_value");
  }
  if (m.flag("spherical_folding", false)) {
    double inner = m.number("spherical_folding_inner", 0.5);
    double outer = m.number("spherical_folding_outer", 1.0);
    if (!(inner > 0.0) || !(outer > 0.0) || outer / inner > 1000.0) {
      m.approximate("spherical_folding_inner",
                    "the radii must be above 0, the outer at most 1000 times the inner");
      outer = std::clamp(outer, 1e-6, 1e6);
      inner = std::clamp(inner, outer / 1000.0, 1e6);
    }
    folds.push_back("{sphere_fold: {min_radius: " + num(inner) + ", fixed_radius: " + num(outer) +
                    "}}");
    foldLines.push_back(m.line("spherical_folding"));
  } else {
    m.skip("spherical_folding_inner");
    m.skip("spherical_folding_outer");
  }
  steps.insert(steps.begin(), folds.begin(), folds.end());
  lines.insert(lines.begin(), foldLines.begin(), foldLines.end());
}

// The estimate, whether by the gradient (delta DE), and the bailout: as Mandelbulber chooses them
// (nine_fractals.cpp).
struct EstimateChoice {
  Estimate estimate;
  bool delta;
  double bailout;
};
EstimateChoice chooseEstimate(SectionValues& m, const std::vector<Slot>& slots, bool hybrid) {
  const int method = m.integer("delta_DE_method", 0);  // 0 preferred, 1 delta, 2 analytic
  const int function = m.integer("delta_DE_function", 0);
  bool delta = method == 1;
  std::map<Estimate, int> uses;
  double bailout = 0.0;
  for (const Slot& s : slots) {
    if (s.map == nullptr) continue;
    if (method == 0 && s.map->deltaDE) delta = true;
    if (s.map->estimate != Estimate::None) uses[s.map->estimate] += s.count;  // not transforms
    bailout = std::max(bailout, s.map->bailout);
  }
  Estimate estimate = slots[0].map != nullptr ? slots[0].map->estimate : Estimate::Linear;
  if (hybrid) {
    int most = -1;
    for (const auto& u : uses)
      if (u.second > most) most = u.second, estimate = u.first;
    static const Estimate kChosen[] = {
        Estimate::Linear,      Estimate::Linear, Estimate::Log,    Estimate::PseudoKleinian,
        Estimate::JosKleinian, Estimate::Linear, Estimate::MaxAxis};
    if (function >= 1 && function <= 6) estimate = kChosen[function];
    if (function == 5) m.approximate("delta_DE_function", "the custom estimate is the linear one");
  }
  if (!m.flag("use_default_bailout", true))
    bailout = m.number("bailout", 100.0);
  else
    m.skip("bailout");
  const double offset = m.number("linear_DE_offset", 0.0);
  if (offset != 0.0) m.approximate("linear_DE_offset", "the linear estimate has no offset");
  return EstimateChoice{estimate, delta, bailout};
}

// The `object:` section: the iteration program of the slots' steps over their iterations.
void writeFractal(const FractFile& f, SectionValues& m, std::vector<ImportNote>& notes,
                  std::vector<std::unique_ptr<SectionValues>>& sections, SceneWriter& out) {
  const bool hybrid = m.flag("hybrid_fractal_enable", false);
  if (m.flag("boolean_operators", false))
    m.approximate("boolean_operators", "only the first formula is drawn, not the combination");
  const std::vector<Slot> slots =
      readSlots(f, m, notes, sections, hybrid && !m.flag("boolean_operators", false));
  int iterations = m.integer("N", 250);
  if (iterations < 1 || iterations > kMaxIterations) {
    m.approximate("N", "raymarch runs 1 to " + std::to_string(kMaxIterations) + " iterations");
    iterations = std::clamp(iterations, 1, kMaxIterations);
  }
  m.skip("minN");
  const int repeatFrom = std::clamp(m.integer("repeat_from", 1), 1, kSlots);
  const std::vector<int> seq = sequence(slots, iterations, repeatFrom, hybrid);

  const EstimateChoice chosen = chooseEstimate(m, slots, hybrid);
  const Estimate estimate = chosen.estimate;
  const bool delta = chosen.delta;
  const double bailout = chosen.bailout;

  // Each slot's steps over its iterations.
  std::vector<std::string> steps;
  std::vector<int> stepLines;
  for (int k = 0; k < kSlots; ++k) {
    const Slot& s = slots[static_cast<size_t>(k)];
    std::vector<int> its;
    for (int i = 0; i < iterations; ++i)
      if (seq[static_cast<size_t>(i)] == k) its.push_back(i + 1);
    if (its.empty() || s.map == nullptr) continue;
    for (const Range& r : ranges(its))
      for (const std::string& st : s.steps) {
        steps.push_back(withRange(st, r, iterations));
        stepLines.push_back(s.line);
      }
  }
  if (steps.empty())
    throw FractError(f.file, 1, 1, "the file's formulas draw nothing (every slot is off)");
  globalFolds(m, steps, stepLines);
  if (static_cast<int>(steps.size()) > kMaxProgramSteps)
    throw FractError(f.file, slots[0].line > 0 ? slots[0].line : 1, 1,
                     "the hybrid's sequence needs " + std::to_string(steps.size()) +
                         " steps, more than the " + std::to_string(kMaxProgramSteps) +
                         " an iteration program holds");
  std::string which;
  for (size_t k = 0; k < slots.size(); ++k)
    if (slots[k].map != nullptr)
      which += (which.empty() ? "" : ", ") + std::string("formula_") + std::to_string(k + 1) +
               ": " + slots[k].map->name + " (" + std::to_string(slots[k].id) + ")";
  // The limits and primitives: combinations around the fractal, which is nested n deep.
  const std::vector<Level> levels = combinations(m);
  const size_t n = levels.size();
  const int x = static_cast<int>(4 * n);
  const std::string pad(static_cast<size_t>(x), ' ');
  out.line("object:");
  for (size_t j = 0; j < n; ++j) {
    out.line((j == 0 ? std::string("  ") : std::string(4 * j, ' ') + "- ") + levels[j].op + ":",
             levels[j].source);
    for (const auto& child : levels[j].before) writeChild(out, j, child, levels[j].source);
  }
  out.line((n == 0 ? std::string("  ") : pad + "- ") + "fractal:  # " + which, slots[0].line);
  out.entry(4 + x, "iterations", std::to_string(iterations), m, "N");
  out.entry(4 + x, "bailout", num(std::clamp(bailout, 1.0, 1e9)), m,
            m.has("bailout") ? "bailout" : "");
  out.entry(4 + x, "estimate", estimateWord(estimate, hybrid), m, "");
  if (estimate == Estimate::Ifs && !hybrid) out.line(pad + "    size: 2");
  if (delta) out.line(pad + "    gradient: true", m.line("delta_DE_method"));
  // The estimate's constants, from the first formula of that estimate that has them.
  for (size_t k = 0; k < slots.size(); ++k)
    if (slots[k].map != nullptr && slots[k].map->estimate == estimate &&
        slots[k].map->estimateKeys != nullptr) {
      std::vector<std::string> keys;
      slots[k].map->estimateKeys(*sections[k], keys);
      for (const std::string& line : keys) out.line(pad + "    " + line, slots[k].line);
      break;
    }
  out.line(pad + "    steps:");
  for (size_t i = 0; i < steps.size(); ++i) out.line(pad + "      - " + steps[i], stepLines[i]);
  for (size_t j = n; j-- > 0;)
    for (const auto& child : levels[j].after) writeChild(out, j, child, levels[j].source);
  out.line("  material: surface");
}

// Keys that do not change a still picture.
bool nonPicture(const std::string& k) {
  static const char* kPrefixes[] = {"anim_",
                                    "keyframe",
                                    "flight_",
                                    "file_",
                                    "netrender",
                                    "voxel_",
                                    "opencl_",
                                    "mesh_",
                                    "stereo_",
                                    "sound_",
                                    "queue_",
                                    "image_preview",
                                    "camera_movement",
                                    "camera_rotation_",
                                    "frames_",
                                    "frame_",
                                    "show_",
                                    "auto_",
                                    "description",
                                    "aux_light_manual",
                                    "save_",
                                    "jpeg_",
                                    "append_",
                                    "alpha_",
                                    "zbuffer_",
                                    "normal_",
                                    "specular_",
                                    "diffuse_",
                                    "world_",
                                    "shadows_postfix",
                                    "limit_CPU",
                                    "start_frame",
                                    "end_frame",
                                    "light_placement",
                                    "camera_straight",
                                    "image_proportion",
                                    "tiff_",
                                    "linear_colorspace",
                                    "color_enabled",
                                    "color_postfix",
                                    "color_quality",
                                    "stop_at",
                                    "formula_code",
                                    "image_detached",
                                    "legacy_coordinate",
                                    "random_lights_",
                                    "target_",
                                    "UI_",
                                    "nav_"};
  for (const char* p : kPrefixes)
    if (k.rfind(p, 0) == 0) return true;
  return false;
}

}  // namespace

FractImport importFract(const std::string& text, const std::string& file) {
  FractFile f = readFractFile(text, file);
  FractImport im;
  double version = 2.20;
  if (!f.version.empty()) {
    double v = 0.0;
    if (parseNumber(f.version, v)) version = v;
    upgrade(f, version);
    if (parseNumber(f.version, v) && v >= 2.21)
      im.notes.push_back(ImportNote{
          f.versionLine, "version",
          "written by Mandelbulber " + f.version + ", newer than the 2.20 the importer follows",
          false});
  }
  const FractSection* mainSection = f.section("main_parameters");
  std::vector<std::unique_ptr<SectionValues>> sections;
  SectionValues m(f, mainSection, im.notes);
  SceneWriter out;
  out.line("# Imported from a Mandelbulber settings file by raymarch import; the comments name");
  out.line("# the Mandelbulber setting each value comes from (docs/mandelbulber.md).");
  writeRender(m, out);
  writeCamera(m, out);
  writeLights(m, out);
  writeEnvironment(m, out);
  writeMaterial(m, out);
  writeFractal(f, m, im.notes, sections, out);
  // What nothing read.
  for (const std::string& k : m.unread()) {
    if (nonPicture(k))
      im.unused.push_back(k);
    else
      im.notes.push_back(ImportNote{m.line(k), k, "not imported", true});
  }
  for (size_t s = 0; s < sections.size(); ++s)
    for (const std::string& k : sections[s]->unread())
      im.notes.push_back(ImportNote{sections[s]->line(k),
                                    "[fractal_" + std::to_string(s + 1) + "] " + k, "not imported",
                                    true});
  for (const auto& skipped : f.skipped)
    im.notes.push_back(ImportNote{skipped.first, "'" + skipped.second + "'",
                                  "not a setting ('key value;'): skipped", true});
  for (const FractSection& s : f.sections)
    if (s.name != "main_parameters" && s.name.rfind("fractal_", 0) != 0) {
      if (s.name == "frames" || s.name == "keyframes")
        im.notes.push_back(ImportNote{s.line, "[" + s.name + "]",
                                      "the animation is not imported (the still is)", true});
      else
        im.notes.push_back(ImportNote{s.line, "[" + s.name + "]", "not imported", true});
    }
  std::stable_sort(im.notes.begin(), im.notes.end(),
                   [](const ImportNote& a, const ImportNote& b) { return a.line < b.line; });
  im.yaml = out.text();
  im.sourceLines = out.sources();
  return im;
}

}  // namespace rm::fract
