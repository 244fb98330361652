// Paths to the project's sample data and a scratch folder, for tests.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <string>

#include "motion/motion_file.h"

namespace mw::testing {

inline std::filesystem::path data_path(const std::string& relative) {
  return std::filesystem::path(MW_DATA_DIR) / relative;
}

// A fresh, empty folder for one test under the build tree.
inline std::filesystem::path scratch_dir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::filesystem::path dir =
      std::filesystem::path(MW_TEST_TMP) /
      (std::string(info ? info->test_suite_name() : "suite") + "." + (info ? info->name() : "test") + "." + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string read_data_file(const std::string& relative) {
  auto bytes = read_file_bytes(data_path(relative));
  EXPECT_TRUE(bytes.ok()) << (bytes.ok() ? "" : bytes.error().message);
  return bytes.ok() ? *bytes : std::string();
}

// ../shared/data: data that may be read but not copied into the project (bvh/bandai-dataset1: non-commercial).
inline std::filesystem::path shared_data_path(const std::string& relative) {
  return std::filesystem::path(MW_DATA_DIR).parent_path().parent_path() / "shared/data" / relative;
}

// A take from ../shared/data, or nullopt when it is absent (the test then skips); a read failure fails the test.
inline std::optional<ParsedMotion> read_shared_take(const std::string& relative) {
  const std::filesystem::path path = shared_data_path(relative);
  if (!std::filesystem::exists(path)) return std::nullopt;
  auto parsed = read_skeleton_motion(path);
  EXPECT_TRUE(parsed.ok()) << (parsed.ok() ? "" : parsed.error().message);
  if (!parsed) return std::nullopt;
  return std::move(*parsed);
}

}  // namespace mw::testing
