// Steps, holds, jumps and turns generated from real takes: CMU 86_01's walks, 131_02's hops, CMU 05's pirouettes.
#include "laban/supports.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "laban/generate.h"
#include "laban/query.h"
#include "motion/joint_roles.h"
#include "motion/kinematics.h"
#include "motion/motion_file.h"

namespace mw {
namespace {

namespace fs = std::filesystem;

fs::path shared_data(const std::string& relative) {
  return fs::path(MW_DATA_DIR).parent_path().parent_path() / "shared/data" / relative;
}

Result<Score> generate_file(const fs::path& path) {
  auto parsed = read_skeleton_motion(path);
  if (!parsed) return parsed.error();
  const std::vector<float> positions = global_positions(parsed->skeleton, parsed->motion);
  return generate_score(positions, parsed->motion.frame_count, parsed->motion.joint_count, parsed->motion.frame_rate,
                        map_joint_roles(parsed->skeleton));
}

// The spans where neither support column holds a step or a hold: the jumps.
std::vector<std::pair<double, double>> flights(const Score& score, double min_s) {
  std::vector<std::pair<double, double>> covered;
  for (const Symbol& s : score.symbols) {
    if (is_support(s.part)) covered.push_back({s.start_s, s.end_s()});
  }
  for (const Hold& h : score.holds) covered.push_back({h.start_s, h.end_s()});
  std::sort(covered.begin(), covered.end());
  std::vector<std::pair<double, double>> out;
  double reach = 0;
  for (const auto& [begin, end] : covered) {
    if (begin - reach >= min_s) out.push_back({reach, begin});
    reach = std::max(reach, end);
  }
  return out;
}

// Heading of the shoulder line (left shoulder minus right shoulder turned a quarter), unwrapped: a measure of the
// turning independent of the pelvis the generator reads.
std::vector<double> shoulder_heading(const ParsedMotion& parsed) {
  const std::vector<float> p = global_positions(parsed.skeleton, parsed.motion);
  const JointRoleMap roles = map_joint_roles(parsed.skeleton);
  const int joints = parsed.motion.joint_count;
  std::vector<double> out;
  for (int f = 0; f < parsed.motion.frame_count; ++f) {
    auto at = [&](JointRole r, int c) { return p[3 * (static_cast<size_t>(f) * joints + roles[r]) + c]; };
    const double lx = at(JointRole::LeftShoulder, 0) - at(JointRole::RightShoulder, 0);
    const double lz = at(JointRole::LeftShoulder, 2) - at(JointRole::RightShoulder, 2);
    const double a = std::atan2(lz, -lx);  // forward = left rotated by -90 degrees about +Y: (x, z) = (lz, -lx)
    out.push_back(out.empty() ? a : out.back() + std::remainder(a - out.back(), 2 * std::numbers::pi));
  }
  return out;
}

TEST(Supports, WalksOf86_01AreForwardSteps) {
  const Result<Score> score = generate_file(fs::path(MW_DATA_DIR) / "amc/cmu86/86_01.amc");
  ASSERT_TRUE(score.ok()) << score.error().message;
  // The labelled walks (86_01.segments.csv, frames at 120 fps): 1-550, 1151-1980, 2501-3200.
  const std::pair<double, double> walks[] = {
      {1 / 120.0, 550 / 120.0}, {1151 / 120.0, 1980 / 120.0}, {2501 / 120.0, 3200 / 120.0}};
  int turning_steps = 0, turning_place = 0;
  int steps = 0, forward = 0, forward_diagonal = 0, backward = 0, place = 0;
  for (const Symbol& s : score->symbols) {
    if (!is_support(s.part) || s.start_s == 0.0) continue;  // the starting position is not a step
    bool in_walk = false;
    for (const auto& [begin, end] : walks) in_walk = in_walk || (s.start_s >= begin && s.start_s < end);
    if (!in_walk) continue;
    // Turning round at the end of a walk is written as steps in place with a turn sign.
    const bool turning = std::any_of(score->turns.begin(), score->turns.end(),
                                     [&](const Turn& t) { return s.start_s < t.end_s() && t.start_s < s.end_s(); });
    if (turning) {
      ++turning_steps;
      turning_place += s.direction == Direction::Place;
      continue;
    }
    ++steps;
    forward += s.direction == Direction::Forward;
    forward_diagonal += s.direction == Direction::LeftForward || s.direction == Direction::RightForward;
    place += s.direction == Direction::Place;
    backward += s.direction == Direction::Backward || s.direction == Direction::LeftBackward ||
                s.direction == Direction::RightBackward;
    EXPECT_LE(s.duration_s, 1.0 + 1e-9) << describe(s);  // steps, not seconds-long supports
  }
  std::printf(
      "[supports] 86_01 walks: %d steps: %d forward, %d forward-diagonal, %d place, %d backward; %d more while "
      "turning (%d in place)\n",
      steps, forward, forward_diagonal, place, backward, turning_steps, turning_place);
  EXPECT_GE(steps, 10);
  EXPECT_GE(4 * forward, 3 * steps);  // at least three quarters straight forward, the rest in place
  EXPECT_EQ(backward, 0);
  EXPECT_EQ(forward + forward_diagonal + place, steps);
  // Standing at the end is held, not one long support.
  EXPECT_FALSE(score->holds.empty());
  // The documented query example: the starting position on the left, then a step forward on the right.
  const Result<Query> query = parse_query("support.left:place then support.right:forward");
  ASSERT_TRUE(query.ok());
  LabanQueryOptions options;
  options.within_s = 0.5;
  EXPECT_FALSE(match_query(*query, *score, options).empty());
}

TEST(Supports, HopsOf131_02AreJumps) {
  const fs::path path = shared_data("bvh/cmu131/131_02.bvh");
  if (!fs::exists(path)) GTEST_SKIP() << "shared CMU 131 takes not present";
  const Result<Score> score = generate_file(path);
  ASSERT_TRUE(score.ok()) << score.error().message;
  const auto jumps = flights(*score, 1.0 / 30);
  std::printf("[supports] 131_02: %zu jumps (both support columns empty for >= 1/30 s):", jumps.size());
  for (const auto& [begin, end] : jumps) std::printf(" %.2f-%.2f", begin, end);
  std::printf("\n");
  EXPECT_GE(jumps.size(), 5u);
  for (const auto& [begin, end] : jumps) EXPECT_LT(end - begin, 0.5);  // hops, not gaps in the notation
}

struct Pirouette {
  const char* file;
  TurnDirection direction;
  TurnSupport support;
  double begin_s, end_s;  // where to look for it
};

TEST(Supports, PirouettesOfCmu05HaveTheirAmountAndFoot) {
  // 005_11 "sideways steps, pirouette": a double pirouette to the right on the left foot, the right foot in passe
  // (its ankle 0.6 m up from 1.5 to 1.9 s). 005_02 "pirouette": one turn to the left on both feet on the ball
  // (both ankles 8 cm above flat from 5.0 to 6.0 s).
  const Pirouette pirouettes[] = {{"005_11.bvh", TurnDirection::Right, TurnSupport::Left, 1.3, 2.4},
                                  {"005_02.bvh", TurnDirection::Left, TurnSupport::Both, 5.0, 6.0}};
  for (const Pirouette& expected : pirouettes) {
    const fs::path path = fs::path(MW_DATA_DIR) / "bvh/cmu05" / expected.file;
    auto parsed = read_skeleton_motion(path);
    ASSERT_TRUE(parsed.ok());
    const Result<Score> score = generate_file(path);
    ASSERT_TRUE(score.ok()) << score.error().message;
    const Turn* found = nullptr;
    for (const Turn& turn : score->turns) {
      if (turn.start_s < expected.end_s && turn.end_s() > expected.begin_s) found = &turn;
    }
    ASSERT_NE(found, nullptr) << expected.file;
    const std::vector<double> heading = shoulder_heading(*parsed);
    const double rate = parsed->motion.frame_rate;
    const auto frame = [&](double t) {
      return std::clamp(static_cast<int>(std::lround(t * rate)), 0, parsed->motion.frame_count - 1);
    };
    const double measured = std::abs(heading[frame(found->end_s())] - heading[frame(found->start_s)]);
    std::printf("[supports] %s: turn %s %.0f deg on %s at %.2f-%.2f s; shoulders turn %.0f deg over it\n",
                expected.file, found->direction == TurnDirection::Left ? "left" : "right",
                found->angle_rad * 180 / std::numbers::pi, std::string(turn_support_name(found->support)).c_str(),
                found->start_s, found->end_s(), measured * 180 / std::numbers::pi);
    EXPECT_EQ(found->direction, expected.direction) << expected.file;
    EXPECT_EQ(found->support, expected.support) << expected.file;
    EXPECT_NEAR(found->angle_rad, measured, std::numbers::pi / 2) << expected.file;  // within a quarter
    // A notated amount: a whole number of eighths.
    const double eighths = found->angle_rad / (std::numbers::pi / 4);
    EXPECT_NEAR(eighths, std::round(eighths), 1e-9);
  }
}

TEST(Supports, TurnAmountsAreRoundedToEighths) {
  EXPECT_DOUBLE_EQ(nearest_eighth_rad(1.2 * std::numbers::pi / 4), std::numbers::pi / 4);
  EXPECT_DOUBLE_EQ(nearest_eighth_rad(2.6 * std::numbers::pi / 4), 3 * std::numbers::pi / 4);
  // A turn on the right foot while the left is lifted, in the air, on both.
  const int frames = 60;
  std::vector<double> yaw(frames);
  for (int f = 0; f < frames; ++f) yaw[f] = -std::clamp((f - 10) / 30.0, 0.0, 1.0) * 1.1 * std::numbers::pi;
  std::array<std::vector<bool>, 2> contact{std::vector<bool>(frames, false), std::vector<bool>(frames, true)};
  const std::vector<Turn> turns = notate_turns(yaw, contact, 30.0, SupportOptions{});
  ASSERT_EQ(turns.size(), 1u);
  EXPECT_EQ(turns[0].direction, TurnDirection::Right);
  EXPECT_EQ(turns[0].support, TurnSupport::Right);
  EXPECT_DOUBLE_EQ(turns[0].angle_rad, std::numbers::pi);  // 198 degrees: written as a half turn
  contact[1].assign(frames, false);
  EXPECT_EQ(notate_turns(yaw, contact, 30.0, SupportOptions{})[0].support, TurnSupport::Air);
}

}  // namespace
}  // namespace mw
