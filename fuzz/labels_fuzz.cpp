// Fuzz target: segment boundary labels (CSV), as `segment evaluate` reads a file of trials and of one trial.
#include "fuzz/fuzz_support.h"
#include "segment/evaluate.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text = mw::fuzz::as_text(data, size);
  auto trials = mw::parse_trial_labels(text, "fuzz.csv");
  (void)trials;
  auto one = mw::parse_boundary_labels(text, "fuzz.csv");
  (void)one;
  return 0;
}
