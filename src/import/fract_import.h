// Mandelbulber 2 settings files (.fract) as raymarch scenes: the importer behind `raymarch
// import`, and the front end the scene reader uses when it is given a .fract file (so that
// render, validate, Python and the explorer open them the same way). What a file sets that the
// scene cannot reproduce is reported, one note a key; nothing is dropped silently.
#pragma once

#include <string>
#include <vector>

#include "import/fract_file.h"

namespace rm::fract {

struct ImportNote {
  int line = 0;     // in the .fract file (0: the file as a whole)
  std::string key;  // the Mandelbulber key it is about
  std::string what;
  bool ignored = false;  // left out (else: approximated)
};

struct FractImport {
  std::string yaml;              // the scene, as scene-file text
  std::vector<int> sourceLines;  // for each line of yaml (from 0), the .fract line (0: none)
  std::vector<ImportNote> notes;
  std::vector<std::string> unused;  // keys set that do not change a still picture (UI, files)
};

// Whether a scene file is a Mandelbulber file: by its name (.fract) or its first line.
bool isFractFile(const std::string& path, const std::string& text);

// Throws FractError (with the .fract file's line and column).
FractImport importFract(const std::string& text, const std::string& file);

// For readers that keep a scene's text (the explorer): a Mandelbulber file's text becomes its
// imported scene text and its name NAME.yaml (so that saving never writes over the .fract); any
// other text is left alone. Returns whether it converted. Throws FractError.
bool toSceneText(std::string& text, std::string& name);

// The notes as lines for a terminal: "FILE:LINE: KEY: what".
std::vector<std::string> noteLines(const FractImport& im, const std::string& file);

}  // namespace rm::fract
