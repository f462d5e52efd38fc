#include "cli/mesh_command.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "cli/exit_codes.h"
#include "cli/progress.h"
#include "cli/render_args.h"
#include "cli/resources.h"
#include "cli/signals.h"
#include "io/atomic_file.h"
#include "mesh/mesh_bounds.h"
#include "mesh/mesh_files.h"

namespace rm::cli {

namespace {

mesh::Bounds parseBounds(const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stod(part, &used));
      if (used != part.size()) v.clear(), v.resize(7);
    } catch (const std::exception&) {
      v.resize(7);
    }
  }
  mesh::Bounds b;
  bool ok = v.size() == 6;
  for (int i = 0; ok && i < 3; ++i) {
    b.lo[i] = v[i], b.hi[i] = v[i + 3];
    ok = std::isfinite(b.lo[i]) && std::isfinite(b.hi[i]) && b.hi[i] > b.lo[i];
  }
  if (!ok)
    throw UsageError("--bounds " + text +
                     ": expected six numbers, the box's lowest and highest corners: "
                     "x0,y0,z0,x1,y1,z1, each maximum above its minimum");
  return b;
}

ProgressMode progressModeOf(const std::string& p, bool quiet) {
  if (quiet || p == "none") return ProgressMode::None;
  if (p == "bar") return ProgressMode::Bar;
  if (p == "json") return ProgressMode::Json;
  if (p == "plain") return ProgressMode::Plain;
  return ProgressMode::Auto;
}

}  // namespace

MeshCommand::MeshCommand() : scene_(std::make_unique<RenderArgs>()) {}
MeshCommand::~MeshCommand() = default;

CLI::App* MeshCommand::add(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "mesh",
      "Write the scene's surface as a triangle mesh (STL, PLY, OBJ, glTF .glb or 3MF): closed, "
      "welded, with normals, for 3D printing and other programs");
  cmd->add_option("scene", scene_->scene,
                  "The scene file (YAML, or a Mandelbulber .fract file; '-': standard input); "
                  "none: the default scene");
  cmd->add_option("-o,--output", output_,
                  "The mesh file; its extension picks the format: .stl, .ply, .obj, .glb, .3mf")
      ->required();
  cmd->add_option("-r,--resolution", resolution_, "Grid cells along the longest side of the bounds")
      ->check(CLI::Range(2, 1 << 19))
      ->capture_default_str();
  cmd->add_option("--voxel", voxel_, "The grid's spacing in scene units, instead of --resolution")
      ->type_name("SIZE");
  cmd->add_option("--bounds", bounds_,
                  "The box meshed, x0,y0,z0,x1,y1,z1; the solid is cut by it and closed where it "
                  "is cut (default: the box around the scene's bounded objects)")
      ->type_name("BOX");
  levelOption_ = cmd->add_option(
      "--level", level_,
      "Mesh where the distance is this (above 0: a thicker solid, e.g. to make a fractal's thin "
      "parts printable; default: 0, or half a voxel for a scene with a fractal, whose estimate "
      "is often not signed inside)");
  cmd->add_option("--sharp", sharp_,
                  "Keep sharp edges and corners (of CSG parts): where the surface turns by more "
                  "than this many degrees within a cell, a vertex on the edge itself (e.g. 30; "
                  "default 0: plain marching cubes)")
      ->check(CLI::Range(0.0f, 180.0f))
      ->type_name("DEGREES");
  cmd->add_flag("--colors", colors_,
                "Vertex colours from the materials and their orbit-trap colouring (PLY, OBJ, "
                "glTF)");
  cmd->add_flag("--no-normals", noNormals_, "Leave the vertex normals out (PLY, OBJ, glTF)");
  cmd->add_option("--set", scene_->set, "Change a scene value: --set KEY=VALUE (as for render)")
      ->type_name("KEY=VALUE");
  cmd->add_flag("--strict", scene_->strict,
                "Refuse a Mandelbulber file with settings the import leaves out or approximates");
  cmd->add_option("-t,--threads", threads_, "Threads (0: all)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--max-memory", maxMemory_,
                  "Stop instead of holding more memory than this (e.g. 2G; default: what the "
                  "system has available)")
      ->type_name("SIZE");
  cmd->add_flag("--dense", dense_,
                "Sample every grid point, skipping no empty region (slower; the same mesh)");
  cmd->add_option("--progress", progress_, "Progress on stderr: auto, bar, json, plain, none")
      ->check(CLI::IsMember({"auto", "bar", "json", "plain", "none"}))
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", quiet_, "No progress bar or summary (errors are still printed)");
  return cmd;
}

