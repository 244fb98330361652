#define TINYGLTF_IMPLEMENTATION
#include "body/impl/gltf_io.h"

#include <sstream>

namespace mw {
namespace {

// Images stay as the encoded bytes of their buffer view; nothing here needs their pixels.
bool keep_image_bytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int, const unsigned char*,
                      int, void*) {
  image->as_is = true;
  return true;
}

std::string first_line(const std::string& text) {
  std::string line = text.substr(0, text.find('\n'));
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  return line;
}

}  // namespace

Result<tinygltf::Model> parse_glb(std::string_view bytes, std::string_view file_name) {
  const std::string name(file_name);
  if (bytes.size() < 20 || bytes.substr(0, 4) != "glTF") {
    return Error{name + ": not a binary glTF (.glb): it does not start with the 'glTF' header"};
  }
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(keep_image_bytes, nullptr);
  tinygltf::Model model;
  std::string error, warning;
  const bool ok =
      loader.LoadBinaryFromMemory(&model, &error, &warning, reinterpret_cast<const unsigned char*>(bytes.data()),
                                  static_cast<unsigned int>(bytes.size()));
  if (!ok) {
    return Error{name + ": not a readable binary glTF (truncated or damaged): " +
                 (error.empty() ? std::string("unknown error") : first_line(error))};
  }
  return model;
}

std::string write_glb(const tinygltf::Model& model) {
  tinygltf::TinyGLTF writer;
  std::ostringstream out;
  writer.WriteGltfSceneToStream(&model, out, false, true);
  return out.str();
}

int find_node(const tinygltf::Model& model, std::string_view name) {
  for (size_t n = 0; n < model.nodes.size(); ++n) {
    if (model.nodes[n].name == name) return static_cast<int>(n);
  }
  return -1;
}

}  // namespace mw
