#include "body/glb_export.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>

#include "body/body_model.h"
#include "body/impl/gltf_io.h"
#include "body/retarget.h"
#include "body/standard_skeleton.h"
#include "common/test_data.h"
#include "db/shipped_bodies.h"
#include "motion/kinematics.h"
#include "motion/motion_file.h"

namespace mw {
namespace {

namespace fs = std::filesystem;
using Vec3 = Eigen::Vector3f;
using Quat = Eigen::Quaternionf;

std::string body_bytes(const std::string& file) { return mw::testing::read_data_file("bodies/" + file); }

// The four bodies data/bodies/bodies.json lists.
std::vector<ShippedBody> shipped_bodies() {
  auto bodies = read_shipped_bodies(std::filesystem::path(MW_DATA_DIR) / "bodies");
  EXPECT_TRUE(bodies.ok()) << bodies.error().message;
  if (!bodies) return {};
  EXPECT_EQ(bodies->size(), 4u);
  return std::move(*bodies);
}

Motion retargeted_take(const std::string& relative) {
  auto parsed = read_skeleton_motion(mw::testing::data_path(relative));
  EXPECT_TRUE(parsed.ok());
  auto result = retarget_to_standard(parsed->skeleton, parsed->motion);
  EXPECT_TRUE(result.ok());
  return std::move(result->motion);
}

const float* accessor_floats(const tinygltf::Model& model, int accessor_index) {
  const tinygltf::Accessor& accessor = model.accessors[accessor_index];
  const tinygltf::BufferView& view = model.bufferViews[accessor.bufferView];
  return reinterpret_cast<const float*>(model.buffers[view.buffer].data.data() + view.byteOffset + accessor.byteOffset);
}

// World positions of every node at keyframe `frame` of animation 0, read from the file's own data.
std::vector<Vec3> node_world_positions(const tinygltf::Model& model, int frame) {
  const size_t count = model.nodes.size();
  std::vector<Quat> local_rotations(count, Quat::Identity());
  std::vector<Vec3> local_translations(count, Vec3::Zero());
  for (size_t n = 0; n < count; ++n) {
    const auto& node = model.nodes[n];
    if (node.translation.size() == 3) {
      local_translations[n] = Vec3(float(node.translation[0]), float(node.translation[1]), float(node.translation[2]));
    }
    if (node.rotation.size() == 4) {
      local_rotations[n] =
          Quat(float(node.rotation[3]), float(node.rotation[0]), float(node.rotation[1]), float(node.rotation[2]));
    }
  }
  const tinygltf::Animation& animation = model.animations.at(0);
  for (const auto& channel : animation.channels) {
    const float* out = accessor_floats(model, animation.samplers[channel.sampler].output);
    if (channel.target_path == "rotation") {
      const float* q = out + 4 * frame;
      local_rotations[channel.target_node] = Quat(q[3], q[0], q[1], q[2]);
    } else if (channel.target_path == "translation") {
      const float* t = out + 3 * frame;
      local_translations[channel.target_node] = Vec3(t[0], t[1], t[2]);
    }
  }
  std::vector<int> parents(count, -1);
  for (size_t n = 0; n < count; ++n) {
    for (int child : model.nodes[n].children) parents[child] = int(n);
  }
  std::vector<Vec3> positions(count);
  std::vector<Quat> rotations(count);
  std::vector<bool> done(count, false);
  std::function<void(int)> solve = [&](int n) {
    if (done[n]) return;
    const int parent = parents[n];
    if (parent >= 0) solve(parent);
    const Quat pr = parent < 0 ? Quat::Identity() : rotations[parent];
    const Vec3 pp = parent < 0 ? Vec3::Zero() : positions[parent];
    rotations[n] = pr * local_rotations[n];
    positions[n] = pp + pr * local_translations[n];
    done[n] = true;
  };
  for (size_t n = 0; n < count; ++n) solve(int(n));
  return positions;
}

// Reads the exported GLB back and compares joint world positions with the retargeted motion's forward kinematics.
double max_position_error_m(const std::string& glb, const Motion& motion) {
  auto model = parse_glb(glb, "exported.glb");
  EXPECT_TRUE(model.ok()) << (model.ok() ? "" : model.error().message);
  if (!model.ok()) return 1e9;
  const auto expected = global_positions(standard_skeleton(), motion);
  double worst = 0.0;
  for (int f = 0; f < motion.frame_count; f += std::max(1, motion.frame_count / 7)) {
    const auto positions = node_world_positions(*model, f);
    for (int j = 0; j < kStandardJointCount; ++j) {
      const int node = find_node(*model, standard_skeleton().joints[j].name);
      const Vec3 want(&expected[3 * (size_t(f) * kStandardJointCount + j)]);
      worst = std::max(worst, double((positions[node] - want).norm()));
    }
  }
  return worst;
}

TEST(GlbExport, AnimationMatchesTheRetargetedMotionOnEveryShippedBody) {
  const Motion motion = retargeted_take("bvh/cmu131/131_03.bvh");
  for (const ShippedBody& body : shipped_bodies()) {
    const std::string bytes = body_bytes(body.file);
    auto glb = export_glb(bytes, body.file, motion);
    ASSERT_TRUE(glb.ok()) << glb.error().message;
    auto model = parse_glb(*glb, body.name);
    ASSERT_TRUE(model.ok());
    ASSERT_EQ(model->animations.size(), 1u);
    const auto& animation = model->animations[0];
    EXPECT_EQ(animation.channels.size(), size_t(kStandardJointCount + 1));
    for (const auto& sampler : animation.samplers) EXPECT_EQ(sampler.interpolation, "LINEAR");
    const auto& input = model->accessors[animation.samplers[0].input];
    EXPECT_EQ(input.count, size_t(motion.frame_count));
    EXPECT_NEAR(input.maxValues.at(0), (motion.frame_count - 1) / motion.frame_rate, 1e-5);
    // Node names are the standard joint names; the mesh and its skin are kept.
    for (std::string_view name : standard_joint_names()) EXPECT_GE(find_node(*model, name), 0) << name;
    EXPECT_EQ(model->skins.size(), 1u);
    EXPECT_FALSE(model->meshes.empty());
    const double error = max_position_error_m(*glb, motion);
    std::cout << "[glb] " << body.name << ": " << glb->size() << " bytes, max joint position error " << error << " m\n";
    EXPECT_LT(error, 0.002) << body.name;
  }
}

// A body bound in an A-pose follows the same bone directions as a T-pose body.
TEST(GlbExport, APoseBodyFollowsTheStandardBoneDirections) {
  const fs::path path =
      fs::path(MW_DATA_DIR).parent_path().parent_path() / "shared/data/bodies/female_mh_cmu31_apose.glb";
  if (!fs::exists(path)) GTEST_SKIP() << "shared A-pose body not present: " << path;
  auto bytes = read_file_bytes(path);
  ASSERT_TRUE(bytes.ok());
  const Motion motion = retargeted_take("bvh/wspr/walk.bvh");
  auto glb = export_glb(*bytes, "female_mh_cmu31_apose.glb", motion);
  ASSERT_TRUE(glb.ok()) << glb.error().message;
  auto model = parse_glb(*glb, "apose");
  ASSERT_TRUE(model.ok());
  const auto expected = global_positions(standard_skeleton(), motion);
  const auto positions = node_world_positions(*model, motion.frame_count / 2);
  const int f = motion.frame_count / 2;
  for (auto [from, to] :
       {std::pair{"LeftArm", "LeftForeArm"}, {"LeftForeArm", "LeftHand"}, {"RightUpLeg", "RightLeg"}}) {
    const int a = standard_skeleton().find_joint(from), b = standard_skeleton().find_joint(to);
    const Vec3 want = Vec3(&expected[3 * (size_t(f) * kStandardJointCount + b)]) -
                      Vec3(&expected[3 * (size_t(f) * kStandardJointCount + a)]);
    const Vec3 got = positions[find_node(*model, to)] - positions[find_node(*model, from)];
    EXPECT_GT(want.normalized().dot(got.normalized()), std::cos(2.0 * M_PI / 180.0)) << from;
  }
}

TEST(BodyModel, ShippedBodiesPassTheCheck) {
  for (const ShippedBody& body : shipped_bodies()) {
    auto check = check_body_glb(body_bytes(body.file), body.file);
    ASSERT_TRUE(check.ok()) << check.error().message;
    EXPECT_EQ(check->joint_names.size(), 31u) << body.name;
    EXPECT_GT(check->vertex_count, 1000) << body.name;
  }
}

TEST(BodyModel, BadGlbsAreRefusedWithOneLineNamingTheFile) {
  const std::string good = body_bytes("stickfigure_cmu31_tpose.glb");
  // Truncated.
  auto truncated = check_body_glb(std::string_view(good).substr(0, good.size() / 2), "half.glb");
  ASSERT_FALSE(truncated.ok());
  EXPECT_EQ(truncated.error().message.rfind("half.glb: ", 0), 0u) << truncated.error().message;
  EXPECT_EQ(truncated.error().message.find('\n'), std::string::npos);
  // Not a GLB at all.
  auto text = check_body_glb("ROOT Hips\n", "take.bvh");
  ASSERT_FALSE(text.ok());
  EXPECT_NE(text.error().message.find("take.bvh: not a binary glTF"), std::string::npos);

  auto model = parse_glb(good, "stick");
  ASSERT_TRUE(model.ok());
  // No skin.
  tinygltf::Model unskinned = *model;
  unskinned.skins.clear();
  for (auto& node : unskinned.nodes) node.skin = -1;
  auto no_skin = check_body_glb(write_glb(unskinned), "unskinned.glb");
  ASSERT_FALSE(no_skin.ok());
  EXPECT_EQ(no_skin.error().message, "unskinned.glb: the glTF has no skin, so it cannot be posed by a motion");
  // Other joint names.
  tinygltf::Model renamed = *model;
  renamed.nodes[find_node(renamed, "LeftForeArm")].name = "mixamorig:LeftForeArm";
  auto other_names = check_body_glb(write_glb(renamed), "renamed.glb");
  ASSERT_FALSE(other_names.ok());
  EXPECT_NE(other_names.error().message.find("renamed.glb: the skin lacks the standard joints LeftForeArm"),
            std::string::npos)
      << other_names.error().message;
}

// The hardening issue: `motionwave body import` of a GLB whose node is its own child looped forever (the walk up
// from each joint to its standard parent never ended). Any cycle in the node graph is refused, naming the node.
TEST(BodyModel, NodeCyclesAreRefusedNamingTheNode) {
  auto model = parse_glb(body_bytes("stickfigure_cmu31_tpose.glb"), "stick");
  ASSERT_TRUE(model.ok()) << model.error().message;
  const int arm = find_node(*model, "LeftForeArm"), hand = find_node(*model, "LeftHand");
  ASSERT_GE(arm, 0);
  ASSERT_GE(hand, 0);

  tinygltf::Model own_child = *model;
  own_child.nodes[arm].children.push_back(arm);
  auto self = check_body_glb(write_glb(own_child), "self.glb");
  ASSERT_FALSE(self.ok());
  EXPECT_EQ(self.error().message,
            "self.glb: node " + std::to_string(arm) + " 'LeftForeArm' is its own child (a cycle)");

  // The hand, LeftForeArm's child, made the parent of the arm's parent: arm -> hand -> ... -> arm.
  tinygltf::Model loop = *model;
  const int upper = find_node(loop, "LeftArm");
  for (auto& node : loop.nodes) std::erase(node.children, upper);
  loop.nodes[hand].children.push_back(upper);
  auto cycle = check_body_glb(write_glb(loop), "loop.glb");
  ASSERT_FALSE(cycle.ok());
  EXPECT_NE(cycle.error().message.find("is its own ancestor (a cycle)"), std::string::npos) << cycle.error().message;
  EXPECT_EQ(cycle.error().message.rfind("loop.glb: node ", 0), 0u) << cycle.error().message;

  tinygltf::Model two_parents = *model;
  two_parents.nodes[find_node(two_parents, "RightHand")].children.push_back(hand);
  auto shared = check_body_glb(write_glb(two_parents), "shared.glb");
  ASSERT_FALSE(shared.ok());
  EXPECT_NE(shared.error().message.find("'LeftHand' is a child of both"), std::string::npos) << shared.error().message;
}

}  // namespace
}  // namespace mw