int MeshCommand::run() {
  const std::optional<mesh::MeshFormat> format = mesh::meshFormatOf(output_);
  if (!format)
    throw UsageError("-o " + output_ +
                     ": the mesh's extension picks its format; use .stl, .ply, .obj, .glb or .3mf");
  if (!scene_->scene.empty() && scene_->scene != "-") {
    std::error_code ec;
    if (std::filesystem::equivalent(scene_->scene, output_, ec))
      throw UsageError("mesh: the output '" + output_ + "' is the scene file itself");
  }
  io::checkWritable(output_);
  installEarlySignalHandlers();
  const Scene scene = readScene(*scene_);
  const auto compiled = compileScene(scene);
  mesh::MeshOptions o;
  if (!bounds_.empty()) {
    o.bounds = parseBounds(bounds_);
  } else if (mesh::defaultBounds(scene, o.bounds) == mesh::BoundsFrom::View && !quiet_) {
    std::fprintf(stderr,
                 "note: nothing in the scene is bounded; meshing the box the camera looks at, "
                 "%g,%g,%g to %g,%g,%g (--bounds to choose another)\n",
                 o.bounds.lo[0], o.bounds.lo[1], o.bounds.lo[2], o.bounds.hi[0], o.bounds.hi[1],
                 o.bounds.hi[2]);
  }
  if (!voxel_.empty()) {
    try {
      size_t used = 0;
      o.voxel = std::stod(voxel_, &used);
      if (used != voxel_.size()) o.voxel = 0;
    } catch (const std::exception&) {
      o.voxel = 0;
    }
    if (!(o.voxel > 0) || !std::isfinite(o.voxel))
      throw UsageError("--voxel " + voxel_ + ": expected a size above 0 in scene units");
  } else {
    o.voxel = mesh::voxelFor(o.bounds, resolution_);
  }
  o.level = levelOption_->count() ? level_ : mesh::defaultLevel(*compiled, o.voxel);
  o.sharpAngle = sharp_;
  o.prune = !dense_;
  o.normals = !noNormals_ && mesh::formatHasNormals(*format);
  o.colors = colors_ && mesh::formatHasColors(*format);
  o.threads = threads_;
  std::optional<uint64_t> limit = availableMemory();
  if (!maxMemory_.empty()) {
    limit = parseSize(maxMemory_);
    if (!limit)
      throw UsageError("--max-memory " + maxMemory_ + ": expected a size such as 2G or 512M");
  }
  o.maxMemory = limit.value_or(0);
  if (o.maxMemory && mesh::workspaceBytes(threads_) > o.maxMemory)
    return std::fprintf(stderr,
                        "raymarch: meshing needs at least %s of memory (its threads' workspaces), "
                        "but %s %s; use fewer threads (--threads)\n",
                        formatBytes(mesh::workspaceBytes(threads_)).c_str(),
                        formatBytes(*limit).c_str(),
                        maxMemory_.empty() ? "are available" : "is the --max-memory limit"),
           kExitResources;
  int cells[3];
  try {
    mesh::gridCells(o, cells);
    if ((o.bounds.hi[0] - o.bounds.lo[0]) / o.voxel > (1 << 20) - 4 ||
        (o.bounds.hi[1] - o.bounds.lo[1]) / o.voxel > (1 << 20) - 4 ||
        (o.bounds.hi[2] - o.bounds.lo[2]) / o.voxel > (1 << 20) - 4)
      throw UsageError("--voxel: the grid would have more than a million cells on a side");
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("mesh: ") + e.what());
  }

  installSignalHandlers();
  o.cancel = &interruptFlag();
  Progress progress(progressModeOf(progress_, quiet_), int64_t(cells[0]) * cells[1] * cells[2], 0);
  o.progress = [&](double f) { progress.update(f); };
  mesh::MeshFileWriter writer(output_, *format, o.normals, o.colors, o.cancel);
  mesh::MeshStats st;
  uint64_t bytes = 0;
  try {
    st = mesh::meshScene(*compiled, o, writer);
    progress.finish();
    if (st.triangles == 0) {
      std::fprintf(stderr,
                   "raymarch: the mesh is empty: no surface inside the bounds (%g,%g,%g to "
                   "%g,%g,%g); nothing written\n",
                   o.bounds.lo[0], o.bounds.lo[1], o.bounds.lo[2], o.bounds.hi[0], o.bounds.hi[1],
                   o.bounds.hi[2]);
      return kExitSceneError;
    }
    bytes = writer.finish();
  } catch (const mesh::Cancelled&) {
    progress.finish();
    std::fprintf(stderr, "raymarch: interrupted; nothing written\n");
    return interruptedStatus();
  } catch (const io::Interrupted&) {
    std::fprintf(stderr, "raymarch: interrupted; nothing written\n");
    return interruptedStatus();
  } catch (const mesh::MemoryLimit& e) {
    progress.finish();
    std::fprintf(stderr,
                 "raymarch: meshing stopped: %s, above half of %s %s; give a larger --voxel "
                 "(or a smaller --resolution)%s; nothing written\n",
                 e.what(), formatBytes(o.maxMemory).c_str(),
                 maxMemory_.empty() ? "available" : "(--max-memory)",
                 *format == mesh::MeshFormat::ThreeMf ? ", or a format written as it is made "
                                                        "(STL, PLY, OBJ, glTF)"
                                                      : "");
    return kExitResources;
  }
  if (!quiet_)
    std::fprintf(stderr,
                 "raymarch mesh: wrote %s (%s): %llu triangles, %llu vertices, %s; grid %d x %d x "
                 "%d, %.1f s\n",
                 output_.c_str(), mesh::meshFormatName(*format),
                 static_cast<unsigned long long>(st.triangles),
                 static_cast<unsigned long long>(st.vertices), formatBytes(bytes).c_str(),
                 st.cells[0], st.cells[1], st.cells[2], st.seconds);
  return kExitOk;
}

}  // namespace rm::cli
