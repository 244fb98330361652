// Fuzz target: the import manifest (CSV from a spreadsheet).
#include "workflow/manifest.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto rows = mw::workflow::parse_manifest(mw::fuzz::as_text(data, size), "fuzz.csv", "/fuzz");
  (void)rows;
  return 0;
}
