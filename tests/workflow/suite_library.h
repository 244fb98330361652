// One library for a whole test suite (made in SetUpTestSuite, gone in TearDownTestSuite), in a folder of its own
// for each process: CTest runs every test as a process of its own, several at once, so a folder named after the
// suite alone would be emptied by one process while another reads its library.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include "db/library.h"

namespace mw::testing {

// MW_TEST_TMP/<suite>.<process id>
inline std::filesystem::path suite_dir(const std::string& suite) {
  return std::filesystem::path(MW_TEST_TMP) / (suite + "." + std::to_string(::getpid()));
}

// A new, empty library in a fresh suite_dir(suite); null (and the suite's failure) when it cannot be made.
inline std::unique_ptr<Library> open_suite_library(const std::string& suite) {
  const std::filesystem::path dir = suite_dir(suite);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  auto library = Library::open(dir / "library.db", OpenMode::CreateIfMissing);
  EXPECT_TRUE(library.ok()) << (library.ok() ? "" : library.error().message);
  return library.ok() ? std::make_unique<Library>(std::move(*library)) : nullptr;
}

// Closes the library and removes its folder.
inline void close_suite_library(std::unique_ptr<Library>& library, const std::string& suite) {
  library.reset();
  std::error_code ignored;
  std::filesystem::remove_all(suite_dir(suite), ignored);
}

}  // namespace mw::testing
