// Fuzz target: Qualisys TSV exports. A capture that reads must hold as many samples as its counts say.
#include <cstdlib>

#include "fuzz/fuzz_support.h"
#include "motion/qualisys_tsv.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto capture = mw::read_qualisys_tsv(mw::fuzz::as_text(data, size), "fuzz.tsv");
  if (!capture) return 0;
  const size_t samples = static_cast<size_t>(capture->frame_count) * static_cast<size_t>(capture->marker_count());
  if (capture->samples.size() != samples || capture->positions.size() != 3 * samples || capture->frame_count <= 0 ||
      capture->marker_count() <= 0) {
    std::abort();
  }
  return 0;
}
