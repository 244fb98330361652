// Fuzz target: Acclaim ASF and AMC. An input holding the line `%%AMC%%` is an ASF (before it) and an AMC (after
// it); any other input is an ASF read with a one-frame AMC of the root alone.
#include <string_view>

#include "fuzz/fuzz_support.h"
#include "motion/asf_amc.h"

namespace {

constexpr std::string_view kSeparator = "\n%%AMC%%\n";
constexpr std::string_view kRootOnlyAmc = ":FULLY-SPECIFIED\n:DEGREES\n1\nroot 0 0 0 0 0 0\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text = mw::fuzz::as_text(data, size);
  const size_t split = text.find(kSeparator);
  if (split == std::string_view::npos) {
    auto parsed = mw::read_asf_amc(text, "fuzz.asf", kRootOnlyAmc, "fuzz.amc");
    (void)parsed;
    return 0;
  }
  auto parsed = mw::read_asf_amc(text.substr(0, split), "fuzz.asf", text.substr(split + kSeparator.size()), "fuzz.amc");
  (void)parsed;
  return 0;
}
