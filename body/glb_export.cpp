#include "body/glb_export.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <deque>
#include <nlohmann/json.hpp>
#include <optional>

#include "body/impl/gltf_io.h"
#include "body/standard_skeleton.h"

namespace mw {
namespace {

using Vec3 = Eigen::Vector3f;
using Quat = Eigen::Quaternionf;

// The rest transform of every node, and the order in which parents precede children.
struct NodeRest {
  std::vector<int> parents;
  std::vector<int> order;  // breadth-first from the scene roots
  std::vector<Quat> local_rotations;
  std::vector<Vec3> local_translations;
  std::vector<Quat> world_rotations;
  std::vector<Vec3> world_positions;
};

NodeRest rest_of(const tinygltf::Model& model) {
  const size_t count = model.nodes.size();
  NodeRest rest;
  rest.parents.assign(count, -1);
  for (size_t n = 0; n < count; ++n) {
    for (int child : model.nodes[n].children) rest.parents[child] = static_cast<int>(n);
  }
  rest.local_rotations.resize(count, Quat::Identity());
  rest.local_translations.resize(count, Vec3::Zero());
  for (size_t n = 0; n < count; ++n) {
    const tinygltf::Node& node = model.nodes[n];
    if (node.rotation.size() == 4) {
      rest.local_rotations[n] =
          Quat(float(node.rotation[3]), float(node.rotation[0]), float(node.rotation[1]), float(node.rotation[2]))
              .normalized();
    }
    if (node.translation.size() == 3) {
      rest.local_translations[n] =
          Vec3(float(node.translation[0]), float(node.translation[1]), float(node.translation[2]));
    }
  }
  std::deque<int> queue;
  for (size_t n = 0; n < count; ++n) {
    if (rest.parents[n] < 0) queue.push_back(static_cast<int>(n));
  }
  while (!queue.empty()) {
    const int n = queue.front();
    queue.pop_front();
    rest.order.push_back(n);
    for (int child : model.nodes[n].children) queue.push_back(child);
  }
  rest.world_rotations.resize(count, Quat::Identity());
  rest.world_positions.resize(count, Vec3::Zero());
  for (int n : rest.order) {
    const int parent = rest.parents[n];
    const Quat parent_rotation = parent < 0 ? Quat::Identity() : rest.world_rotations[parent];
    const Vec3 parent_position = parent < 0 ? Vec3::Zero() : rest.world_positions[parent];
    rest.world_rotations[n] = parent_rotation * rest.local_rotations[n];
    rest.world_positions[n] = parent_position + parent_rotation * rest.local_translations[n];
  }
  return rest;
}

// A buffer view of buffer 0 at `byte_offset` and an accessor of `count` floats of `type` over it; returns the
// accessor's index. The samples themselves are written into the GLB's binary chunk by export_glb.
int add_accessor(tinygltf::Model& model, size_t byte_offset, size_t count, int type, int components,
                 std::vector<double> min = {}, std::vector<double> max = {}) {
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = byte_offset;
  view.byteLength = count * components * sizeof(float);
  model.bufferViews.push_back(view);
  tinygltf::Accessor accessor;
  accessor.bufferView = static_cast<int>(model.bufferViews.size()) - 1;
  accessor.byteOffset = 0;
  accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  accessor.type = type;
  accessor.count = count;
  accessor.minValues = std::move(min);
  accessor.maxValues = std::move(max);
  model.accessors.push_back(accessor);
  return static_cast<int>(model.accessors.size()) - 1;
}

void put_u32(std::string& out, size_t at, uint32_t value) {
  const unsigned char bytes[4] = {static_cast<unsigned char>(value), static_cast<unsigned char>(value >> 8),
                                  static_cast<unsigned char>(value >> 16), static_cast<unsigned char>(value >> 24)};
  std::memcpy(out.data() + at, bytes, 4);
}

size_t round_up4(size_t n) { return (n + 3) / 4 * 4; }

// The first child of each standard joint (Hips excluded): the bone whose direction the body must follow.
std::vector<int> primary_children() {
  const Skeleton& standard = standard_skeleton();
  std::vector<int> child(standard.joints.size(), -1);
  for (int j = standard.joint_count() - 1; j >= 1; --j) {
    const int parent = standard.joints[j].parent;
    if (parent > 0) child[parent] = j;  // the loop runs backwards, so the first child is written last
  }
  return child;
}

float leg_length(const std::vector<Vec3>& positions, const std::vector<int>& index) {
  auto at = [&](StandardJoint joint) { return positions[index[index_of(joint)]]; };
  return (at(StandardJoint::LeftLeg) - at(StandardJoint::LeftUpLeg)).norm() +
         (at(StandardJoint::LeftFoot) - at(StandardJoint::LeftLeg)).norm();
}

std::optional<Error> motion_error(const Motion& motion) {
  if (motion.joint_count != standard_skeleton().joint_count()) {
    return Error{"export to glTF: the motion is not on the standard skeleton (retarget it first)"};
  }
  if (motion.frame_count < 1 || motion.frame_rate <= 0.0) {
    return Error{"export to glTF: the motion has no frames or no frame rate"};
  }
  return std::nullopt;
}

}  // namespace

struct GlbBody::Prepared {
  tinygltf::Model model;              // the body, its buffer 0 emptied (the bytes are in `buffer`)
  std::vector<unsigned char> buffer;  // the body's buffer 0
  std::vector<int> node_of;           // body node per standard joint
  std::vector<int> standard_of;       // standard joint per body node, or -1
  NodeRest rest;
  std::vector<Quat> body_correction;  // per standard joint, the body's rest bone direction onto the standard one
  float root_scale = 1.0f;
  int hips_node = -1, hips_parent = -1;
};

Result<GlbBody> GlbBody::parse(std::string_view body_glb, std::string_view body_name) {
  auto parsed = parse_glb(body_glb, body_name);
  if (!parsed.ok()) return parsed.error();
  auto prepared = std::make_shared<Prepared>();
  Prepared& p = *prepared;
  p.model = std::move(parsed.value());
  tinygltf::Model& model = p.model;
  const Skeleton& standard = standard_skeleton();

  p.node_of.assign(standard.joints.size(), -1);
  p.standard_of.assign(model.nodes.size(), -1);
  for (int j = 0; j < standard.joint_count(); ++j) {
    p.node_of[j] = find_node(model, standard.joints[j].name);
    if (p.node_of[j] < 0) {
      return Error{std::string(body_name) + ": the body has no joint node " + standard.joints[j].name};
    }
    p.standard_of[p.node_of[j]] = j;
  }
  p.rest = rest_of(model);
  const NodeRest& rest = p.rest;

  // Per standard joint, the turn from the body's rest bone direction onto the standard one, in world space.
  const auto std_rest = standard_rest_positions();
  const auto child = primary_children();
  p.body_correction.assign(standard.joints.size(), Quat::Identity());
  for (int j = 1; j < standard.joint_count(); ++j) {
    if (child[j] < 0) continue;
    const Vec3 body_direction = rest.world_positions[p.node_of[child[j]]] - rest.world_positions[p.node_of[j]];
    const Vec3 std_direction = std_rest[child[j]] - std_rest[j];
    if (body_direction.norm() > 1e-6f && std_direction.norm() > 1e-6f) {
      p.body_correction[j] = Quat::FromTwoVectors(body_direction, std_direction);
    }
  }
  std::vector<Vec3> std_positions(std_rest.begin(), std_rest.end());
  std::vector<int> identity(standard.joints.size());
  for (size_t j = 0; j < identity.size(); ++j) identity[j] = static_cast<int>(j);
  p.root_scale = leg_length(rest.world_positions, p.node_of) / leg_length(std_positions, identity);
  p.hips_node = p.node_of[0];
  p.hips_parent = rest.parents[p.hips_node];

  // The animation goes into buffer 0 (made when the body has none), after the body's own bytes.
  if (model.buffers.empty()) model.buffers.emplace_back();
  p.buffer = std::move(model.buffers[0].data);
  model.buffers[0].data.clear();
  return GlbBody(std::move(prepared));
}

size_t GlbBody::body_buffer_bytes() const { return prepared_->buffer.size(); }

namespace {

// Where the animation's samples go in the binary chunk: after the body's buffer and zeros to a 4-byte boundary,
// the frame times, the Hips translations [frames x 3], then each standard joint's rotations [frames x 4]
// (x, y, z, w).
struct BinLayout {
  size_t times_at;
  size_t root_at;
  size_t rotations_at;
  size_t bin_bytes;
  int frames;

