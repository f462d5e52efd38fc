// The Python package's native module, raymarch._core: one more driver of the engine (like the CLI),
// built with nanobind. It reads scenes with the engine's parser (so scenes built in Python and
// scene files meet in one format and one set of error messages), renders through the renderer
// interface with the GIL released, and hands films to numpy as arrays that own their memory (no
// copy after the render). The pythonic layer (operators, Camera, Scene, Image) is in
// python/raymarch/.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/function.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "animator/animator.h"
#include "backends/backends.h"
#include "engine/field.h"
#include "engine/job.h"
#include "engine/still.h"
#include "io/atomic_file.h"
#include "io/image_output.h"
#include "io/render_report.h"
#include "mesh/mesh_bounds.h"
#include "mesh/mesh_files.h"
#include "scene/input_limits.h"
#include "scene/overrides.h"
#include "scene/presets.h"
#include "scene/scene.h"
#include "sdf/shape_table.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace {

PyObject* g_sceneError = nullptr;  // raymarch.SceneError, set by the package at import

// ---- Scene files as Python values -------------------------------------------------------------

bool isNull(const std::string& s) {
  return s.empty() || s == "~" || s == "null" || s == "Null" || s == "NULL";
}

// A plain (unquoted) YAML scalar as the Python value it reads as: None, bool, int, float or str.
nb::object plainScalar(const std::string& s) {
  if (isNull(s)) return nb::none();
  if (s == "true" || s == "True" || s == "TRUE") return nb::bool_(true);
  if (s == "false" || s == "False" || s == "FALSE") return nb::bool_(false);
  size_t i = (s[0] == '-' || s[0] == '+') ? 1 : 0;
  bool digits = i < s.size();
  for (size_t k = i; k < s.size(); ++k) digits = digits && s[k] >= '0' && s[k] <= '9';
  if (digits) return nb::steal(PyLong_FromString(s.c_str(), nullptr, 10));
  const std::string lower = [&] {
    std::string l = s;
    for (char& c : l) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return l;
  }();
  if (lower == ".inf" || lower == "+.inf") return nb::float_(INFINITY);
  if (lower == "-.inf") return nb::float_(-INFINITY);
  if (lower == ".nan") return nb::float_(NAN);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  const bool hasDigit = s.find_first_of("0123456789") != std::string::npos;
  if (end && *end == 0 && hasDigit && lower.find("inf") == std::string::npos &&
      lower.find("nan") == std::string::npos && lower.find('x') == std::string::npos)
    return nb::float_(v);
  return nb::str(s.c_str());
}

nb::object treeOf(const YAML::Node& n, int depth, size_t& budget) {
  if (depth > 500 || budget == 0)
    throw rm::SceneError("", 0, 0, "the scene is nested too deep or too large to read");
  --budget;
  switch (n.Type()) {
    case YAML::NodeType::Map: {
      nb::dict d;
      for (const auto& kv : n)
        d[treeOf(kv.first, depth + 1, budget)] = treeOf(kv.second, depth + 1, budget);
      return d;
    }
    case YAML::NodeType::Sequence: {
      nb::list l;
      for (const auto& v : n) l.append(treeOf(v, depth + 1, budget));
      return l;
    }
    case YAML::NodeType::Scalar:
      if (n.Tag() == "!") return nb::str(n.Scalar().c_str());  // quoted: a string
      return plainScalar(n.Scalar());
    default:
      return nb::none();
  }
}

// The YAML text as nested dicts, lists and scalars (maps keep their order).
nb::object yamlTree(const std::string& text, const std::string& file) {
  // The limits of every input (scene/input_limits.h), as for a scene file.
  const YAML::Node root = rm::limits::loadYamlDocument(
      text, "the text", [&file](const YAML::Mark& at, const std::string& what) {
        throw rm::SceneError(file, at.line >= 0 ? at.line + 1 : 1,
                             at.column >= 0 ? at.column + 1 : 1, what);
      });
  size_t budget = 1000000;
  return treeOf(root, 0, budget);
}

// ---- Shapes -----------------------------------------------------------------------------------

