#include "db_test_support.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <Eigen/Geometry>
#include <fstream>
#include <random>
#include <sstream>

#include "fixture_source.h"
#include "markers/marker_solve.h"
#include "motion/bvh.h"

namespace mw::test {

std::filesystem::path temp_library_path(std::string_view suffix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "no_test";
  for (char& c : name) {
    if (c == '/') c = '_';
  }
  const std::filesystem::path directory = std::filesystem::path(MW_TEST_TMP) / "db";
  std::filesystem::create_directories(directory);
  const std::filesystem::path path = directory / (name + std::string(suffix) + ".sqlite");
  for (const char* extra : {"", "-wal", "-shm", "-journal"}) {
    std::filesystem::remove(path.string() + extra);
  }
  return path;
}

MarkerCapture walk_markers(int frames) {
  auto parsed = read_bvh(walk_bvh_prefix(MW_DATA_DIR, frames), "walk.bvh");
  EXPECT_TRUE(parsed) << parsed.error().message;
  if (!parsed) return {};
  const Skeleton& skeleton = parsed->skeleton;
  MarkerSet set;
  set.name = "walk-test";
  const struct {
    const char* marker;
    const char* joint;
    Eigen::Vector3f offset;
  } placed[] = {{"LFHD", "Head", {0.04f, 0.08f, 0.08f}},     {"LWRA", "LeftHand", {0.0f, 0.03f, 0.02f}},
                {"RWRA", "RightHand", {0.0f, 0.03f, 0.02f}}, {"LKNE", "LeftLeg", {0.05f, 0.0f, 0.0f}},
                {"RANK", "RightFoot", {-0.04f, 0.0f, 0.0f}}, {"STRN", "Spine1", {0.0f, 0.0f, 0.1f}}};
  for (const auto& marker : placed) {
    const int joint = skeleton.find_joint(marker.joint);
    EXPECT_GE(joint, 0) << marker.joint;
    set.markers.push_back({marker.marker, {}, std::max(joint, 0), marker.offset});
  }
  MarkerCapture capture = place_markers(skeleton, parsed->motion, set);
  capture.descriptions = {"left front head", "", "", "left knee", "", "sternum"};
  capture.system = "Vicon";
  capture.source_up_axis = "Z";
  capture.residuals_m.assign(capture.samples.size(), 0.0012f);
  for (int frame = 10; frame < 16; ++frame) {
    capture.sample(frame, 1) = MarkerSample::Missing;
    std::fill_n(capture.position(frame, 1), 3, 0.0f);
    capture.residuals_m[frame * capture.marker_count() + 1] = -1.0f;
  }
  for (int frame = 20; frame < 24; ++frame) capture.sample(frame, 4) = MarkerSample::Filled;
  capture.events = {{"LHS", "Left", 0.1}};
  return capture;
}

ParsedMotion synthetic_motion(int frames, int joints, uint32_t seed) {
  ParsedMotion parsed;
  Skeleton& skeleton = parsed.skeleton;
  skeleton.source_format = "bvh";
  skeleton.unit_scale = 0.01;
  for (int j = 0; j < joints; ++j) {
    Joint joint;
    joint.name = "joint" + std::to_string(j);
    joint.parent = j - 1;
    joint.offset = j == 0 ? Eigen::Vector3f::Zero() : Eigen::Vector3f(0.0f, 1.8f / joints, 0.0f);
    if (j == 0) {
      joint.channels = {Channel::Xposition, Channel::Yposition, Channel::Zposition,
                        Channel::Zrotation, Channel::Xrotation, Channel::Yrotation};
    } else {
      joint.channels = {Channel::Zrotation, Channel::Xrotation, Channel::Yrotation};
    }
    joint.rotation_order = EulerOrder::ZXY;
    if (j == joints - 1) joint.end_site = Eigen::Vector3f(0.0f, 1.8f / joints, 0.0f);
    skeleton.joints.push_back(std::move(joint));
  }
  Motion& motion = parsed.motion;
  motion.frame_rate = 120.0;
  motion.frame_count = frames;
  motion.joint_count = joints;
  std::mt19937 random(seed);
  std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);
  motion.root_positions.resize(static_cast<size_t>(frames) * 3);
  for (float& value : motion.root_positions) value = uniform(random);
  motion.local_rotations.resize(static_cast<size_t>(frames) * joints * 4);
  for (size_t i = 0; i < motion.local_rotations.size(); i += 4) {
    Eigen::Quaternionf q(uniform(random), uniform(random), uniform(random), uniform(random));
    q.normalize();
    motion.local_rotations[i] = q.x();
    motion.local_rotations[i + 1] = q.y();
    motion.local_rotations[i + 2] = q.z();
    motion.local_rotations[i + 3] = q.w();
  }
  parsed.unit_source = "given";
  return parsed;
}

TakeMetadata sample_metadata() {
  TakeMetadata metadata;
  metadata.dance = {
      "Swan Lake", "ballet", "Marius Petipa", "Russian Imperial", "Act II, white swan adagio", {"classical", "adagio"}};
  metadata.performers = {"Anna Pavlova", "Vaslav Nijinsky"};
  metadata.date = "2024-03-15";
  metadata.place = "Kyoto studio B";
  metadata.capture_system = "Vicon MX, 12 cameras";
  metadata.licence = "CC BY 4.0, captured for the archive";
  metadata.notes = "second attempt";
  return metadata;
}

std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

std::string raw_sql_error(const std::filesystem::path& path, std::string_view sql) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.string().c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    return "cannot open " + path.string();
  }
  char* message = nullptr;
  const int rc = sqlite3_exec(db, std::string(sql).c_str(), nullptr, nullptr, &message);
  std::string error = rc == SQLITE_OK ? "" : (message ? message : sqlite3_errstr(rc));
  sqlite3_free(message);
  sqlite3_close(db);
  return error;
}

void raw_exec(const std::filesystem::path& path, std::string_view sql) {
  const std::string error = raw_sql_error(path, sql);
  EXPECT_EQ(error, "") << sql;
}

Library create_library(const std::filesystem::path& path) {
  auto library = Library::open(path, OpenMode::CreateIfMissing);
  if (!library) ADD_FAILURE() << library.error().message;
  return std::move(library).value();
}

std::vector<std::string> search_order(const Library& library, std::string_view text) {
  auto hits = library.search(text);
  EXPECT_TRUE(hits.ok()) << (hits.ok() ? "" : hits.error().message);
  std::vector<std::string> out;
  if (!hits.ok()) return out;
  for (const SearchHit& hit : *hits) {
    out.push_back((hit.kind == SearchHit::Kind::Dance ? "dance " : "take ") + std::to_string(hit.id));
  }
  return out;
}

}  // namespace mw::test
