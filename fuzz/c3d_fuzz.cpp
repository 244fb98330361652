// Fuzz target: C3D files. Each input is read as it is and again as each of the three processor types (Intel, DEC,
// MIPS: the byte the header's parameter block number points to), so every mutation reaches all three byte orders. A
// capture that reads must hold as many samples as its counts say.
#include <cstdlib>
#include <string>

#include "fuzz/fuzz_support.h"
#include "motion/c3d.h"

namespace {

void read_and_check(std::string_view bytes) {
  auto capture = mw::read_c3d(bytes, "fuzz.c3d");
  if (!capture) return;
  const size_t samples = static_cast<size_t>(capture->frame_count) * static_cast<size_t>(capture->marker_count());
  if (capture->samples.size() != samples || capture->positions.size() != 3 * samples ||
      capture->residuals_m.size() != samples || capture->descriptions.size() != capture->marker_names.size() ||
      capture->frame_count <= 0 || capture->marker_count() <= 0) {
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes = mw::fuzz::as_text(data, size);
  read_and_check(bytes);
  if (size < 2) return 0;
  const size_t processor_at = (static_cast<size_t>(data[0]) - 1) * 512 + 3;
  if (data[0] == 0 || processor_at >= size) return 0;
  std::string copy(bytes);
  for (char processor : {84, 85, 86}) {
    if (copy[processor_at] == processor) continue;
    copy[processor_at] = processor;
    read_and_check(copy);
  }
  return 0;
}
