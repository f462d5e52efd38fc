// `raymarch render`'s options, group by group, in the order --help lists them.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "cli/exit_codes.h"
#include "cli/render_args.h"
#include "cli/render_command.h"
#include "io/render_report.h"
#include "sdf/features.h"

namespace rm::cli {
namespace {

// The scene file and the output image.
void addSceneAndOutput(CLI::App* cmd, RenderArgs& a) {
  cmd->add_option("scene", a.scene,
                  "Scene file (YAML); '-' reads standard input; omitted: the built-in Mandelbulb")
      ->type_name("PATH");
  cmd->add_option("-o,--output", a.output,
                  "Output image: NAME.png, NAME.exr (float, with depth, normal, steps and "
                  "iteration channels and metadata) or '-' (PNG to standard output)")
      ->type_name("PATH")
      ->capture_default_str();
}

// --frames and its outputs, and how a render under mpirun is shared and resumed.
void addAnimation(CLI::App* cmd, RenderArgs& a) {
  cmd->add_option("--frames", a.frames,
                  "Render the scene's animation: frames 0-99, 0-99:5 (every 5th), 1,5,10-20 or "
                  "all; -o then takes a pattern such as frames/bulb_%04d.png. Frames whose file "
                  "exists are skipped, so an interrupted sequence resumes (see --overwrite). "
                  "chunk:K: one chunk of K frames, for a Slurm job array (see --chunk)")
      ->type_name("SPEC")
      ->check([](const std::string& s) {
        return s.empty() ? std::string("expected frames, e.g. 0-99, 0-99:5, 1,5,9 or all")
                         : std::string();
      });
  cmd->add_option("--chunk", a.chunk,
                  "With --frames chunk:K: render chunk I, frames I*K to I*K+K-1 (default: I is "
                  "the Slurm array task's SLURM_ARRAY_TASK_ID)")
      ->type_name("I");
  cmd->add_flag("--resume", a.resume,
                "Under mpirun: finish an interrupted still from its checkpoint (OUTPUT.ckpt, "
                "written as tasks finish), rendering only the tasks it lacks");
  cmd->add_option(
         "--distribute", a.distribute,
         "Under mpirun, a sequence's frames: frames (each rank renders and writes whole "
         "frames, dealt as ranks become free), tiles (every frame across all the "
         "ranks), or auto: frames, the last few (fewer than the ranks) each across all the "
         "ranks")
      ->check(CLI::IsMember({"auto", "frames", "tiles"}))
      ->capture_default_str();
  cmd->add_flag("--no-checkpoint", a.noCheckpoint,
                "Under mpirun: keep no checkpoint of a still (a little faster; a killed job "
                "starts over)");
  cmd->add_flag("--overwrite", a.overwrite,
                "With --frames: render every frame again, also those whose file exists");
  cmd->add_option("--video", a.video,
                  "With --frames: also encode the frames (PNG) into a video, FILE.mp4, .webm or "
                  ".gif, at the animation's fps (needs ffmpeg)")
      ->type_name("FILE");
  cmd->add_option("--contact-sheet", a.contactSheet,
                  "With --frames: also write a PNG of thumbnails of every Nth frame (at most 16; "
                  "--contact-every N). --frames with --preview and -o without a frame number "
                  "writes only the sheet, at preview quality")
      ->type_name("FILE");
  cmd->add_option("--contact-every", a.contactEvery,
                  "Contact sheet: every Nth frame (default: at most 16 thumbnails)")
      ->type_name("N")
      ->check(CLI::Range(1, 1000000).description(""));
}

// Scene values: --set, the image size and the shorthands of --set.
void addSceneValues(CLI::App* cmd, RenderArgs& a) {
  cmd->add_option("--set", a.set,
                  "Change a scene value, KEY=VALUE, by its path in the scene file: camera.fov=30, "
                  "object.mandelbulb.power=9, lights[0].intensity=2, camera.position=[0,-3,1]. "
                  "Repeatable; read by the same rules as the file")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);  // one KEY=VALUE each: CLI11 would split a value starting '['
  cmd->add_option("--width", a.width,
                  "Image width in pixels (render.width); alone, the height follows the scene's "
                  "aspect ratio")
      ->type_name("N");
  cmd->add_option("--height", a.height,
                  "Image height in pixels (render.height); alone, the width follows the aspect")
      ->type_name("N");
  cmd->add_option(
         "--scale", a.scale,
         "Multiply the image size by this (after --width/--height), e.g. 0.25 for a preview; "
         "from 0.0001 to 64")
      ->type_name("FACTOR")
      ->check(CLI::Range(1e-4, 64.0).description(""));
  for (size_t i = 0; i < std::size(kShorthands); ++i)
    cmd->add_option(kShorthands[i].option, a.shorthand[i],
                    std::string(kShorthands[i].help) + " (" + kShorthands[i].key + ")")
        ->type_name(kShorthands[i].type);
  cmd->add_flag("--strict", a.strict,
                "Mandelbulber files (.fract): fail on settings the import leaves out or "
                "approximates, instead of printing them");
  cmd->add_flag("--preview", a.preview,
                "Quick look: half the scene's width and height (unless a size is given) and 1 "
                "sample per pixel, with "
                "the full render's surface threshold, so that it shows the same structures");
  cmd->add_flag("--reference", a.reference,
                "Reference mode: every optimisation that approximates off (bounds, polynomial, "
                "relaxation, tetra-normals, shadow-exit, prepass: central-difference normals, "
                "plain sphere tracing), the picture the fast default is measured against; slower");
}

// The threads and the renderer.
void addBackend(CLI::App* cmd, RenderArgs& a) {
  cmd->add_option("--threads", a.threads, "Worker threads; 0 (the default): all cores")
      ->type_name("N")
      ->check(CLI::Range(0, 1024).description(""));
  std::vector<std::string> backendNames;
  for (const BackendInfo& b : backends()) backendNames.push_back(b.name);
  cmd->add_option("--backend", a.backend,
                  "Renderer: auto (the GPU where there is one, else cpu), cpu, cuda, hybrid (CPU "
                  "and GPU together), ...; 'raymarch info' says what each is and which can run "
                  "here")
      ->check(CLI::IsMember(backendNames))
      ->capture_default_str();
}

// What the image holds: bit depth, passes, alpha; and the optimisations switched off.
void addImageAndQuality(CLI::App* cmd, RenderArgs& a) {
  cmd->add_option("--bit-depth", a.bitDepth, "PNG bits per channel: 8 or 16")
      ->check(CLI::IsMember({8, 16}))
      ->capture_default_str();
  cmd->add_flag("--passes", a.passes,
                "Also render the passes for compositing (render.passes: diffuse, specular, ...) "
                "as layers of an EXR output");
  cmd->add_flag("--half", a.half,
                "EXR: colour channels (R, G, B, A and the light passes) as 16-bit floats, half "
                "the size; depth, normals and the other data stay 32-bit");
  cmd->add_option("--depth-sky", a.depthSky,
                  "EXR: the Z of pixels where no surface was hit: a depth in scene units (the "
                  "default 1e10, as Blender writes) or inf")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            if (v == "inf") return "";
            char* end = nullptr;
            const float d = std::strtof(v.c_str(), &end);
            if (end == v.c_str() || *end != '\0' || !std::isfinite(d) || d <= 0.0f)
              return "expected a positive depth such as 1e10, or inf; got '" + v + "'";
            return "";
          },
          ""))
      ->type_name("DEPTH|inf")
      ->capture_default_str();
  cmd->add_flag("--alpha", a.alpha,
                "Transparency: the sky is left out (rendered black); PNG gets an alpha channel "
                "(the fraction of each pixel's samples that hit a surface) and straight colour, "
                "EXR premultiplied colour");
  std::vector<std::string> featureNames;
  for (const auto& f : kFeatureNames) featureNames.push_back(f.name);
  featureNames.push_back(kDisableSimd);
  cmd->add_option("--disable", a.disable,
                  "Switch optimisations off, to measure them: comma-separated, from " +
                      io::featureList(kFeatureAll) +
                      "; simd: render one pixel at a time (the cpu-scalar backend)")
      ->delimiter(',')
      ->check(CLI::IsMember(featureNames));
}

