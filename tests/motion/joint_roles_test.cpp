#include "motion/joint_roles.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace mw {
namespace {

// Joint names from a BVH header (ROOT/JOINT lines), without needing the BVH reader.
std::vector<std::string> bvh_joint_names(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> names;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string keyword, name;
    words >> keyword >> name;
    if (keyword == "ROOT" || keyword == "JOINT") names.push_back(name);
    if (keyword == "MOTION") break;
  }
  return names;
}

std::vector<std::string> asf_bone_names(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> names = {"root"};
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string keyword, name;
    words >> keyword >> name;
    if (keyword == "name") names.push_back(name);
  }
  return names;
}

std::string name_of(const std::vector<std::string>& names, const JointRoleMap& map, JointRole role) {
  return map.has(role) ? names[map[role]] : "";
}

TEST(JointRoles, CmuBvhNames) {
  const auto names = bvh_joint_names(std::string(MW_DATA_DIR) + "/bvh/wspr/walk.bvh");
  ASSERT_FALSE(names.empty());
  const JointRoleMap map = map_joint_roles(names);
  EXPECT_EQ(map.convention, "cmu-bvh");
  EXPECT_EQ(name_of(names, map, JointRole::LeftShoulder), "LeftArm");
  EXPECT_EQ(name_of(names, map, JointRole::LeftElbow), "LeftForeArm");
  EXPECT_EQ(name_of(names, map, JointRole::LeftWrist), "LeftHand");
  EXPECT_EQ(name_of(names, map, JointRole::RightHip), "RightUpLeg");
  EXPECT_EQ(name_of(names, map, JointRole::RightKnee), "RightLeg");
  EXPECT_EQ(name_of(names, map, JointRole::RightAnkle), "RightFoot");
  EXPECT_TRUE(map.missing().empty()) << joint_role_name(map.missing().front());
}

TEST(JointRoles, BiovisionStyleCmuNames) {
  const auto names = bvh_joint_names(std::string(MW_DATA_DIR) + "/bvh/cmu131/131_03.bvh");
  const JointRoleMap map = map_joint_roles(names);
  EXPECT_EQ(map.convention, "biovision");
  // Here LeftShoulder is the shoulder itself (LeftCollar the clavicle).
  EXPECT_EQ(name_of(names, map, JointRole::LeftShoulder), "LeftShoulder");
  EXPECT_EQ(name_of(names, map, JointRole::LeftWrist), "LeftWrist");
  EXPECT_EQ(name_of(names, map, JointRole::LeftKnee), "LeftKnee");
}

TEST(JointRoles, ICloneNamesOfTheCmuDanceTakes) {
  const auto names = bvh_joint_names(std::string(MW_DATA_DIR) + "/bvh/cmu05/005_02.bvh");
  ASSERT_EQ(names.size(), 100u);
  const JointRoleMap map = map_joint_roles(names);
  EXPECT_EQ(map.convention, "iclone-cc");
  EXPECT_EQ(name_of(names, map, JointRole::RightShoulder), "CC_Base_R_Upperarm");
  EXPECT_EQ(name_of(names, map, JointRole::RightElbow), "CC_Base_R_Forearm");
  EXPECT_EQ(name_of(names, map, JointRole::LeftAnkle), "CC_Base_L_Foot");
  EXPECT_TRUE(map.missing().empty());
}

TEST(JointRoles, AsfBoneNames) {
  const auto names = asf_bone_names(std::string(MW_DATA_DIR) + "/amc/cmu86/86.asf");
  const JointRoleMap map = map_joint_roles(names);
  EXPECT_EQ(map.convention, "cmu-asf");
  EXPECT_EQ(name_of(names, map, JointRole::LeftShoulder), "lhumerus");
  EXPECT_EQ(name_of(names, map, JointRole::LeftElbow), "lradius");
  EXPECT_EQ(name_of(names, map, JointRole::LeftWrist), "lwrist");
  EXPECT_EQ(name_of(names, map, JointRole::LeftHip), "lfemur");
  EXPECT_EQ(name_of(names, map, JointRole::LeftKnee), "ltibia");
  EXPECT_EQ(name_of(names, map, JointRole::LeftAnkle), "lfoot");
}