nb::list shapeList() {
  nb::list out;
  for (const rm::ShapeEntry& e : rm::kShapeTable) {
    nb::list params;
    for (int i = 0; i < e.paramCount; ++i) {
      const rm::ParamSpec& p = e.params[i];
      const char* type = p.type == rm::ParamType::Float  ? "float"
                         : p.type == rm::ParamType::Int  ? "int"
                         : p.type == rm::ParamType::Vec3 ? "vec3"
                                                         : "vec4";
      nb::list def;
      for (int k = 0; k < rm::paramFloatCount(p.type); ++k) def.append(p.def[k]);
      nb::dict d;
      d["name"] = p.name;
      d["type"] = type;
      d["default"] = def;
      d["min"] = p.minValue;
      d["max"] = p.maxValue;
      d["exclusive_min"] = (p.flags & rm::kExclusiveMin) != 0;
      d["doc"] = p.doc ? p.doc : "";
      params.append(d);
    }
    nb::dict d;
    d["name"] = e.name;
    d["params"] = params;
    out.append(d);
  }
  return out;
}

// ---- Arrays that own their memory -------------------------------------------------------------

template <class T>
nb::ndarray<nb::numpy, T> ownedArray(std::vector<T>&& data, std::initializer_list<size_t> shape) {
  auto* heap = new std::vector<T>(std::move(data));
  nb::capsule owner(heap, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  return nb::ndarray<nb::numpy, T>(heap->data(), shape, owner);
}

// ---- A render and its result ------------------------------------------------------------------

struct RenderResult {
  rm::FilmRegion film;
  std::shared_ptr<const rm::CompiledScene> scene;
  rm::RenderStats stats;
  std::string source;  // the scene's name, for the metadata
  int frame = -1;

  int width() const { return film.width(); }
  int height() const { return film.height(); }

  // The film as the EXR writer sees it: RGBA (linear colour times exposure, coverage), depth,
  // normal, steps, iterations, and with render.passes the passes.
  nb::dict arrays() const {
    const std::vector<rm::io::Channel> ch =
        rm::io::exrChannels(film, rm::displayOf(scene->settings), INFINITY);  // sky: +inf
    const size_t w = static_cast<size_t>(film.width()), h = static_cast<size_t>(film.height());
    const size_t n = w * h;
    std::vector<float> rgba(4 * n), normal(3 * n);
    for (size_t i = 0; i < n; ++i) {
      for (int c = 0; c < 4; ++c) rgba[4 * i + c] = ch[c].data[i];
      for (int c = 0; c < 3; ++c) normal[3 * i + c] = ch[5 + c].data[i];
    }
    nb::dict d;
    d["rgba"] = ownedArray(std::move(rgba), {h, w, 4});
    d["depth"] = ownedArray(std::vector<float>(ch[4].data), {h, w});
    d["normal"] = ownedArray(std::move(normal), {h, w, 3});
    d["steps"] = ownedArray(std::vector<float>(ch[8].data), {h, w});
    d["iterations"] = ownedArray(std::vector<float>(ch[9].data), {h, w});
    if (film.hasPasses()) {
      // The passes (render.passes), by their EXR layer names: light passes (H, W, 3), then AO,
      // material ID, trap (H, W) and world position (H, W, 3).
      size_t k = 10;
      auto vec3 = [&]() {
        std::vector<float> v(3 * n);
        for (size_t i = 0; i < n; ++i)
          for (int c = 0; c < 3; ++c) v[3 * i + c] = ch[k + c].data[i];
        k += 3;
        return ownedArray(std::move(v), {h, w, 3});
      };
      for (const char* name : rm::io::kLightPassNames) d[name] = vec3();
      d["ao"] = ownedArray(std::vector<float>(ch[k++].data), {h, w});
      d["material_id"] = ownedArray(std::vector<float>(ch[k++].data), {h, w});
      d["trap"] = ownedArray(std::vector<float>(ch[k++].data), {h, w});
      d["position"] = vec3();
    }
    return d;
  }

  rm::io::ImageOptions options(int bitDepth, bool alpha) const {
    if (bitDepth != 8 && bitDepth != 16)
      throw nb::value_error(("bit_depth must be 8 or 16, not " + std::to_string(bitDepth)).c_str());
    rm::io::ImageOptions o;
    o.display = rm::displayOf(scene->settings);
    o.bitDepth = bitDepth;
    o.alpha = alpha;
    return o;
  }

  // The samples of the PNG save() writes: uint8 or uint16, (H, W, 3 or 4).
  nb::object pngSamples(int bitDepth, bool alpha) const {
    std::vector<uint16_t> s = rm::io::pngSamples(film, options(bitDepth, alpha));
    const size_t h = static_cast<size_t>(film.height()), w = static_cast<size_t>(film.width());
    const size_t c = alpha ? 4 : 3;
    if (bitDepth == 16) return nb::cast(ownedArray(std::move(s), {h, w, c}));
    std::vector<uint8_t> b(s.begin(), s.end());
    return nb::cast(ownedArray(std::move(b), {h, w, c}));
  }

  void save(const std::string& path, int bitDepth, bool alpha) const {
    rm::io::ImageOptions o =
        rm::io::renderImageOptions(*scene, stats, source, frame, "raymarch (Python)");
    const rm::io::ImageOptions given = options(bitDepth, alpha);
    o.bitDepth = given.bitDepth;
    o.alpha = given.alpha;
    rm::io::checkImagePath(path);
    nb::gil_scoped_release release;
    rm::io::writeImage(path, film, o);
  }

  // The statistics as the command line's --stats-json writes them (json.loads in Python).
  std::string statsJson() const { return rm::io::statsJson(stats, *scene); }
};

// Renders job on `renderer` on a thread of its own while this thread, the GIL released, waits:
// every 50 ms it takes the GIL to report progress and to let Python see Ctrl-C (a pending
// KeyboardInterrupt cancels the render and is raised).
// Runs work(cancel, fraction) on a thread of its own while this one, without the GIL, waits:
// every 50 ms it lets Python handle signals (Ctrl-C raises the cancel flag, then
// KeyboardInterrupt) and calls progress(fraction) when given.
void runReleasingGil(
    const std::function<void(const std::atomic<bool>&, std::atomic<double>&)>& work,
    const nb::object& progress) {
  std::atomic<bool> cancel{false};
  std::atomic<double> fraction{0.0};
  std::mutex m;
  std::condition_variable cv;
  bool finished = false;
  std::exception_ptr failure;
  std::thread worker([&] {
    try {
      work(cancel, fraction);
    } catch (...) {
      failure = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(m);
    finished = true;
    cv.notify_all();
  });
  bool interrupted = false;
  for (;;) {
    {
      nb::gil_scoped_release release;
      std::unique_lock<std::mutex> lock(m);
      if (cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return finished; })) break;
    }
    if (interrupted) continue;
    if (PyErr_CheckSignals() != 0) {
      interrupted = true;
      cancel.store(true);
      continue;
    }
    if (!progress.is_none()) {
      try {
        progress(fraction.load());
      } catch (...) {  // the callback raised: stop the work, then raise it
        cancel.store(true);
        {
          nb::gil_scoped_release release;
          worker.join();
        }
        throw;
      }
    }
  }
  worker.join();
  if (interrupted) throw nb::python_error();  // the KeyboardInterrupt PyErr_CheckSignals set
  if (failure) std::rethrow_exception(failure);
  if (!progress.is_none()) progress(1.0);
}

