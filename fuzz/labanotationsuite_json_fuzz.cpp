// Fuzz target: LabanotationSuite (and MoRTE) JSON scores. What reads is drawn and written back, as
// `laban render --file` and `laban convert` do (a huge start time once made the drawing run out of memory).
#include <string>
#include <vector>

#include "fuzz/fuzz_support.h"
#include "laban/labanotationsuite_json.h"
#include "laban/svg_render.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<std::string> warnings;
  auto score = mw::read_labanotationsuite_json(mw::fuzz::as_text(data, size), "fuzz.json", &warnings);
  if (!score) return 0;
  const std::string svg = mw::render_svg(*score);
  const std::string json = mw::write_labanotationsuite_json(*score);
  (void)svg;
  (void)json;
  return 0;
}
