// BVH-parse benchmark: MotionWave's reader against a raw fast_float scan of the same bytes (the limit) and against
// three.js's BVHLoader run in Node, measured in one run on the same files, interleaved round by round.
//
// Every file is loaded into memory first (not timed). A round times, in a rotating order, `reps` passes of each
// reader over all files (each after one untimed warm-up pass); one pass is one sample. MB/s is total file bytes
// (10^6 bytes per MB) over the median pass time across all rounds; the ratios are MotionWave's MB/s over the
// other reader's, from the same run. The three.js passes run in a Node subprocess (bench/threejs/bvh_parse.mjs),
// which times its own passes, so Node's start-up and file reading are never counted.
//
// See docs/benchmarks.md. Nothing here asserts a speed: the figures are reported, never checked.

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <thread>
#include <vector>

#include <fast_float/fast_float.h>
#include <nlohmann/json.hpp>

#include "motion/bvh.h"
#include "motion/text_scan.h"

#ifndef MW_SOURCE_DIR
#error "MW_SOURCE_DIR must be defined by the build"
#endif
#ifndef MW_BENCH_THREEJS_DIR
#error "MW_BENCH_THREEJS_DIR must be defined by the build"
#endif
#ifndef MW_BENCH_EXTRA_BVH_DIR
#define MW_BENCH_EXTRA_BVH_DIR ""
#endif

namespace mw {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct BenchOptions {
  std::vector<fs::path> data_dirs;  // searched recursively for *.bvh
  bool default_dirs = true;
  int rounds = 5;
  int reps = 3;
  bool run_threejs = true;
  std::string node = "node";
  fs::path threejs_dir = MW_BENCH_THREEJS_DIR;
  fs::path json_path;
};

struct BvhInput {
  fs::path path;
  std::string bytes;
  std::size_t motion_begin = 0;  // offset of the MOTION keyword
};

enum class Reader { kMotionWave = 0, kRawScan = 1, kThreeJs = 2 };
constexpr int kReaderCount = 3;
constexpr std::array<const char*, kReaderCount> kReaderNames = {"MotionWave read_bvh", "raw fast_float scan",
                                                                "three.js BVHLoader"};
constexpr std::array<const char*, kReaderCount> kReaderKeys = {"motionwave", "raw_scan", "threejs"};

[[noreturn]] void fail(const std::string& message) {
  std::cerr << "bvh_parse_bench: " << message << "\n";
  std::exit(1);
}

void print_usage() {
  std::cout << "usage: bvh_parse_bench [--rounds R] [--reps N] [--data DIR]... [--no-threejs] [--node PATH]\n"
               "                       [--threejs-dir DIR] [--json FILE]\n"
               "  --rounds R       interleaved rounds (default 5)\n"
               "  --reps N         timed passes over all files per reader per round (default 3)\n"
               "  --data DIR       a folder searched recursively for *.bvh (repeatable); without it,\n"
               "                   data/bvh of the source tree and, when it exists, " MW_BENCH_EXTRA_BVH_DIR
               "\n"
               "  --no-threejs     measure MotionWave and the raw scan only\n"
               "  --node PATH      the Node.js executable (default: node on PATH)\n"
               "  --threejs-dir D  folder holding bvh_parse.mjs and its node_modules\n"
               "  --json FILE      also write the result as JSON\n";
}

int parse_positive(std::string_view flag, const char* value) {
  if (value == nullptr) fail(std::string(flag) + " needs a value");
  int result = 0;
  std::string_view text(value);
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), result);
  if (ec != std::errc() || ptr != text.data() + text.size() || result < 1) {
    fail(std::string(flag) + " needs a whole number >= 1, got '" + std::string(text) + "'");
  }
  return result;
}