rm::RenderStats renderReleasingGil(rm::Renderer& renderer, const rm::RenderJob& job,
                                   rm::FilmRegion& film, const rm::StillOptions& still,
                                   const nb::object& progress) {
  rm::RenderStats stats;
  runReleasingGil(
      [&](const std::atomic<bool>& cancel, std::atomic<double>& fraction) {
        rm::RenderControl control;
        control.cancel = &cancel;
        control.progress = [&](double f) { fraction.store(f); };
        stats = rm::renderStill(renderer, job, film, still, control).stats;
      },
      progress);
  return stats;
}

struct RenderRequest {
  std::optional<int> width, height, spp;
  std::optional<bool> progressive;  // rounds of samples; none: the engine's default
  std::string backend = "auto";
  int threads = 0;
};

std::unique_ptr<rm::Renderer> rendererFor(const std::string& name, int threads) {
  const std::optional<rm::Backend> b = rm::parseBackend(name);
  if (!b) {
    std::string names;
    for (const rm::BackendInfo& i : rm::backends())
      names += (names.empty() ? "" : ", ") + std::string(i.name);
    throw nb::value_error(
        ("unknown backend '" + name + "' (expected one of: " + names + ")").c_str());
  }
  if (threads < 0) throw nb::value_error("threads must be at least 0 (0: all cores)");
  const rm::Backend resolved = rm::resolveBackend(*b);
  const std::string why = rm::unavailableReason(resolved);
  if (!why.empty()) throw rm::BackendUnavailable(why);
  return rm::makeRenderer(resolved, threads);
}

