#include "body/body_model.h"

#include "body/impl/gltf_io.h"
#include "body/standard_skeleton.h"

namespace mw {
namespace {

// Each node's parent index, -1 for scene roots.
std::vector<int> node_parents(const tinygltf::Model& model) {
  std::vector<int> parents(model.nodes.size(), -1);
  for (size_t n = 0; n < model.nodes.size(); ++n) {
    for (int child : model.nodes[n].children) {
      if (child >= 0 && size_t(child) < parents.size()) parents[child] = static_cast<int>(n);
    }
  }
  return parents;
}

}  // namespace

Result<BodyCheck> check_body_glb(std::string_view glb, std::string_view file_name) {
  const std::string name(file_name);
  auto model = parse_glb(glb, file_name);
  if (!model.ok()) return model.error();
  if (model->skins.empty()) return Error{name + ": the glTF has no skin, so it cannot be posed by a motion"};
  const tinygltf::Skin& skin = model->skins[0];
  BodyCheck check;
  for (int joint : skin.joints) {
    if (joint < 0 || size_t(joint) >= model->nodes.size()) {
      return Error{name + ": skin joint " + std::to_string(joint) + " is not a node of the file"};
    }
    check.joint_names.push_back(model->nodes[joint].name);
  }
  std::string missing;
  for (std::string_view wanted : standard_joint_names()) {
    bool found = false;
    for (const std::string& joint : check.joint_names) found = found || joint == wanted;
    if (!found) missing += (missing.empty() ? "" : ", ") + std::string(wanted);
  }
  if (!missing.empty()) {
    return Error{name + ": the skin lacks the standard joints " + missing +
                 " (a body's skin must carry the standard skeleton's joint names)"};
  }
  // Every standard joint must hang under its standard parent (through other joints if need be).
  const auto parents = node_parents(*model);
  const Skeleton& standard = standard_skeleton();
  for (int j = 1; j < standard.joint_count(); ++j) {
    const std::string& wanted_parent = standard.joints[standard.joints[j].parent].name;
    int node = parents[find_node(*model, standard.joints[j].name)];
    while (node >= 0 && model->nodes[node].name != wanted_parent) node = parents[node];
    if (node < 0) {
      return Error{name + ": joint " + standard.joints[j].name + " is not below " + wanted_parent +
                   " as the standard skeleton has it"};
    }
  }
  for (const tinygltf::Node& node : model->nodes) {
    if (node.skin < 0 || node.mesh < 0 || size_t(node.mesh) >= model->meshes.size()) continue;
    for (const tinygltf::Primitive& primitive : model->meshes[node.mesh].primitives) {
      const auto position = primitive.attributes.find("POSITION");
      if (position != primitive.attributes.end() && size_t(position->second) < model->accessors.size()) {
        check.vertex_count += static_cast<int>(model->accessors[position->second].count);
      }
    }
  }
  return check;
}

}  // namespace mw
