// Joint names are unique: every lookup (joint roles, retargeting, the AMC and GLB writers, `query pose --joint`) finds
// a joint by name, and two joints of one name made every such lookup take the first. A real BVH of data/ with one
// joint renamed to another's name is refused, naming both lines; the same skeleton built by hand is refused by the
// check every importer runs (skeleton_limits_problem).
#include <gtest/gtest.h>

#include "common/test_data.h"
#include "motion/bvh.h"

namespace mw {
namespace {

using mw::testing::read_data_file;

// The text with the first "JOINT from" line's name replaced by `to`.
std::string rename_joint(std::string text, const std::string& from, const std::string& to) {
  const std::string line = "JOINT " + from + "\n";
  const size_t at = text.find(line);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, line.size(), "JOINT " + to + "\n");
  return text;
}

TEST(JointNames, ABvhWithTwoJointsOfOneNameIsRefusedNamingBothLines) {
  const std::string text = read_data_file("bvh/cmu05/005_02.bvh");
  ASSERT_TRUE(read_bvh(text, "005_02.bvh").ok());
  // CC_Base_L_Calf is on line 14; CC_Base_L_Foot (line 18) renamed to it.
  auto parsed = read_bvh(rename_joint(text, "CC_Base_L_Foot", "CC_Base_L_Calf"), "005_02.bvh");
  ASSERT_FALSE(parsed.ok());
  EXPECT_EQ(parsed.error().message.rfind("005_02.bvh:18:", 0), 0u) << parsed.error().message;
  EXPECT_NE(parsed.error().message.find("a second joint named 'CC_Base_L_Calf' (the first is on line 14)"),
            std::string::npos)
      << parsed.error().message;
}

TEST(JointNames, NamesDifferingOnlyInCaseAreTwoJoints) {
  // Lookups compare exactly, so "cc_base_l_calf" beside "CC_Base_L_Calf" is unambiguous and still reads.
  const std::string text = read_data_file("bvh/cmu05/005_02.bvh");
  auto parsed = read_bvh(rename_joint(text, "CC_Base_L_Foot", "cc_base_l_calf"), "005_02.bvh");
  ASSERT_TRUE(parsed.ok()) << parsed.error().message;
  EXPECT_GE(parsed->skeleton.find_joint("cc_base_l_calf"), 0);
}

TEST(JointNames, TheSkeletonCheckRefusesTwoJointsOfOneName) {
  auto parsed = read_bvh(read_data_file("bvh/cmu131/131_03.bvh"), "131_03.bvh");
  ASSERT_TRUE(parsed.ok()) << parsed.error().message;
  Skeleton skeleton = parsed->skeleton;
  EXPECT_FALSE(skeleton_limits_problem(skeleton).has_value());
  ASSERT_GE(skeleton.joint_count(), 3);
  skeleton.joints[2].name = skeleton.joints[1].name;
  const auto problem = skeleton_limits_problem(skeleton);
  ASSERT_TRUE(problem.has_value());
  EXPECT_NE(problem->find("two joints named '" + skeleton.joints[1].name + "' (joints 1 and 2)"), std::string::npos)
      << *problem;
}

}  // namespace
}  // namespace mw