// ---- A parsed scene ---------------------------------------------------------------------------

class SceneHandle {
 public:
  SceneHandle(std::string text, std::string file) : text_(std::move(text)), file_(std::move(file)) {
    scene_ = rm::parseScene(text_, file_);
    compiled_ = rm::compileScene(scene_);
  }

  int width() const { return scene_.settings.width; }
  int height() const { return scene_.settings.height; }
  int spp() const { return scene_.settings.spp; }
  int frames() const { return scene_.animation ? scene_.animation->frames : 0; }
  double fps() const { return scene_.animation ? scene_.animation->fps : 0.0; }

  // The compiled program's bytes: two scenes render alike when these are equal.
  nb::bytes programBytes() const {
    return nb::bytes(reinterpret_cast<const char*>(compiled_.get()), sizeof(rm::CompiledScene));
  }
  nb::bytes programBytesAt(int frame, const RenderRequest& r) {
    const auto c = compiledFor(frame, r);
    return nb::bytes(reinterpret_cast<const char*>(c.get()), sizeof(rm::CompiledScene));
  }

  RenderResult render(const RenderRequest& r, int frame, const nb::object& progress) {
    RenderResult out;
    out.scene = compiledFor(frame, r);
    out.source = file_;
    out.frame = frame;
    std::unique_ptr<rm::Renderer> renderer = rendererFor(r.backend, r.threads);
    rm::RenderJob job = rm::wholeImageJob(out.scene);
    if (frame >= 0) {
      job.frame = frame;
      job.time = frame / scene_.animation->fps;
    }
    out.film = rm::filmFor(job);
    rm::StillOptions still;
    still.progressive = r.progressive.value_or(rm::progressiveByDefault(*out.scene));
    out.stats = renderReleasingGil(*renderer, job, out.film, still, progress);
    return out;
  }

  nb::ndarray<nb::numpy, float> distance(
      nb::ndarray<const float, nb::shape<-1, 3>, nb::c_contig> points, bool packets,
      int threads) const {
    const size_t n = points.shape(0);
    std::vector<float> x(n), y(n), z(n), d(n);
    const float* p = points.data();
    for (size_t i = 0; i < n; ++i) x[i] = p[3 * i], y[i] = p[3 * i + 1], z[i] = p[3 * i + 2];
    {
      nb::gil_scoped_release release;
      if (packets)
        rm::distanceField(compiled_->program, x.data(), y.data(), z.data(), n, d.data(), threads);
      else
        rm::distanceFieldScalar(compiled_->program, x.data(), y.data(), z.data(), n, d.data());
    }
    return ownedArray(std::move(d), {n});
  }

  // The options of mesh() and save_mesh(): bounds (six numbers, or none: the scene's own), the
  // voxel (> 0) or else cells along the longest side.
  rm::mesh::MeshOptions meshOptions(const std::optional<std::vector<double>>& bounds, double voxel,
                                    int resolution, float level, float sharp, bool normals,
                                    bool colors, bool prune, int threads) const {
    rm::mesh::MeshOptions o;
    if (bounds) {
      if (bounds->size() != 6)
        throw nb::value_error("bounds: expected ((x0, y0, z0), (x1, y1, z1))");
      for (int i = 0; i < 3; ++i) o.bounds.lo[i] = (*bounds)[i], o.bounds.hi[i] = (*bounds)[i + 3];
    } else {
      rm::mesh::defaultBounds(scene_, o.bounds);  // at worst, the box the camera looks at
    }
    if (resolution < 2 && !(voxel > 0)) throw nb::value_error("resolution: expected at least 2");
    o.voxel = voxel > 0 ? voxel : rm::mesh::voxelFor(o.bounds, resolution);
    o.level = std::isnan(level) ? rm::mesh::defaultLevel(*compiled_, o.voxel) : level;
    if (!(sharp >= 0 && sharp <= 180))
      throw nb::value_error("sharp: expected degrees from 0 to 180");
    o.sharpAngle = sharp;
    o.normals = normals;
    o.colors = colors;
    o.prune = prune;
    if (threads < 0) throw nb::value_error("threads must be at least 0 (0: all cores)");
    o.threads = threads;
    return o;
  }