// How the image is split into tasks and how the GPU launches them.
void addParallelism(CLI::App* cmd, RenderArgs& a) {
  cmd->add_option("--decompose", a.decompose,
                  "How the image is split into tasks: uniform (a --grid x --grid grid), "
                  "recursive (split where a sampled cost estimate says the work is), dynamic "
                  "(small tiles from a queue), guided (tiles, most expensive estimate first), or "
                  "auto: dynamic on "
                  "the CPU, uniform for --gpu-schedule streams, dynamic for persistent, guided "
                  "for hybrid")
      ->check(CLI::IsMember({"auto", "uniform", "recursive", "dynamic", "guided"}))
      ->capture_default_str();
  cmd->add_option("--grid", a.grid, "Uniform decomposition: N x N sub-domains")
      ->type_name("N")
      ->check(CLI::Range(1, 256).description(""))
      ->capture_default_str();
  cmd->add_option("--gpu-schedule", a.gpuSchedule,
                  "How the GPU renderer launches its work: streams (one launch per "
                  "sub-domain on --gpu-streams streams), "
                  "persistent (resident warps taking 8x4-pixel items from a global counter), "
                  "whole (one launch over the image)")
      ->check(CLI::IsMember({"streams", "persistent", "whole"}))
      ->capture_default_str();
  cmd->add_option("--gpu-streams", a.gpuStreams, "Streams of the streams schedule")
      ->type_name("N")
      ->check(CLI::Range(1, 64).description(""))
      ->capture_default_str();
  cmd->add_option("--device", a.device, "The CUDA device to render on (see raymarch info)")
      ->type_name("N")
      ->check(CLI::Range(0, 63).description(""))
      ->capture_default_str();
  cmd->add_option("--split", a.split, "Recursive decomposition: split into 2 or 4")
      ->check(CLI::IsMember({2, 4}))
      ->capture_default_str();
  cmd->add_option("--tile", a.tile, "Tile edge in pixels for the dynamic and guided strategies")
      ->type_name("N")
      ->check(CLI::Range(1, 4096).description(""))
      ->capture_default_str();
}

