// The GLB export writes the same bytes as the code it replaced (tinygltf building the whole buffer and writing the
// file through a stream; kept below as reference_export_glb), for every shipped body, on real takes.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <deque>
#include <initializer_list>

#include "body/glb_export.h"
#include "body/impl/gltf_io.h"
#include "body/retarget.h"
#include "body/standard_skeleton.h"
#include "common/test_data.h"
#include "motion/motion_file.h"

namespace mw {
namespace {

using Vec3 = Eigen::Vector3f;
using Quat = Eigen::Quaternionf;

// ---- The export as it was before the GLB was written in one pass (body/glb_export.cpp at f3d3c4c). ----

struct NodeRest {
  std::vector<int> parents;
  std::vector<int> order;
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

int add_accessor(tinygltf::Model& model, const std::vector<float>& floats, int type, int components,
                 std::vector<double> min = {}, std::vector<double> max = {}) {
  if (model.buffers.empty()) model.buffers.emplace_back();
  std::vector<unsigned char>& data = model.buffers[0].data;
  while (data.size() % 4 != 0) data.push_back(0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = data.size();
  view.byteLength = floats.size() * sizeof(float);
  const auto* bytes = reinterpret_cast<const unsigned char*>(floats.data());
  data.insert(data.end(), bytes, bytes + view.byteLength);
  model.bufferViews.push_back(view);
  tinygltf::Accessor accessor;
  accessor.bufferView = static_cast<int>(model.bufferViews.size()) - 1;
  accessor.byteOffset = 0;
  accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  accessor.type = type;
  accessor.count = floats.size() / components;
  accessor.minValues = std::move(min);
  accessor.maxValues = std::move(max);
  model.accessors.push_back(accessor);
  return static_cast<int>(model.accessors.size()) - 1;
}

std::vector<int> primary_children() {
  const Skeleton& standard = standard_skeleton();
  std::vector<int> child(standard.joints.size(), -1);
  for (int j = standard.joint_count() - 1; j >= 1; --j) {
    const int parent = standard.joints[j].parent;
    if (parent > 0) child[parent] = j;
  }
  return child;
}

float leg_length(const std::vector<Vec3>& positions, const std::vector<int>& index) {
  auto at = [&](StandardJoint joint) { return positions[index[index_of(joint)]]; };
  return (at(StandardJoint::LeftLeg) - at(StandardJoint::LeftUpLeg)).norm() +
         (at(StandardJoint::LeftFoot) - at(StandardJoint::LeftLeg)).norm();
}

std::string reference_export_glb(std::string_view body_glb, const Motion& motion, const std::string& animation_name) {
  const Skeleton& standard = standard_skeleton();
  auto parsed = parse_glb(body_glb, "body");
  EXPECT_TRUE(parsed.ok());
  tinygltf::Model model = std::move(parsed.value());
  std::vector<int> node_of(standard.joints.size(), -1);
  std::vector<int> standard_of(model.nodes.size(), -1);
  for (int j = 0; j < standard.joint_count(); ++j) {
    node_of[j] = find_node(model, standard.joints[j].name);
    standard_of[node_of[j]] = j;
  }
  const NodeRest rest = rest_of(model);
  const auto std_rest = standard_rest_positions();
  const auto child = primary_children();
  std::vector<Quat> body_correction(standard.joints.size(), Quat::Identity());
  for (int j = 1; j < standard.joint_count(); ++j) {
    if (child[j] < 0) continue;
    const Vec3 body_direction = rest.world_positions[node_of[child[j]]] - rest.world_positions[node_of[j]];
    const Vec3 std_direction = std_rest[child[j]] - std_rest[j];
    if (body_direction.norm() > 1e-6f && std_direction.norm() > 1e-6f) {
      body_correction[j] = Quat::FromTwoVectors(body_direction, std_direction);
    }
  }
  std::vector<Vec3> std_positions(std_rest.begin(), std_rest.end());
  std::vector<int> identity(standard.joints.size());
  for (size_t j = 0; j < identity.size(); ++j) identity[j] = static_cast<int>(j);
  const float root_scale = leg_length(rest.world_positions, node_of) / leg_length(std_positions, identity);
  const int frames = motion.frame_count;
  std::vector<float> times(frames);
  std::vector<std::vector<float>> rotations(standard.joints.size(), std::vector<float>(4 * size_t(frames)));
  std::vector<float> root_translations(3 * size_t(frames));
  std::vector<Quat> std_world(standard.joints.size());
  std::vector<Quat> body_world(model.nodes.size());
  const int hips_node = node_of[0];
  const int hips_parent = rest.parents[hips_node];
  for (int f = 0; f < frames; ++f) {
    times[f] = static_cast<float>(f / motion.frame_rate);
    for (int j = 0; j < standard.joint_count(); ++j) {
      const int parent = standard.joints[j].parent;
      const Quat local(motion.local_rotation(f, j));
      std_world[j] = parent < 0 ? local : std_world[parent] * local;
    }
    for (int n : rest.order) {
      const int parent = rest.parents[n];
      const Quat parent_world = parent < 0 ? Quat::Identity() : body_world[parent];
      const int j = standard_of[n];
      if (j < 0) {
        body_world[n] = parent_world * rest.local_rotations[n];
        continue;
      }
      body_world[n] = (std_world[j] * body_correction[j] * rest.world_rotations[n]).normalized();
      const Quat local = (parent_world.conjugate() * body_world[n]).normalized();
      float* out = &rotations[j][4 * size_t(f)];
      out[0] = local.x(), out[1] = local.y(), out[2] = local.z(), out[3] = local.w();
    }
    const Vec3 world = Vec3(motion.root_position(f)) * root_scale;
    const Vec3 local =
        hips_parent < 0
            ? world
            : Vec3(rest.world_rotations[hips_parent].conjugate() * (world - rest.world_positions[hips_parent]));
    for (int k = 0; k < 3; ++k) root_translations[3 * size_t(f) + k] = local[k];
  }
  tinygltf::Animation animation;
  animation.name = animation_name;
  const int input = add_accessor(model, times, TINYGLTF_TYPE_SCALAR, 1, {0.0}, {double(times.back())});
  auto add_channel = [&](int node, const char* path, int output) {
    tinygltf::AnimationSampler sampler;
    sampler.input = input;
    sampler.output = output;
    sampler.interpolation = "LINEAR";
    animation.samplers.push_back(sampler);
    tinygltf::AnimationChannel channel;
    channel.sampler = static_cast<int>(animation.samplers.size()) - 1;
    channel.target_node = node;
    channel.target_path = path;
    animation.channels.push_back(channel);
  };
  add_channel(hips_node, "translation", add_accessor(model, root_translations, TINYGLTF_TYPE_VEC3, 3));
  for (int j = 0; j < standard.joint_count(); ++j) {
    add_channel(node_of[j], "rotation", add_accessor(model, rotations[j], TINYGLTF_TYPE_VEC4, 4));
  }
  model.animations = {animation};
  model.asset.generator = "MotionWave (tinygltf)";
  return write_glb(model);
}

// ---- The comparison. ----

Motion retargeted(const std::string& relative) {
  auto parsed = read_skeleton_motion(testing::data_path(relative));
  EXPECT_TRUE(parsed.ok()) << relative;
  auto result = retarget_to_standard(parsed->skeleton, parsed->motion);
  EXPECT_TRUE(result.ok()) << relative;
  return std::move(result->motion);
}

// The first byte where the two differ, or -1.
long first_difference(const std::string& a, const std::string& b) {
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    if (a[i] != b[i]) return static_cast<long>(i);
  }
  return a.size() == b.size() ? -1 : static_cast<long>(std::min(a.size(), b.size()));
}

TEST(GlbExportBytes, SameBytesAsTheWholeModelWriterForEveryBody) {
  const Motion walk = retargeted("bvh/cmu131/131_03.bvh");
  Motion one_frame = walk;
  one_frame.frame_count = 1;
  one_frame.local_rotations.resize(4 * size_t(walk.joint_count));
  one_frame.root_positions.resize(3);
  for (const char* file : {"female_mh_cmu31_tpose.glb", "mascot_procedural_cmu31_tpose.glb",
                           "skeleton_opensim_cmu31_tpose.glb", "stickfigure_cmu31_tpose.glb"}) {
    const std::string body = testing::read_data_file(std::string("bodies/") + file);
    auto prepared = GlbBody::parse(body, file);
    ASSERT_TRUE(prepared.ok()) << prepared.error().message;
    for (const Motion* motion : std::initializer_list<const Motion*>{&walk, &one_frame}) {
      GlbExportOptions options;
      options.animation_name = "take 3";
      auto written = export_glb(*prepared, *motion, options);
      ASSERT_TRUE(written.ok()) << written.error().message;
      const std::string reference = reference_export_glb(body, *motion, options.animation_name);
      EXPECT_EQ(written->size(), reference.size()) << file << ", " << motion->frame_count << " frames";
      EXPECT_EQ(first_difference(*written, reference), -1) << file << ", " << motion->frame_count << " frames";
      // The one-call form (parse and export) writes the same.
      auto direct = export_glb(body, file, *motion, options);
      ASSERT_TRUE(direct.ok());
      EXPECT_TRUE(*direct == *written) << file;
    }
  }
}

TEST(GlbExportBytes, APreparedBodyServesManyExportsAndChecksTheMotion) {
  const std::string body = testing::read_data_file("bodies/stickfigure_cmu31_tpose.glb");
  auto prepared = GlbBody::parse(body, "stick");
  ASSERT_TRUE(prepared.ok());
  EXPECT_GT(prepared->body_buffer_bytes(), 0u);
  const Motion walk = retargeted("bvh/cmu131/131_03.bvh");
  auto first = export_glb(*prepared, walk);
  auto second = export_glb(*prepared, walk);
  ASSERT_TRUE(first.ok() && second.ok());
  EXPECT_TRUE(*first == *second);
  Motion wrong = walk;
  wrong.joint_count = 3;
  auto refused = export_glb(*prepared, wrong);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("not on the standard skeleton"), std::string::npos);
  auto not_glb = GlbBody::parse("not a body", "nothing.glb");
  ASSERT_FALSE(not_glb.ok());
  EXPECT_NE(not_glb.error().message.find("nothing.glb"), std::string::npos);
}

}  // namespace
}  // namespace mw
