// Fuzz target: the native score JSON. What reads is drawn, written and read again.
#include <string>

#include "fuzz/fuzz_support.h"
#include "laban/native_json.h"
#include "laban/svg_render.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto score = mw::read_native_json(mw::fuzz::as_text(data, size), "fuzz.json");
  if (!score) return 0;
  const std::string svg = mw::render_svg(*score);
  const std::string json = mw::write_native_json(*score);
  auto again = mw::read_native_json(json, "fuzz-written.json");
  (void)svg;
  (void)again;
  return 0;
}
