// The page's files (view/web/), built into the binary by view/embed_assets.cmake: the server serves these and
// never reads a file from disk.
#pragma once

#include <span>
#include <string_view>

namespace mw::view {

struct EmbeddedFile {
  std::string_view path;   // "/index.html", "/vendor/three/build/three.module.js"
  std::string_view bytes;  // the file's exact content
};

// Every embedded file, in the order view/CMakeLists.txt lists them.
std::span<const EmbeddedFile> embedded_files();

}  // namespace mw::view
