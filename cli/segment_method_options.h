// The segmenter's options as `segment take` and `segment evaluate` read them (cli/segment_command.cpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "segment/segment.h"

namespace CLI {
class Option;
}  // namespace CLI

namespace mw::cli {

struct Context;

struct MethodOptions {
  std::string kind;
  std::string id;
  std::string method = "energy";
  double min_length_s = 0.0;
  double max_length_s = 0.0;
  CLI::Option* min_length = nullptr;  // to tell a given value from the method's default
  CLI::Option* max_length = nullptr;
};

// Registers the positional kind (one of `kinds`) and id, --method, --min-length and --max-length.
void add_method_options(CLI::App* command, MethodOptions& options, const std::vector<std::string>& kinds,
                        const std::string& kind_help);

// The method's defaults with the lengths given; prints the error and returns nullopt.
std::optional<SegmentOptions> parse_segment_options(const Context& context, const MethodOptions& options,
                                                    const std::string& command);

// `take ID` and the options; prints the error and returns nullopt.
std::optional<std::pair<int64_t, SegmentOptions>> parse_method_options(const Context& context,
                                                                       const MethodOptions& options,
                                                                       const std::string& command);

// [{"frame", "time_s"}] of the boundaries.
nlohmann::ordered_json boundaries_json(const std::vector<int>& boundaries, double frame_rate);

// `segment evaluate` (cli/segment_evaluate_command.cpp), registered under `segment`.
void add_segment_evaluate_command(CLI::App* segment, Context& context, Commands& commands);

}  // namespace mw::cli
