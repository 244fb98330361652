// Fuzz target: LED/LINTEL `.lbn` scores. What reads is drawn and written as native JSON, as `laban render` and
// `laban convert` do.
#include <string>
#include <vector>

#include "fuzz/fuzz_support.h"
#include "laban/lbn.h"
#include "laban/native_json.h"
#include "laban/svg_render.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<std::string> warnings;
  auto score = mw::read_lbn(mw::fuzz::as_text(data, size), "fuzz.lbn", {}, &warnings);
  if (!score) return 0;
  const std::string svg = mw::render_svg(*score);
  const std::string json = mw::write_native_json(*score);
  (void)svg;
  (void)json;
  return 0;
}