// Pictures and tables of the decomposition, progress, statistics, exit status and memory.
void addDiagnostics(CLI::App* cmd, RenderArgs& a) {
  cmd->add_option("--show-splits", a.showSplits,
                  "Also write the image with the task borders drawn over it (PNG)")
      ->type_name("PATH");
  cmd->add_option("--tile-times", a.tileTimes,
                  "Write each task's rectangle, estimate, time, start, end and worker (CSV)")
      ->type_name("PATH");
  cmd->add_option("--timeline", a.timeline, "Write a timeline of the workers' tasks (PNG)")
      ->type_name("PATH");
  cmd->add_option("--progress", a.progress,
                  "Progress: bar, json (one JSON line per update: fraction, elapsed, eta, "
                  "pixels_per_second, samples), none, or auto (a bar on a terminal), on stderr; "
                  "or plain, 'Progress: N%' lines for render farms, on stdout (on stderr when the "
                  "image or statistics go there)")
      ->check(CLI::IsMember({"auto", "bar", "json", "plain", "none"}))
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", a.quiet, "No progress bar or messages (errors are still printed)");
  cmd->add_flag("--stats", a.stats,
                "Print render time, pixels/s, rays, estimator evaluations and steps per pixel");
  cmd->add_option("--stats-json", a.statsJson,
                  "Write the statistics as JSON to this file ('-': standard output)")
      ->type_name("PATH");
  cmd->add_flag("--allow-non-finite", a.allowNonFinite,
                "Exit with 0 even if some samples were not finite (they are drawn black either "
                "way; without this flag the exit status is 4)");
  cmd->add_option("--max-memory", a.maxMemory,
                  "Refuse renders that need more memory than this (e.g. 8G, 512M; default: what "
                  "the system has available)")
      ->type_name("SIZE");
}

}  // namespace

bool RenderArgs::given(const char* option) const { return app && app->count(option) > 0; }

CLI::App* ValidateCommand::add(CLI::App& parent) {
  CLI::App* cmd = parent.add_subcommand("validate", "Check scene files without rendering");
  cmd->add_option("scenes", files_, "Scene files ('-': standard input)")
      ->type_name("FILE")
      ->required();
  cmd->add_option("--set", set_, "Change a scene value first, as render --set does")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);  // one KEY=VALUE each: CLI11 would split a value starting '['
  cmd->add_flag("--strict", strict_,
                "Mandelbulber files: fail on settings the import leaves out or approximates");
  cmd->footer(kExitCodesHelp);
  return cmd;
}

CLI::App* RenderCommand::add(CLI::App& parent) {
  RenderArgs& a = *args_;
  CLI::App* cmd = parent.add_subcommand(
      "render",
      "Render a scene file (or the built-in default) to a PNG or OpenEXR image, or its animation "
      "(--frames) to numbered images and a video");
  a.app = cmd;
  // The order of these is the order --help lists the groups in.
  cmd->option_defaults()->group("Scene and output");
  addSceneAndOutput(cmd, a);
  cmd->option_defaults()->group("Size and quality");
  addSceneValues(cmd, a);
  cmd->option_defaults()->group("Image contents");
  addImageAndQuality(cmd, a);
  cmd->option_defaults()->group("Animation");
  addAnimation(cmd, a);
  cmd->option_defaults()->group("Backends and parallelism");
  addBackend(cmd, a);
  addParallelism(cmd, a);
  cmd->option_defaults()->group("Diagnostics");
  addDiagnostics(cmd, a);
  // Value types in words: NAME for a choice of words, N for a choice of numbers.
  for (CLI::Option* o : cmd->get_options()) {
    const std::string t = o->get_type_name();
    if (t.rfind("TEXT:{", 0) == 0) o->type_name("NAME");
    if (t.rfind("INT:{", 0) == 0) o->type_name("N");
  }
  cmd->footer(std::string("Options that set scene values (--width, --spp, ...) are shorthands of "
                          "--set and follow the scene file's rules (docs/scene-format.md).\n") +
              kExitCodesHelp);
  return cmd;
}

}  // namespace rm::cli
