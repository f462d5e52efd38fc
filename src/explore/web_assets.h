// The explorer page's files (src/explore/web), compiled into the program by CMake
// (cmake/embed_web.cmake), so that the page needs nothing from the network or the disk.
#pragma once

#include <cstddef>
#include <string>

namespace rm::explore {

struct WebAsset {
  const char* name;  // as in the URL: "index.html", "explorer.js"
  const char* type;  // its Content-Type
  const unsigned char* data;
  size_t size;
};

// nullptr when there is no file of that name.
const WebAsset* findWebAsset(const std::string& name);

}  // namespace rm::explore
