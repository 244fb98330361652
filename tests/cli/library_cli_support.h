// A command-line test whose library is compared before and after: the dump of the library file, and the check that
// a refused command printed one line and changed nothing. Shared by the CLI tests of bad input and the archive.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "cli/cli_support.h"
#include "db/library.h"

namespace mw::testing {

class ArchiveCliTest : public LibraryCliTest {
 protected:
  // The library file's dump (Library::dump). When it cannot be read the test fails and the text says why, so that
  // two failed dumps do not compare equal by both being empty.
  std::string dump() {
    auto library = Library::open(library_, OpenMode::ReadOnly);
    if (!library) {
      ADD_FAILURE() << library.error().message;
      return "cannot open: " + library.error().message;
    }
    auto text = library->dump();
    if (!text) ADD_FAILURE() << text.error().message;
    return text ? *text : "cannot dump: " + text.error().message;
  }
  // Exit 1 with one line holding every one of `expected`, never an internal error, and the library as `before_`.
  void expect_one_line_refusal(const RunResult& result, std::initializer_list<std::string> expected) {
    EXPECT_EQ(result.status, 1) << result.err;
    EXPECT_EQ(result.err.rfind("motionwave: ", 0), 0u) << result.err;
    for (const std::string& part : expected) EXPECT_NE(result.err.find(part), std::string::npos) << result.err;
    EXPECT_EQ(result.err.find("internal error"), std::string::npos) << result.err;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
    EXPECT_EQ(dump(), before_);
  }
  static std::string read(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  static void write(const std::filesystem::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
  }
  std::string before_;  // the dump a refused command must leave
};

}  // namespace mw::testing