TEST(JointRoles, MixamoBandaiAndKinect) {
  const std::vector<std::string> mixamo = {"mixamorig:Hips",         "mixamorig:Spine",        "mixamorig:Neck",
                                           "mixamorig:Head",         "mixamorig:LeftShoulder", "mixamorig:LeftArm",
                                           "mixamorig:LeftForeArm",  "mixamorig:LeftHand",     "mixamorig:RightArm",
                                           "mixamorig:RightForeArm", "mixamorig:RightHand",    "mixamorig:LeftUpLeg",
                                           "mixamorig:LeftLeg",      "mixamorig:LeftFoot",     "mixamorig:RightUpLeg",
                                           "mixamorig:RightLeg",     "mixamorig:RightFoot"};
  const JointRoleMap m = map_joint_roles(mixamo);
  EXPECT_EQ(m.convention, "cmu-bvh");
  EXPECT_EQ(name_of(mixamo, m, JointRole::LeftShoulder), "mixamorig:LeftArm");
  const std::vector<std::string> bandai = {
      "Hips",       "Spine",  "Chest",      "Neck",       "Head",       "Shoulder_L", "UpperArm_L",
      "LowerArm_L", "Hand_L", "Shoulder_R", "UpperArm_R", "LowerArm_R", "Hand_R",     "UpperLeg_L",
      "LowerLeg_L", "Foot_L", "Toes_L",     "UpperLeg_R", "LowerLeg_R", "Foot_R",     "Toes_R"};
  const JointRoleMap b = map_joint_roles(bandai);
  EXPECT_EQ(b.convention, "bandai");
  EXPECT_EQ(name_of(bandai, b, JointRole::RightElbow), "LowerArm_R");
  EXPECT_EQ(name_of(bandai, b, JointRole::LeftToe), "Toes_L");
  std::vector<std::string> kinect;
  for (std::string_view n : kinect_v2_joint_names()) kinect.emplace_back(n);
  const JointRoleMap k = map_joint_roles(kinect);
  EXPECT_EQ(k.convention, "kinect-v2");
  EXPECT_EQ(k[JointRole::Spine], 1);
  EXPECT_EQ(k[JointRole::RightWrist], 10);
  EXPECT_TRUE(k.missing().empty());
}

TEST(JointRoles, GuessesUnknownNamesAndReportsWhatIsMissing) {
  Skeleton skeleton;
  auto add = [&](const std::string& name, int parent) {
    Joint joint;
    joint.name = name;
    joint.parent = parent;
    skeleton.joints.push_back(joint);
    return static_cast<int>(skeleton.joints.size()) - 1;
  };
  const int pelvis = add("pelvis", -1);
  const int torso = add("torso_1", pelvis);
  const int upper = add("arm_upper_l", torso);  // guessed by side token and "arm"
  const int lower = add("segment_7", upper);    // no usable name: the wrist's parent
  add("wrist_l", lower);
  const JointRoleMap map = map_joint_roles(skeleton);
  EXPECT_EQ(map.convention, "guessed");
  EXPECT_EQ(map[JointRole::Root], pelvis);
  EXPECT_EQ(map[JointRole::Spine], torso);
  EXPECT_EQ(map[JointRole::LeftShoulder], upper);
  EXPECT_EQ(map[JointRole::LeftElbow], lower);
  const std::vector<JointRole> missing = map.missing();
  EXPECT_NE(std::find(missing.begin(), missing.end(), JointRole::RightWrist), missing.end());
  EXPECT_EQ(std::find(missing.begin(), missing.end(), JointRole::LeftWrist), missing.end());
}

}  // namespace
}  // namespace mw
