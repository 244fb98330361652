// tinygltf, configured for body models: no image decoding (textures stay the bytes the file holds). Include only
// from .cpp files; the implementation is compiled once, in gltf_io.cpp.
#pragma once

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

#include <string>
#include <string_view>

#include "motion/result.h"

namespace mw {

// Parses a binary glTF held in memory; the error names `file_name` and says what is wrong, on one line.
Result<tinygltf::Model> parse_glb(std::string_view bytes, std::string_view file_name);

// A binary glTF of `model`.
std::string write_glb(const tinygltf::Model& model);

// Index of the node with this name, or -1.
int find_node(const tinygltf::Model& model, std::string_view name);

}  // namespace mw
