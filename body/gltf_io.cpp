#define TINYGLTF_IMPLEMENTATION
#include "body/impl/gltf_io.h"

#include <cstdint>
#include <cstring>
#include <sstream>
#include <vector>

#include "motion/text_scan.h"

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

// The node graph must be a forest: children inside the file, no node the child of two, and no cycle (a node its
// own child, or its own ancestor), which every walk from the roots down or from a joint up would follow forever.
Status check_node_tree(const tinygltf::Model& model, const std::string& file_name) {
  const size_t count = model.nodes.size();
  auto node_name = [&](size_t n) {
    const std::string& name = model.nodes[n].name;
    return "node " + std::to_string(n) + (name.empty() ? std::string() : " '" + name.substr(0, 60) + "'");
  };
  std::vector<int> parents(count, -1);
  for (size_t n = 0; n < count; ++n) {
    for (int child : model.nodes[n].children) {
      if (child < 0 || size_t(child) >= count) {
        return Error{file_name + ": " + node_name(n) + " has child " + std::to_string(child) +
                     ", which is not a node of the file"};
      }
      if (size_t(child) == n) return Error{file_name + ": " + node_name(n) + " is its own child (a cycle)"};
      if (parents[child] >= 0) {
        return Error{file_name + ": " + node_name(size_t(child)) + " is a child of both " +
                     node_name(size_t(parents[child])) + " and " + node_name(n) + "; glTF nodes form a tree"};
      }
      parents[child] = static_cast<int>(n);
    }
  }
  // With one parent each, a cycle is a walk up that comes back to where it started: each node is walked once.
  std::vector<size_t> walked(count, 0);  // 0: not yet; else the start of the walk that reached it
  for (size_t start = 0; start < count; ++start) {
    for (size_t n = start; walked[n] == 0;) {
      walked[n] = start + 1;
      if (parents[n] < 0) break;
      n = size_t(parents[n]);
      if (walked[n] == start + 1) return Error{file_name + ": " + node_name(n) + " is its own ancestor (a cycle)"};
    }
  }
  return {};
}

}  // namespace

Result<tinygltf::Model> parse_glb(std::string_view bytes, std::string_view file_name) {
  const std::string name(file_name);
  if (bytes.size() < 20 || bytes.substr(0, 4) != "glTF") {
    return Error{name + ": not a binary glTF (.glb): it does not start with the 'glTF' header"};
  }
  // tinygltf copies "extras" recursively: JSON nested too deep is refused before it is parsed (motion/text_scan.h).
  uint32_t json_length = 0;
  std::memcpy(&json_length, bytes.data() + 12, 4);
  if (bytes.substr(16, 4) == "JSON" && 20 + size_t(json_length) <= bytes.size()) {
    if (Status shallow = check_json_depth(bytes.substr(20, json_length), name + " (JSON chunk)"); !shallow) {
      return shallow.error();
    }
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
  if (Status tree = check_node_tree(model, name); !tree) return tree.error();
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