  static nb::dict meshStats(const rm::mesh::MeshStats& st) {
    nb::dict d;
    d["cells"] = std::vector<int>{st.cells[0], st.cells[1], st.cells[2]};
    d["origin"] = std::vector<double>{st.origin[0], st.origin[1], st.origin[2]};
    d["voxel"] = st.voxel;
    d["vertices"] = st.vertices;
    d["triangles"] = st.triangles;
    d["samples"] = st.samples;
    d["bricks"] = st.bricks;
    d["empty_bricks"] = st.emptyBricks;
    d["seconds"] = st.seconds;
    return d;
  }

  static rm::mesh::MeshStats meshWith(const rm::CompiledScene& scene, rm::mesh::MeshOptions o,
                                      rm::mesh::MeshSink& sink, const nb::object& progress) {
    rm::mesh::MeshStats st;
    try {
      runReleasingGil(
          [&](const std::atomic<bool>& cancel, std::atomic<double>& fraction) {
            o.cancel = &cancel;
            o.progress = [&](double f) { fraction.store(f); };
            st = rm::mesh::meshScene(scene, o, sink);
          },
          progress);
    } catch (const std::invalid_argument& e) {
      throw nb::value_error(e.what());
    }
    return st;
  }

  nb::dict mesh(const std::optional<std::vector<double>>& bounds, double voxel, int resolution,
                float level, float sharp, bool normals, bool colors, bool prune, int threads,
                const nb::object& progress) {
    rm::mesh::MemorySink sink;
    const rm::mesh::MeshStats st = meshWith(
        *compiled_,
        meshOptions(bounds, voxel, resolution, level, sharp, normals, colors, prune, threads), sink,
        progress);
    rm::mesh::Mesh& m = sink.mesh;
    const size_t n = m.vertexCount(), t = m.triangleCount();
    nb::dict d;
    d["vertices"] = ownedArray(std::move(m.positions), {n, 3});
    d["faces"] = ownedArray(std::move(m.triangles), {t, 3});
    if (normals) d["normals"] = ownedArray(std::move(m.normals), {n, 3});
    if (colors) d["colors"] = ownedArray(std::move(m.colors), {n, 3});
    d["stats"] = meshStats(st);
    return d;
  }

  nb::dict saveMesh(const std::string& path, const std::optional<std::vector<double>>& bounds,
                    double voxel, int resolution, float level, float sharp, bool normals,
                    bool colors, bool prune, int threads, const nb::object& progress) {
    const std::optional<rm::mesh::MeshFormat> f = rm::mesh::meshFormatOf(path);
    if (!f)
      throw nb::value_error(("'" + path +
                             "': the extension picks the format; use .stl, .ply, .obj, .glb or "
                             ".3mf")
                                .c_str());
    rm::mesh::MeshOptions o = meshOptions(bounds, voxel, resolution, level, sharp,
                                          normals && rm::mesh::formatHasNormals(*f),
                                          colors && rm::mesh::formatHasColors(*f), prune, threads);
    rm::mesh::MeshFileWriter writer(path, *f, o.normals, o.colors);
    const rm::mesh::MeshStats st = meshWith(*compiled_, o, writer, progress);
    if (st.triangles == 0)
      throw nb::value_error("the mesh is empty: no surface inside the bounds; nothing written");
    nb::dict d = meshStats(st);
    d["bytes"] = writer.finish();
    return d;
  }

 private:
  // The request as the command line's presets: through the parser, with its bounds and
  // messages (the origin names the keyword argument).
  rm::ScenePresets presets(const RenderRequest& r) const {
    rm::ScenePresets p;
    if (r.spp)
      p.user.push_back({"render.spp", std::to_string(*r.spp), "spp=" + std::to_string(*r.spp)});
    if (r.width) p.width = std::to_string(*r.width);
    if (r.height) p.height = std::to_string(*r.height);
    p.widthOrigin = "width=";
    p.heightOrigin = "height=";
    return p;
  }