BenchOptions parse_options(int argc, char** argv) {
  BenchOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg(argv[i]);
    const char* next = i + 1 < argc ? argv[i + 1] : nullptr;
    if (arg == "--rounds") {
      options.rounds = parse_positive(arg, next);
      ++i;
    } else if (arg == "--reps") {
      options.reps = parse_positive(arg, next);
      ++i;
    } else if (arg == "--data") {
      if (next == nullptr) fail("--data needs a folder");
      options.data_dirs.emplace_back(next);
      options.default_dirs = false;
      ++i;
    } else if (arg == "--no-threejs") {
      options.run_threejs = false;
    } else if (arg == "--node") {
      if (next == nullptr) fail("--node needs a path");
      options.node = next;
      ++i;
    } else if (arg == "--threejs-dir") {
      if (next == nullptr) fail("--threejs-dir needs a folder");
      options.threejs_dir = next;
      ++i;
    } else if (arg == "--json") {
      if (next == nullptr) fail("--json needs a file");
      options.json_path = next;
      ++i;
    } else if (arg == "--help" || arg == "-h") {
      print_usage();
      std::exit(0);
    } else {
      print_usage();
      fail("unknown argument '" + std::string(arg) + "'");
    }
  }
  if (options.default_dirs) {
    options.data_dirs.push_back(fs::path(MW_SOURCE_DIR) / "data" / "bvh");
    const fs::path extra(MW_BENCH_EXTRA_BVH_DIR);
    std::error_code ec;
    if (!extra.empty() && fs::is_directory(extra, ec)) options.data_dirs.push_back(extra);
  }
  return options;
}

bool has_bvh_extension(const fs::path& path) { return lower_extension(path) == ".bvh"; }

std::string load_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot open " + path.string());
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return std::move(buffer).str();
}

// Finds "MOTION" at the start of a line; npos if the file has none.
std::size_t find_motion(std::string_view text) {
  std::size_t at = 0;
  while ((at = text.find("MOTION", at)) != std::string_view::npos) {
    if (at == 0 || text[at - 1] == '\n' || text[at - 1] == '\r' || text[at - 1] == ' ' || text[at - 1] == '\t') {
      return at;
    }
    ++at;
  }
  return std::string_view::npos;
}

// All *.bvh under the folders, sorted by path, each distinct content once (the sample folder and the shared
// corpus hold some of the same takes, which would otherwise count twice).
std::vector<BvhInput> collect_inputs(const std::vector<fs::path>& dirs, int& duplicates) {
  std::vector<fs::path> paths;
  for (const fs::path& dir : dirs) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) fail("not a folder: " + dir.string());
    for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec)) {
      if (it->is_regular_file(ec) && has_bvh_extension(it->path())) paths.push_back(it->path());
    }
    if (ec) fail("cannot list " + dir.string() + ": " + ec.message());
  }
  std::sort(paths.begin(), paths.end());

  std::vector<BvhInput> inputs;
  std::multimap<std::size_t, std::size_t> by_hash;  // content hash -> index in inputs
  duplicates = 0;
  for (const fs::path& path : paths) {
    BvhInput input{path, load_bytes(path), 0};
    const std::size_t hash = std::hash<std::string>{}(input.bytes);
    bool seen = false;
    for (auto [it, end] = by_hash.equal_range(hash); it != end; ++it) {
      if (inputs[it->second].bytes == input.bytes) seen = true;
    }
    if (seen) {
      ++duplicates;
      continue;
    }
    input.motion_begin = find_motion(input.bytes);
    if (input.motion_begin == std::string_view::npos) {
      std::cerr << "bvh_parse_bench: skipping " << path.string() << ": no MOTION section\n";
      continue;
    }
    by_hash.emplace(hash, inputs.size());
    inputs.push_back(std::move(input));
  }
  return inputs;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

struct ScanSum {
  double sum = 0.0;
  std::size_t numbers = 0;
};

// The limit: walk the MOTION section's bytes and parse every number with fast_float, summing them. Words
// ("MOTION", "Frames:", "Frame", "Time:") are stepped over; nothing is stored.
ScanSum raw_scan(std::string_view motion) {
  ScanSum out;
  const char* p = motion.data();
  const char* const end = p + motion.size();
  while (p < end) {
    if (is_space(*p)) {
      ++p;
      continue;
    }
    double value = 0.0;
    const auto [ptr, ec] = fast_float::from_chars(p, end, value);
    if (ec == std::errc()) {
      out.sum += value;
      ++out.numbers;
      p = ptr;
    } else {
      while (p < end && !is_space(*p)) ++p;
    }
  }
  return out;
}

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t mid = values.size() / 2;
  return values.size() % 2 ? values[mid] : 0.5 * (values[mid - 1] + values[mid]);
}

// Keeps results observable so no pass can be optimised away.
double g_sink = 0.0;

double motionwave_pass(const std::vector<BvhInput>& inputs) {
  double sink = 0.0;
  for (const BvhInput& input : inputs) {
    Result<ParsedMotion> parsed = read_bvh(input.bytes, input.path.filename().string(), ReadOptions{});
    if (!parsed) fail("MotionWave rejected " + input.path.string() + " during timing: " + parsed.error().message);
    const Motion& motion = parsed->motion;
    sink += motion.frame_count + motion.joint_count;
    if (!motion.root_positions.empty()) sink += motion.root_positions.back();
  }
  return sink;
}

