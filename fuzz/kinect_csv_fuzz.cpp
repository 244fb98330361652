// Fuzz target: Kinect v2 CSV captures. What reads is resampled and notated, as `laban generate --file x.csv` does.
#include <string>
#include <vector>

#include "fuzz/fuzz_support.h"
#include "laban/generate.h"
#include "motion/kinect_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto capture = mw::read_kinect_csv(mw::fuzz::as_text(data, size), "fuzz.csv");
  if (!capture) return 0;
  std::vector<std::string> warnings;
  auto score = mw::generate_score(*capture, {}, &warnings);
  (void)score;
  return 0;
}
