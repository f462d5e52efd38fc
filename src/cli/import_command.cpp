#include "cli/import_command.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/exit_codes.h"
#include "import/fract_import.h"
#include "io/atomic_file.h"
#include "scene/scene.h"

namespace rm::cli {

namespace {

constexpr const char* kStrictHelp =
    "Refuse a Mandelbulber file with settings the import leaves out or approximates (each is "
    "named) instead of printing them";

}  // namespace

void reportImportNotes(const Scene& scene, bool strict) {
  if (scene.importNotes.empty()) return;
  if (strict)
    throw SceneError(
        scene.file, 0, 0,
        "--strict: " + std::to_string(scene.importNotes.size()) +
            " settings are left out or approximated; the first: " + scene.importNotes.front());
  static bool printed = false;
  if (printed) return;
  printed = true;
  for (const std::string& n : scene.importNotes) std::fprintf(stderr, "note: %s\n", n.c_str());
}

CLI::App* ImportCommand::add(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "import",
      "Turn a Mandelbulber 2 settings file (.fract) into a raymarch scene file; render and "
      "validate open .fract files directly too");
  cmd->add_option("file", input_, "The Mandelbulber settings file")->required();
  cmd->add_option("-o,--output", output_,
                  "The scene file to write (YAML); '-' (the default) writes to standard output");
  cmd->add_flag("--strict", strict_, kStrictHelp);
  return cmd;
}

int ImportCommand::run() {
  std::ifstream in(input_, std::ios::binary);
  if (!in) throw SceneError(input_, 0, 0, "cannot open the settings file");
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  fract::FractImport im;
  try {
    im = fract::importFract(text, input_);
  } catch (const fract::FractError& e) {
    throw SceneError(input_, e.line(), e.column(), e.message());
  }
  // The scene must read as raymarch reads it: the same checks as render.
  const Scene scene = parseScene(text, input_);
  compileScene(scene);
  reportImportNotes(scene, strict_);
  std::string out = im.yaml;
  const std::vector<std::string> notes = fract::noteLines(im, input_);
  if (!notes.empty()) {
    std::string head = "# What the import left out or approximated:\n";
    for (const std::string& n : notes) head += "#   " + n + "\n";
    out = head + out;
  }
  if (output_ == "-") {
    std::fwrite(out.data(), 1, out.size(), stdout);
    return kExitOk;
  }
  std::error_code ec;
  if (std::filesystem::equivalent(input_, output_, ec))
    throw UsageError("import: the output '" + output_ + "' is the settings file itself");
  io::writeTextFile(output_, out);
  std::fprintf(stderr, "raymarch import: wrote %s\n", output_.c_str());
  return kExitOk;
}

}  // namespace rm::cli
