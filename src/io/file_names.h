// Small helpers on file names, shared by the readers and writers of src/io.
#pragma once

#include <cctype>
#include <filesystem>
#include <string>

namespace rm::io {

// The name's extension with its dot, lower case ("" when none): ".png" for "Sky.PNG".
inline std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace rm::io