double raw_scan_pass(const std::vector<BvhInput>& inputs) {
  double sink = 0.0;
  for (const BvhInput& input : inputs) {
    sink += raw_scan(std::string_view(input.bytes).substr(input.motion_begin)).sum;
  }
  return sink;
}

std::vector<double> time_passes(int reps, const std::function<double()>& pass) {
  g_sink += pass();  // warm-up, not timed
  std::vector<double> seconds;
  for (int i = 0; i < reps; ++i) {
    const Clock::time_point start = Clock::now();
    g_sink += pass();
    seconds.push_back(seconds_since(start));
  }
  return seconds;
}

std::string shell_quote(std::string_view text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  out += "'";
  return out;
}

// Runs a shell command and returns its standard output, or nullopt if it could not run or exited non-zero.
std::optional<std::string> run_command(const std::string& command) {
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return std::nullopt;
  std::string output;
  std::array<char, 4096> buffer{};
  std::size_t got = 0;
  while ((got = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) output.append(buffer.data(), got);
  const int status = ::pclose(pipe);
  if (status != 0) return std::nullopt;
  return output;
}

struct NodeRun {
  std::size_t bytes = 0;
  std::vector<double> seconds;
  std::vector<std::pair<std::string, std::string>> rejected;  // file, complaint
  std::string three_version;
};

class ThreeJs {
 public:
  ThreeJs(std::string node, fs::path dir) : node_(std::move(node)), dir_(std::move(dir)) {}

  // A clear message when Node or the npm package is missing, instead of a failed subprocess later.
  void check_installed() {
    const std::optional<std::string> version = run_command(shell_quote(node_) + " --version 2>/dev/null");
    if (!version) {
      fail("cannot run Node.js ('" + node_ +
           "'); install Node.js >= 18, pass --node PATH, or pass --no-threejs to skip three.js");
    }
    node_version_ = *version;
    while (!node_version_.empty() && is_space(node_version_.back())) node_version_.pop_back();
    std::error_code ec;
    if (!fs::exists(dir_ / "bvh_parse.mjs", ec)) fail("missing " + (dir_ / "bvh_parse.mjs").string());
    if (!fs::exists(dir_ / "node_modules" / "three" / "package.json", ec)) {
      fail("three.js is not installed in " + dir_.string() + "; run `npm ci` there (bench/run_bvh_parse.sh does)");
    }
  }

  NodeRun run(const fs::path& list_file, int reps) const {
    const std::string command = "cd " + shell_quote(dir_.string()) + " && " + shell_quote(node_) +
                                " bvh_parse.mjs --warmup 1 --reps " + std::to_string(reps) + " --list " +
                                shell_quote(list_file.string());
    const std::optional<std::string> output = run_command(command);
    if (!output) fail("three.js run failed: " + command);
    NodeRun out;
    try {
      const nlohmann::json json = nlohmann::json::parse(*output);
      out.bytes = json.at("bytes").get<std::size_t>();
      out.seconds = json.at("seconds").get<std::vector<double>>();
      out.three_version = json.value("three_version", std::string("unknown"));
      for (const nlohmann::json& entry : json.at("rejected")) {
        out.rejected.emplace_back(entry.at("file").get<std::string>(), entry.at("error").get<std::string>());
      }
    } catch (const nlohmann::json::exception& e) {
      fail(std::string("cannot read the three.js result (") + e.what() + "): " + *output);
    }
    return out;
  }

  const std::string& node_version() const { return node_version_; }

 private:
  std::string node_;
  fs::path dir_;
  std::string node_version_;
};

void write_list(const fs::path& list_file, const std::vector<BvhInput>& inputs) {
  std::ofstream out(list_file);
  if (!out) fail("cannot write " + list_file.string());
  for (const BvhInput& input : inputs) out << fs::absolute(input.path).string() << "\n";
  if (!out) fail("cannot write " + list_file.string());
}

std::string pad(std::string text, std::size_t width, bool left_align) {
  if (text.size() >= width) return text;
  const std::string fill(width - text.size(), ' ');
  return left_align ? text + fill : fill + text;
}

int run(int argc, char** argv) {
  const BenchOptions options = parse_options(argc, argv);

  int duplicates = 0;
  std::vector<BvhInput> inputs = collect_inputs(options.data_dirs, duplicates);
  if (inputs.empty()) fail("no BVH files found");

  // Every reader must read every file, so that all three measure the same bytes: a file one of them rejects is
  // left out of all three, with a message.
  std::vector<BvhInput> accepted;
  for (BvhInput& input : inputs) {
    Result<ParsedMotion> parsed = read_bvh(input.bytes, input.path.filename().string(), ReadOptions{});
    if (parsed) {
      accepted.push_back(std::move(input));
    } else {
      std::cerr << "bvh_parse_bench: MotionWave rejects " << input.path.string()
                << " (left out): " << parsed.error().message << "\n";
    }
  }
  inputs = std::move(accepted);
  if (inputs.empty()) fail("MotionWave read none of the files");

  const fs::path list_file =
      fs::temp_directory_path() / ("mw_bvh_parse_files." + std::to_string(static_cast<long>(::getpid())) + ".txt");
  std::optional<ThreeJs> threejs;
  std::string three_version = "-";
  if (options.run_threejs) {
    threejs.emplace(options.node, options.threejs_dir);
    threejs->check_installed();
    write_list(list_file, inputs);
    // A check run: parse every file once, time nothing.
    const NodeRun check = threejs->run(list_file, 0);
    three_version = check.three_version;
    if (!check.rejected.empty()) {
      std::vector<BvhInput> kept;
      for (BvhInput& input : inputs) {
        const std::string absolute = fs::absolute(input.path).string();
        const bool rejected = std::any_of(check.rejected.begin(), check.rejected.end(),
                                          [&](const auto& entry) { return entry.first == absolute; });
        if (rejected) {
          std::cerr << "bvh_parse_bench: three.js rejects " << input.path.string() << " (left out)\n";
        } else {
          kept.push_back(std::move(input));
        }
      }
      inputs = std::move(kept);
      if (inputs.empty()) fail("three.js read none of the files");
      write_list(list_file, inputs);
    }
  }

  std::size_t total_bytes = 0;
  std::size_t motion_bytes = 0;
  for (const BvhInput& input : inputs) {
    total_bytes += input.bytes.size();
    motion_bytes += input.bytes.size() - input.motion_begin;
  }
  std::size_t numbers = 0;
  for (const BvhInput& input : inputs) {
    numbers += raw_scan(std::string_view(input.bytes).substr(input.motion_begin)).numbers;
  }

  std::cout << "BVH parse benchmark: " << inputs.size() << " files, " << format_fixed(total_bytes / 1e6, 2) << " MB ("
            << format_fixed(100.0 * motion_bytes / total_bytes, 1) << "% in MOTION sections, " << numbers
            << " numbers)";
  if (duplicates > 0) std::cout << ", " << duplicates << " duplicate files counted once";
  std::cout << "\n"
            << options.rounds << " rounds x " << options.reps << " passes per reader, interleaved; "
            << std::thread::hardware_concurrency() << " hardware threads";
  if (threejs) std::cout << "; Node " << threejs->node_version() << ", three " << three_version;
  std::cout << "\n" << std::flush;

  std::array<std::vector<double>, kReaderCount> samples;
  std::array<std::vector<double>, kReaderCount> round_medians;  // seconds, one per round
  const int readers = threejs ? 3 : 2;
  for (int round = 0; round < options.rounds; ++round) {
    for (int k = 0; k < readers; ++k) {
      const auto reader = static_cast<Reader>((round + k) % readers);  // rotate the order round by round
      std::vector<double> seconds;
      switch (reader) {
        case Reader::kMotionWave:
          seconds = time_passes(options.reps, [&] { return motionwave_pass(inputs); });
          break;
        case Reader::kRawScan:
          seconds = time_passes(options.reps, [&] { return raw_scan_pass(inputs); });
          break;
        case Reader::kThreeJs: {
          NodeRun node_run = threejs->run(list_file, options.reps);
          if (node_run.bytes != total_bytes || !node_run.rejected.empty()) {
            fail("three.js measured " + std::to_string(node_run.bytes) + " bytes, expected " +
                 std::to_string(total_bytes));
          }
          seconds = std::move(node_run.seconds);
          break;
        }
      }
      round_medians[static_cast<int>(reader)].push_back(median(seconds));
      auto& all = samples[static_cast<int>(reader)];
      all.insert(all.end(), seconds.begin(), seconds.end());
    }
    std::cerr << "round " << (round + 1) << "/" << options.rounds << " done\n";
  }
  if (threejs) {
    std::error_code ec;
    fs::remove(list_file, ec);
  }

  std::array<double, kReaderCount> mb_per_s{};
  std::array<double, kReaderCount> best_mb_per_s{};
  for (int r = 0; r < readers; ++r) {
    mb_per_s[r] = total_bytes / median(samples[r]) / 1e6;
    best_mb_per_s[r] = total_bytes / *std::min_element(samples[r].begin(), samples[r].end()) / 1e6;
  }

  std::cout << "\n"
            << pad("reader", 22, true) << pad("MB/s (median)", 15, false) << pad("MB/s (best)", 13, false)
            << pad("MotionWave / reader", 21, false) << "\n";
  for (int r = 0; r < readers; ++r) {
    std::cout << pad(kReaderNames[r], 22, true) << pad(format_fixed(mb_per_s[r], 1), 15, false)
              << pad(format_fixed(best_mb_per_s[r], 1), 13, false)
              << pad(format_fixed(mb_per_s[0] / mb_per_s[r], 2), 21, false) << "\n";
  }
  // The ratio within each round, to show how far the machine's noise moves it.
  const auto round_ratios = [&](int other) {
    std::vector<double> ratios;
    for (int round = 0; round < options.rounds; ++round) {
      ratios.push_back(round_medians[other][round] / round_medians[0][round]);
    }
    return ratios;
  };
  const auto range = [](const std::vector<double>& values, int digits) {
    const auto [low, high] = std::minmax_element(values.begin(), values.end());
    return "median " + format_fixed(median(values), digits) + ", " + format_fixed(*low, digits) + " to " +
           format_fixed(*high, digits);
  };
  const double vs_raw = mb_per_s[0] / mb_per_s[1];
  const std::vector<double> vs_raw_rounds = round_ratios(1);
  std::cout << "\nMotionWave / raw scan = " << format_fixed(vs_raw, 2)
            << " (target >= 0.5: " << (vs_raw >= 0.5 ? "met" : "not met") << "; per round " << range(vs_raw_rounds, 2)
            << ")\n";
  double vs_three = 0.0;
  std::vector<double> vs_three_rounds;
  if (threejs) {
    vs_three = mb_per_s[0] / mb_per_s[2];
    vs_three_rounds = round_ratios(2);
    std::cout << "MotionWave / three.js = " << format_fixed(vs_three, 1)
              << "x (target >= 30x: " << (vs_three >= 30 ? "met" : "not met") << "; per round "
              << range(vs_three_rounds, 1) << ")\n";
  }

  if (!options.json_path.empty()) {
    nlohmann::json json;
    json["files"] = nlohmann::json::array();
    for (const BvhInput& input : inputs) {
      json["files"].push_back({{"path", input.path.string()}, {"bytes", input.bytes.size()}});
    }
    json["bytes"] = total_bytes;
    json["motion_bytes"] = motion_bytes;
    json["numbers"] = numbers;
    json["duplicates_skipped"] = duplicates;
    json["rounds"] = options.rounds;
    json["reps"] = options.reps;
    json["hardware_threads"] = std::thread::hardware_concurrency();
    if (threejs) {
      json["node_version"] = threejs->node_version();
      json["three_version"] = three_version;
    }
    for (int r = 0; r < readers; ++r) {
      json["readers"][kReaderKeys[r]] = {{"name", kReaderNames[r]},
                                         {"seconds", samples[r]},
                                         {"mb_per_s_median", mb_per_s[r]},
                                         {"mb_per_s_best", best_mb_per_s[r]}};
    }
    json["ratios"]["motionwave_over_raw_scan"] = vs_raw;
    json["ratios"]["motionwave_over_raw_scan_per_round"] = vs_raw_rounds;
    if (threejs) {
      json["ratios"]["motionwave_over_threejs"] = vs_three;
      json["ratios"]["motionwave_over_threejs_per_round"] = vs_three_rounds;
    }
    json["checksum"] = g_sink;
    std::ofstream out(options.json_path);
    out << json.dump(2) << "\n";
    if (!out) fail("cannot write " + options.json_path.string());
    std::cout << "result written to " << options.json_path.string() << "\n";
  }
  return 0;
}

}  // namespace
}  // namespace mw

int main(int argc, char** argv) { return mw::run(argc, argv); }