  BinLayout(size_t body_bytes, int frame_count, int joints)
      : times_at(round_up4(body_bytes)),
        root_at(times_at + sizeof(float) * size_t(frame_count)),
        rotations_at(root_at + 3 * sizeof(float) * size_t(frame_count)),
        bin_bytes(rotations_at + 4 * sizeof(float) * size_t(frame_count) * size_t(joints)),
        frames(frame_count) {}
  size_t rotation_at(int j) const { return rotations_at + 4 * sizeof(float) * size_t(frames) * size_t(j); }
};

// One figure's channels into `animation`: its key times (first_time ... last_time), the Hips translation and every
// standard joint's rotation, on the body's nodes numbered from `node_base`, their samples where `layout` puts them.
void add_figure_channels(tinygltf::Model& model, tinygltf::Animation& animation, const GlbBody::Prepared& p,
                         int node_base, const BinLayout& layout, double first_time, double last_time) {
  const int frames = layout.frames;
  const int joints = standard_skeleton().joint_count();
  const int input = add_accessor(model, layout.times_at, frames, TINYGLTF_TYPE_SCALAR, 1, {first_time}, {last_time});
  auto add_channel = [&](int node, const char* path, int output) {
    tinygltf::AnimationSampler sampler;
    sampler.input = input;
    sampler.output = output;
    sampler.interpolation = "LINEAR";
    animation.samplers.push_back(sampler);
    tinygltf::AnimationChannel channel;
    channel.sampler = static_cast<int>(animation.samplers.size()) - 1;
    channel.target_node = node_base + node;
    channel.target_path = path;
    animation.channels.push_back(channel);
  };
  add_channel(p.hips_node, "translation", add_accessor(model, layout.root_at, frames, TINYGLTF_TYPE_VEC3, 3));
  for (int j = 0; j < joints; ++j) {
    add_channel(p.node_of[j], "rotation", add_accessor(model, layout.rotation_at(j), frames, TINYGLTF_TYPE_VEC4, 4));
  }
}

// The JSON chunk as tinygltf writes `model` with `animation`, buffer 0 `bin_bytes` long, padded with spaces to 4
// bytes.
std::string model_json(tinygltf::Model& model, const tinygltf::Animation& animation, size_t bin_bytes,
                       const GlbExportOptions& options) {
  model.animations = {animation};
  model.asset.generator = "MotionWave (tinygltf)";
  // tinygltf writes buffer 0's byteLength from its data, which stays empty here: the length is set in the JSON.
  const std::string json_only = write_glb(model);
  uint32_t json_length = 0;
  std::memcpy(&json_length, json_only.data() + 12, 4);
  nlohmann::json document = nlohmann::json::parse(json_only.substr(20, json_length));
  document["buffers"][0]["byteLength"] = bin_bytes;
  if (!options.motion_copyright.empty()) document["asset"]["copyright"] = options.motion_copyright;
  if (!options.motion_credit_json.empty()) {
    nlohmann::json& extras = document["asset"]["extras"];
    if (!extras.is_null() && !extras.is_object()) extras = nlohmann::json{{"body", extras}};
    extras["motion"] = nlohmann::json::parse(options.motion_credit_json, nullptr, false);
  }
  std::string json = document.dump();
  json.resize(round_up4(json.size()), ' ');
  return json;
}

// The JSON chunk, as tinygltf writes it for the model with its animation, padded with spaces to 4 bytes.
std::string animation_json(const GlbBody::Prepared& p, const Motion& motion, const GlbExportOptions& options,
                           const BinLayout& layout) {
  tinygltf::Model model = p.model;
  tinygltf::Animation animation;
  animation.name = options.animation_name;
  const float last_time = static_cast<float>((motion.frame_count - 1) / motion.frame_rate);
  add_figure_channels(model, animation, p, 0, layout, 0.0, double(last_time));
  return model_json(model, animation, layout.bin_bytes, options);
}

// The GLB: header, JSON chunk, BIN chunk (little-endian lengths, as glTF 2.0 defines them), the BIN chunk holding
// the body's buffer and zeros for the samples.
std::string glb_container(const std::string& json, const std::vector<unsigned char>& body_buffer,
                          const BinLayout& layout) {
  const size_t bin_chunk_at = 12 + 8 + json.size();
  std::string out(bin_chunk_at + 8 + layout.bin_bytes, '\0');
  std::memcpy(out.data(), "glTF", 4);
  put_u32(out, 4, 2);
  put_u32(out, 8, static_cast<uint32_t>(out.size()));
  put_u32(out, 12, static_cast<uint32_t>(json.size()));
  put_u32(out, 16, 0x4E4F534Au);  // "JSON"
  std::memcpy(out.data() + 20, json.data(), json.size());
  put_u32(out, bin_chunk_at, static_cast<uint32_t>(layout.bin_bytes));
  put_u32(out, bin_chunk_at + 4, 0x004E4942u);  // "BIN\0"
  char* bin = out.data() + bin_chunk_at + 8;
  if (!body_buffer.empty()) std::memcpy(bin, body_buffer.data(), body_buffer.size());
  return out;
}

// Frame f's samples into the binary chunk `bin`: its time, each standard joint's rotation as the body's local one
// and the Hips translation. std_world and body_world are work space, per standard joint and per body node.
void write_frame(char* bin, const BinLayout& layout, const GlbBody::Prepared& p, const Motion& motion, int f,
                 std::vector<Quat>& std_world, std::vector<Quat>& body_world, double offset_s = 0.0) {
  const Skeleton& standard = standard_skeleton();
  const NodeRest& rest = p.rest;
  const int joints = standard.joint_count();
  const float time = static_cast<float>(offset_s + f / motion.frame_rate);
  std::memcpy(bin + layout.times_at + sizeof(float) * size_t(f), &time, sizeof(float));
  for (int j = 0; j < joints; ++j) {
    const int parent = standard.joints[j].parent;
    const Quat local(motion.local_rotation(f, j));
    std_world[j] = parent < 0 ? local : std_world[parent] * local;
  }
  for (int n : rest.order) {
    const int parent = rest.parents[n];
    const Quat parent_world = parent < 0 ? Quat::Identity() : body_world[parent];
    const int j = p.standard_of[n];
    if (j < 0) {
      body_world[n] = parent_world * rest.local_rotations[n];
      continue;
    }
    body_world[n] = (std_world[j] * p.body_correction[j] * rest.world_rotations[n]).normalized();
    const Quat local = (parent_world.conjugate() * body_world[n]).normalized();
    const float xyzw[4] = {local.x(), local.y(), local.z(), local.w()};
    std::memcpy(bin + layout.rotation_at(j) + 4 * sizeof(float) * size_t(f), xyzw, sizeof(xyzw));
  }
  const Vec3 world = Vec3(motion.root_position(f)) * p.root_scale;
  const Vec3 local =
      p.hips_parent < 0
          ? world
          : Vec3(rest.world_rotations[p.hips_parent].conjugate() * (world - rest.world_positions[p.hips_parent]));
  const float xyz[3] = {local[0], local[1], local[2]};
  std::memcpy(bin + layout.root_at + 3 * sizeof(float) * size_t(f), xyz, sizeof(xyz));
}

}  // namespace

Result<std::string> export_glb(const GlbBody& body, const Motion& motion, const GlbExportOptions& options) {
  if (auto error = motion_error(motion)) return *error;
  const GlbBody::Prepared& p = body.prepared();
  const Skeleton& standard = standard_skeleton();
  const BinLayout layout(p.buffer.size(), motion.frame_count, standard.joint_count());
  const std::string json = animation_json(p, motion, options, layout);
  std::string out = glb_container(json, p.buffer, layout);
  char* bin = out.data() + (out.size() - layout.bin_bytes);  // the BIN chunk's bytes end the GLB
  std::vector<Quat> std_world(standard.joints.size());
  std::vector<Quat> body_world(p.model.nodes.size());
  for (int f = 0; f < motion.frame_count; ++f) write_frame(bin, layout, p, motion, f, std_world, body_world);
  return out;
}

namespace {

// The nodes the body's scene shows (its default scene's, else the first's, else every node without a parent).
std::vector<int> scene_roots(const tinygltf::Model& model, const NodeRest& rest) {
  if (!model.scenes.empty()) {
    const size_t scene = model.defaultScene >= 0 ? size_t(model.defaultScene) : 0;
    if (scene < model.scenes.size()) return model.scenes[scene].nodes;
  }
  std::vector<int> roots;
  for (size_t n = 0; n < rest.parents.size(); ++n) {
    if (rest.parents[n] < 0) roots.push_back(static_cast<int>(n));
  }
  return roots;
}

// The body's nodes and skins once per figure (figure k's node n is k * N + n, its skin s is k * S + s; meshes,
// accessors and materials are shared), each figure's joints under a root node named as it is, and one scene of those
// roots, each followed by its figure's skinned mesh nodes.
void repeat_body(tinygltf::Model& model, const NodeRest& rest, const std::vector<GlbFigure>& figures) {
  const int node_count = static_cast<int>(model.nodes.size());
  const int skin_count = static_cast<int>(model.skins.size());
  const std::vector<int> roots = scene_roots(model, rest);
  const std::vector<tinygltf::Node> nodes = model.nodes;
  const std::vector<tinygltf::Skin> skins = model.skins;
  for (int k = 1; k < static_cast<int>(figures.size()); ++k) {
    for (tinygltf::Node node : nodes) {
      for (int& child : node.children) child += k * node_count;
      if (node.skin >= 0) node.skin += k * skin_count;
      model.nodes.push_back(std::move(node));
    }
    for (tinygltf::Skin skin : skins) {
      for (int& joint : skin.joints) joint += k * node_count;
      if (skin.skeleton >= 0) skin.skeleton += k * node_count;
      model.skins.push_back(std::move(skin));
    }
  }
  tinygltf::Scene scene;
  scene.name = "performance";
  for (int k = 0; k < static_cast<int>(figures.size()); ++k) {
    tinygltf::Node root;
    root.name = figures[k].name;
    std::vector<int> skinned;  // a skinned mesh stays a root of the scene, as glTF advises (its parents do not move it)
    for (const int n : roots) (nodes[n].skin >= 0 ? skinned : root.children).push_back(k * node_count + n);
    model.nodes.push_back(std::move(root));
    scene.nodes.push_back(static_cast<int>(model.nodes.size()) - 1);
    scene.nodes.insert(scene.nodes.end(), skinned.begin(), skinned.end());
  }
  model.scenes = {scene};
  model.defaultScene = 0;
}

std::optional<Error> figures_error(const std::vector<GlbFigure>& figures) {
  if (figures.empty()) return Error{"export to glTF: no figures to export"};
  for (size_t k = 0; k < figures.size(); ++k) {
    const std::string which = "export to glTF: figure " + std::to_string(k + 1) + " (" + figures[k].name + "): ";
    if (figures[k].standard_motion == nullptr) return Error{which + "no motion"};
    if (auto error = motion_error(*figures[k].standard_motion)) return with_context(which, *error);
    if (!std::isfinite(figures[k].offset_s) || figures[k].offset_s < 0.0) {
      return Error{which + "its offset is not a time from the start (0 s or later)", ErrorKind::Invalid};
    }
  }
  return std::nullopt;
}

}  // namespace

Result<std::string> export_glb_figures(const GlbBody& body, const std::vector<GlbFigure>& figures,
                                       const GlbExportOptions& options) {
  if (auto error = figures_error(figures)) return *error;
  const GlbBody::Prepared& p = body.prepared();
  const int joints = standard_skeleton().joint_count();
  std::vector<BinLayout> layouts;  // each figure's samples after the previous figure's
  for (const GlbFigure& figure : figures) {
    const size_t after = layouts.empty() ? p.buffer.size() : layouts.back().bin_bytes;
    layouts.emplace_back(after, figure.standard_motion->frame_count, joints);
  }
  tinygltf::Model model = p.model;
  const int node_count = static_cast<int>(model.nodes.size());
  repeat_body(model, p.rest, figures);
  tinygltf::Animation animation;
  animation.name = options.animation_name;
  for (size_t k = 0; k < figures.size(); ++k) {
    const Motion& motion = *figures[k].standard_motion;
    const float first = static_cast<float>(figures[k].offset_s);
    const float last = static_cast<float>(figures[k].offset_s + (motion.frame_count - 1) / motion.frame_rate);
    add_figure_channels(model, animation, p, static_cast<int>(k) * node_count, layouts[k], first, last);
  }
  const std::string json = model_json(model, animation, layouts.back().bin_bytes, options);
  std::string out = glb_container(json, p.buffer, layouts.back());
  char* bin = out.data() + (out.size() - layouts.back().bin_bytes);
  std::vector<Quat> std_world(static_cast<size_t>(joints));
  std::vector<Quat> body_world(p.model.nodes.size());
  for (size_t k = 0; k < figures.size(); ++k) {
    const Motion& motion = *figures[k].standard_motion;
    for (int f = 0; f < motion.frame_count; ++f) {
      write_frame(bin, layouts[k], p, motion, f, std_world, body_world, figures[k].offset_s);
    }
  }
  return out;
}

Result<std::string> export_glb(std::string_view body_glb, std::string_view body_name, const Motion& motion,
                               const GlbExportOptions& options) {
  if (auto error = motion_error(motion)) return *error;
  auto body = GlbBody::parse(body_glb, body_name);
  if (!body) return body.error();
  return export_glb(*body, motion, options);
}

}  // namespace mw