  std::shared_ptr<const rm::CompiledScene> compiledFor(int frame, const RenderRequest& r) {
    const rm::SceneSource source{text_, file_, false};
    const rm::ScenePresets p = presets(r);
    if (frame < 0) return rm::compileScene(rm::readScene(source, p));
    if (!scene_.animation) throw nb::value_error("the scene has no animation section");
    if (frame >= scene_.animation->frames)
      throw nb::index_error(("frame " + std::to_string(frame) + " of a " +
                             std::to_string(scene_.animation->frames) + "-frame animation")
                                .c_str());
    rm::anim::Animator animator(scene_, [source, p](const std::vector<rm::SceneEdit>& edits) {
      return rm::readScene(source, p, edits);
    });
    return animator.compiledAt(frame);
  }

  std::string text_, file_;
  rm::Scene scene_;
  std::shared_ptr<const rm::CompiledScene> compiled_;
};

}  // namespace

NB_MODULE(_core, m) {
  m.doc() =
      "raymarch's engine: scene parsing, rendering, the distance field (see the raymarch package)";

  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const rm::SceneError& e) {
      if (!g_sceneError) {
        PyErr_SetString(PyExc_ValueError, e.what());
        return;
      }
      nb::object args = nb::make_tuple(e.what(), e.file(), e.line(), e.column());
      PyErr_SetObject(g_sceneError, args.ptr());
    } catch (const rm::BackendUnavailable& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    } catch (const rm::io::FileError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  m.def("_set_scene_error", [](nb::handle cls) {
    Py_XINCREF(cls.ptr());
    g_sceneError = cls.ptr();
  });
  m.def("shapes", &shapeList, "The shapes of the scene format, with their parameters.");
  m.def("yaml_tree", &yamlTree, "text"_a, "file"_a = "<string>",
        "A YAML text as nested dicts, lists and scalars.");
  m.def("backends", [] {
    nb::list l;
    for (const rm::BackendInfo& i : rm::backends())
      l.append(nb::make_tuple(i.name, i.description, rm::unavailableReason(i.backend)));
    return l;
  });
  m.attr("version") = RAYMARCH_VERSION;

  nb::class_<RenderRequest>(m, "RenderRequest")
      .def(nb::init<>())
      .def_rw("width", &RenderRequest::width)
      .def_rw("height", &RenderRequest::height)
      .def_rw("spp", &RenderRequest::spp)
      .def_rw("progressive", &RenderRequest::progressive)
      .def_rw("backend", &RenderRequest::backend)
      .def_rw("threads", &RenderRequest::threads);

  nb::class_<RenderResult>(m, "RenderResult")
      .def_prop_ro("width", &RenderResult::width)
      .def_prop_ro("height", &RenderResult::height)
      .def_prop_ro("frame", [](const RenderResult& r) { return r.frame; })
      .def("arrays", &RenderResult::arrays)
      .def("png_samples", &RenderResult::pngSamples, "bit_depth"_a = 8, "alpha"_a = false)
      .def("save", &RenderResult::save, "path"_a, "bit_depth"_a = 8, "alpha"_a = false)
      .def("stats_json", &RenderResult::statsJson);

  nb::class_<SceneHandle>(m, "SceneHandle")
      .def(nb::init<std::string, std::string>(), "text"_a, "file"_a = "<string>")
      .def_prop_ro("width", &SceneHandle::width)
      .def_prop_ro("height", &SceneHandle::height)
      .def_prop_ro("spp", &SceneHandle::spp)
      .def_prop_ro("frames", &SceneHandle::frames)
      .def_prop_ro("fps", &SceneHandle::fps)
      .def("program_bytes", &SceneHandle::programBytes)
      .def("program_bytes_at", &SceneHandle::programBytesAt, "frame"_a, "request"_a)
      .def("render", &SceneHandle::render, "request"_a, "frame"_a = -1, "progress"_a = nb::none())
      .def("distance", &SceneHandle::distance, "points"_a, "packets"_a = true, "threads"_a = 0)
      .def("mesh", &SceneHandle::mesh, "bounds"_a.none(), "voxel"_a, "resolution"_a, "level"_a,
           "sharp"_a, "normals"_a, "colors"_a, "prune"_a, "threads"_a, "progress"_a.none())
      .def("save_mesh", &SceneHandle::saveMesh, "path"_a, "bounds"_a.none(), "voxel"_a,
           "resolution"_a, "level"_a, "sharp"_a, "normals"_a, "colors"_a, "prune"_a, "threads"_a,
           "progress"_a.none());
}
