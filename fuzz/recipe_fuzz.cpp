// Fuzz target: a composition recipe (JSON), as `compose --recipe` and the viewer's stored compositions read it. What
// reads is written back and must read again.
#include <cstdlib>
#include <string>

#include "compose/recipe.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto recipe = mw::read_recipe(mw::fuzz::as_text(data, size), "fuzz.json");
  if (!recipe) return 0;
  const std::string written = mw::write_recipe(*recipe);
  auto again = mw::read_recipe(written, "fuzz-written.json");
  if (!again) std::abort();  // what write_recipe writes, read_recipe must read
  return 0;
}
