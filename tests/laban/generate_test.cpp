#include "laban/generate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>

#include "laban/body_frame.h"
#include "synthetic_body.h"

namespace mw {
namespace {

using namespace testing_body;

struct Take {
  std::vector<float> positions;
  int frames = 0;
};

Take held(const Pose& pose, int frames) {
  Take take;
  for (int f = 0; f < frames; ++f) add_frame(take.positions, pose);
  take.frames = frames;
  return take;
}

bool holds_at(const Score& score, BodyPart part, double t_s) {
  return std::any_of(score.holds.begin(), score.holds.end(),
                     [&](const Hold& h) { return h.part == part && h.start_s <= t_s && t_s < h.end_s(); });
}

Result<Score> generate(const Take& take, const GenerateOptions& options = {}) {
  return generate_score(take.positions, take.frames, 25, 30.0, map_joint_roles(names()), options);
}

TEST(Generate, EveryDirectionAndLevelHeldIsNotatedAsIs) {
  const Direction directions[] = {Direction::Forward,      Direction::LeftForward, Direction::Left,
                                  Direction::LeftBackward, Direction::Backward,    Direction::RightBackward,
                                  Direction::Right,        Direction::RightForward};
  std::vector<DirectionSign> signs = {{Direction::Place, Level::High}, {Direction::Place, Level::Low}};
  for (Direction d : directions) {
    for (Level l : {Level::High, Level::Middle, Level::Low}) signs.push_back({d, l});
  }
  for (const DirectionSign& sign : signs) {
    Pose pose;
    pose.right_arm = world(body_vector(sign.direction, sign.level));
    pose.left_arm = world(body_vector(sign.direction, sign.level));
    const Result<Score> score = generate(held(pose, 60));
    ASSERT_TRUE(score.ok()) << score.error().message;
    for (BodyPart part : {BodyPart::ArmUpperRight, BodyPart::ArmLowerRight, BodyPart::ArmUpperLeft}) {
      const std::vector<Symbol> column = score->symbols_of(part);
      ASSERT_EQ(column.size(), 1u) << body_part_name(part) << " " << direction_name(sign.direction);
      EXPECT_EQ(column[0].direction, sign.direction) << direction_name(sign.direction) << " " << level_name(sign.level);
      EXPECT_EQ(column[0].level, sign.level) << direction_name(sign.direction) << " " << level_name(sign.level);
      EXPECT_DOUBLE_EQ(column[0].start_s, 0.0);
      EXPECT_DOUBLE_EQ(column[0].end_s(), 2.0);  // real durations: the whole 60 frames at 30 fps
    }
  }
}

TEST(Generate, BackwardJustEitherSideOfTheSeamAndExactlyOnIt) {
  const float d = std::numbers::pi_v<float> / 180;
  for (float azimuth : {179.5f, -179.5f, 180.0f}) {
    Pose pose;
    const Eigen::Vector3f body(std::cos(azimuth * d), std::sin(azimuth * d), 0);  // middle level
    pose.right_arm = world(body);
    const Result<Score> score = generate(held(pose, 30));
    ASSERT_TRUE(score.ok());
    const std::vector<Symbol> column = score->symbols_of(BodyPart::ArmUpperRight);
    ASSERT_EQ(column.size(), 1u);
    EXPECT_EQ(column[0].direction, Direction::Backward) << azimuth;
    EXPECT_EQ(column[0].level, Level::Middle);
  }
}

TEST(Generate, DirectionsFollowTheBodyWhenItFacesElsewhere) {
  Pose pose;
  pose.right_arm = world(body_vector(Direction::Right, Level::High));
  pose.yaw_rad = 2.5f;  // turned well round: "right" is still the body's right
  const Result<Score> score = generate(held(pose, 30));
  ASSERT_TRUE(score.ok());
  const Symbol* s = score->symbol_at(BodyPart::ArmUpperRight, 0.5);
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->direction, Direction::Right);
  EXPECT_EQ(s->level, Level::High);
}

// Rest, move the right arm up to forward-middle, rest, move it on to right-high, rest.
Take gesture() {
  Take take;
  const Eigen::Vector3f down = world(body_vector(Direction::Place, Level::Low));
  const Eigen::Vector3f forward = world(body_vector(Direction::Forward, Level::Middle));
  const Eigen::Vector3f right_high = world(body_vector(Direction::Right, Level::High));
  auto move = [&](const Eigen::Vector3f& a, const Eigen::Vector3f& b, int frames) {
    for (int f = 0; f < frames; ++f) {
      const float s = 0.5f - 0.5f * std::cos(std::numbers::pi_v<float> * (f + 1) / frames);  // eased
      Pose pose;
      pose.right_arm = (a * (1 - s) + b * s).normalized();
      add_frame(take.positions, pose);
      ++take.frames;
    }
  };
  auto rest = [&](const Eigen::Vector3f& a, int frames) { move(a, a, frames); };
  rest(down, 30);
  move(down, forward, 20);
  rest(forward, 30);
  move(forward, right_high, 20);
  rest(right_high, 30);
  return take;
}

TEST(Generate, KeyPosesAtRestsGiveTheRestingDirections) {
  const Result<Score> score = generate(gesture());
  ASSERT_TRUE(score.ok()) << score.error().message;
  auto sign_at = [&](double t) { return score->symbol_at(BodyPart::ArmUpperRight, t); };
  ASSERT_NE(sign_at(0.5), nullptr);
  EXPECT_EQ(sign_at(0.5)->direction, Direction::Place);
  EXPECT_EQ(sign_at(0.5)->level, Level::Low);
  ASSERT_NE(sign_at(2.2), nullptr);
  EXPECT_EQ(sign_at(2.2)->direction, Direction::Forward);
  EXPECT_EQ(sign_at(2.2)->level, Level::Middle);
  ASSERT_NE(sign_at(4.0), nullptr);
  EXPECT_EQ(sign_at(4.0)->direction, Direction::Right);
  EXPECT_EQ(sign_at(4.0)->level, Level::High);
  // The column is covered end to end, without overlaps (validated) and with real durations.
  const std::vector<Symbol> column = score->symbols_of(BodyPart::ArmUpperRight);
  EXPECT_DOUBLE_EQ(column.front().start_s, 0.0);
  EXPECT_NEAR(column.back().end_s(), 130 / 30.0, 1e-9);
  // The left arm never moves: one symbol.
  EXPECT_EQ(score->symbols_of(BodyPart::ArmUpperLeft).size(), 1u);
}

TEST(Generate, NaiveModeStartsSymbolsOnlyEveryNFrames) {
  GenerateOptions options;
  options.key_pose_mode = KeyPoseMode::EveryNFrames;
  options.every_n_frames = 25;
  const Result<Score> score = generate(gesture(), options);
  ASSERT_TRUE(score.ok());
  for (const Symbol& s : score->symbols_of(BodyPart::ArmUpperRight)) {
    // Starts walk back from a key frame into the frames that already held the sign, never past the previous key.
    EXPECT_GE(s.duration_s, 1.0 / 30.0 - 1e-9);
  }
  EXPECT_EQ(score->symbols_of(BodyPart::ArmUpperLeft).size(), 1u);
}

TEST(Generate, SupportAndLegGesturesFromTheFeet) {
  Take take;
  for (int f = 0; f < 90; ++f) {
    Pose pose;
    pose.left_foot_lift_m = (f >= 30 && f < 60) ? 0.3f : 0.0f;
    add_frame(take.positions, pose);
  }
  take.frames = 90;
  const Result<Score> score = generate(take);
  ASSERT_TRUE(score.ok()) << score.error().message;
  // Standing on both feet: the starting position, place middle in both support columns, then holds.
  const Symbol* left = score->symbol_at(BodyPart::SupportLeft, 0.2);
  ASSERT_NE(left, nullptr);
  EXPECT_EQ(left->direction, Direction::Place);
  EXPECT_EQ(left->level, Level::Middle);
  EXPECT_LE(left->duration_s, 0.5 + 1e-9);
  EXPECT_TRUE(holds_at(*score, BodyPart::SupportRight, 1.5));
  // Left foot in the air: no left support; the thigh, 45 degrees forward of hanging, is forward low.
  EXPECT_EQ(score->symbol_at(BodyPart::SupportLeft, 1.5), nullptr);
  EXPECT_FALSE(holds_at(*score, BodyPart::SupportLeft, 1.5));
  const Symbol* thigh = score->symbol_at(BodyPart::LegUpperLeft, 1.5);
  ASSERT_NE(thigh, nullptr);
  EXPECT_EQ(thigh->direction, Direction::Forward);
  EXPECT_EQ(thigh->level, Level::Low);
  const Symbol* lower = score->symbol_at(BodyPart::LegLowerLeft, 1.5);
  ASSERT_NE(lower, nullptr);
  EXPECT_EQ(lower->direction, Direction::Place);
  EXPECT_EQ(lower->level, Level::Low);
  // Put down again: a step in place, then held.
  const Symbol* step = score->symbol_at(BodyPart::SupportLeft, 2.0);
  ASSERT_NE(step, nullptr);
  EXPECT_EQ(step->direction, Direction::Place);
  EXPECT_TRUE(holds_at(*score, BodyPart::SupportLeft, 2.7));
  EXPECT_EQ(score->symbol_at(BodyPart::LegUpperLeft, 2.7), nullptr);
  // An upright torso and head are place high.
  EXPECT_EQ(score->symbol_at(BodyPart::BodyRight, 1.0)->direction, Direction::Place);
  EXPECT_EQ(score->symbol_at(BodyPart::Head, 1.0)->level, Level::High);
}

TEST(Generate, ChangeOfHeadingIsATurnSign) {
  Take take;
  for (int f = 0; f < 100; ++f) {
    Pose pose;
    const float s = std::clamp((f - 30) / 40.0f, 0.0f, 1.0f);
    pose.yaw_rad = s * std::numbers::pi_v<float> / 2;  // a quarter turn counter-clockwise seen from above
    add_frame(take.positions, pose);
  }
  take.frames = 100;
  GenerateOptions options;
  options.key_pose_mode = KeyPoseMode::EveryNFrames;
  options.every_n_frames = 15;
  const Result<Score> score = generate(take, options);
  ASSERT_TRUE(score.ok()) << score.error().message;
  double left_turn = 0;
  for (const Turn& turn : score->turns) {
    EXPECT_EQ(turn.direction, TurnDirection::Left);
    left_turn += turn.angle_rad;
  }
  EXPECT_NEAR(left_turn, std::numbers::pi / 2, 0.2);
  // The arms hang throughout: seen from the body, nothing changes.
  EXPECT_EQ(score->symbols_of(BodyPart::ArmUpperRight).size(), 1u);
}

TEST(Generate, MissingArmRolesAreNamed) {
  JointRoleMap roles = map_joint_roles(names());
  roles[JointRole::LeftElbow] = -1;
  const Take take = held(Pose{}, 10);
  const Result<Score> score = generate_score(take.positions, take.frames, 25, 30.0, roles);
  ASSERT_FALSE(score.ok());
  EXPECT_NE(score.error().message.find("left_elbow"), std::string::npos) << score.error().message;
  const Result<Score> wrong_size =
      generate_score(std::span<const float>(take.positions).first(10), 10, 25, 30.0, map_joint_roles(names()));
  EXPECT_FALSE(wrong_size.ok());
}

TEST(Generate, KinectCaptureGivesAWholeBodyScore) {
  const Result<PositionCapture> capture =
      read_kinect_csv_file(std::string(MW_DATA_DIR) + "/laban/labanotationsuite/kinect/Ges02_balancinghands.csv");
  ASSERT_TRUE(capture.ok());
  std::vector<std::string> warnings;
  const Result<Score> score = generate_score(*capture, {}, &warnings);
  ASSERT_TRUE(score.ok()) << score.error().message;
  EXPECT_TRUE(warnings.empty());
  // The performer stands on both feet throughout and moves the arms: held supports.
  EXPECT_TRUE(holds_at(*score, BodyPart::SupportLeft, 2.0));
  EXPECT_TRUE(holds_at(*score, BodyPart::SupportRight, 2.0));
  EXPECT_GT(score->symbols_of(BodyPart::ArmUpperLeft).size(), 2u);
  EXPECT_GT(score->symbols_of(BodyPart::ArmUpperRight).size(), 2u);
  EXPECT_TRUE(score->turns.empty());
}

// A marker file reaches the generator through the front door; it has no skeleton yet, and is refused, not read.
TEST(Generate, AMarkerFileIsRefusedNotRead) {
  const std::string path = std::string(MW_DATA_DIR) + "/c3d/Qualisys.c3d";
  const Result<Score> score = generate_file_score(path);
  ASSERT_FALSE(score.ok());
  EXPECT_EQ(score.error().kind, ErrorKind::Invalid);
  EXPECT_EQ(score.error().message,
            path + ": a C3D file holds marker tracks, no skeleton or joint positions to generate a score from");
}

}  // namespace
}  // namespace mw
