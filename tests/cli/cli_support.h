// Running the motionwave binary from tests: exit status, standard output and standard error.
#pragma once

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "common/test_data.h"

namespace mw::testing {

struct RunResult {
  int status = -1;
  std::string out;
  std::string err;
};

inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

inline RunResult run_motionwave(const std::vector<std::string>& args, const std::filesystem::path& work_dir,
                                const std::string& environment = "") {
  const std::filesystem::path err_file = work_dir / "stderr.txt";
  std::string command =
      "cd " + shell_quote(work_dir.string()) + " && " + environment + " " + shell_quote(MW_MOTIONWAVE_BIN);
  for (const std::string& arg : args) command += " " + shell_quote(arg);
  command += " 2>" + shell_quote(err_file.string()) + " </dev/null";
  RunResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return result;
  char buffer[65536];
  size_t n = 0;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) result.out.append(buffer, n);
  const int raw = pclose(pipe);
  result.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream err(err_file);
  std::stringstream text;
  text << err.rdbuf();
  result.err = text.str();
  return result;
}

// A test with its own scratch folder and library file, running motionwave on it.
// Runs SQL on the library file directly through SQLite (damage the tests then look for), failing on an error.
inline void raw_sql(const std::string& library, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(library.c_str(), &db), SQLITE_OK);
  char* message = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message);
  const std::string text = message ? message : "";
  sqlite3_free(message);
  sqlite3_close(db);
  ASSERT_EQ(rc, SQLITE_OK) << text;
}

class LibraryCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_dir("cli");
    library_ = (dir_ / "lib.db").string();
  }
  // Only `init` creates a library, so the first import of a test runs it first, as a user does.
  RunResult run(std::vector<std::string> args) {
    if (!args.empty() && args[0] == "import" && !std::filesystem::exists(library_)) {
      const RunResult init = run_motionwave({"--library", library_, "init"}, dir_);
      EXPECT_EQ(init.status, 0) << init.err;
    }
    args.insert(args.begin(), {"--library", library_});
    return run_motionwave(args, dir_);
  }
  // Runs with --json, expects `expected_status` and a JSON document on standard output.
  nlohmann::json run_json(std::vector<std::string> args, int expected_status = 0) {
    args.push_back("--json");
    const RunResult result = run(args);
    EXPECT_EQ(result.status, expected_status) << result.err;
    nlohmann::json document = nlohmann::json::parse(result.out, nullptr, false);
    EXPECT_FALSE(document.is_discarded()) << "not JSON: " << result.out;
    return document;
  }
  std::filesystem::path dir_;
  std::string library_;
};

}  // namespace mw::testing
