// Fuzz target: the symbol query language (`query laban QUERY`, `GET /api/query/laban?q=`). What parses is matched
// against a small score with a step, an arm gesture and a turn of time between them.
#include "fuzz/fuzz_support.h"
#include "laban/query.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto query = mw::parse_query(mw::fuzz::as_text(data, size));
  if (!query) return 0;
  mw::Score score;
  score.symbols.push_back({mw::BodyPart::SupportLeft, mw::Direction::Place, mw::Level::Middle, 0.0, 1.0, 0});
  score.symbols.push_back({mw::BodyPart::ArmUpperRight, mw::Direction::Forward, mw::Level::High, 0.5, 1.0, 0});
  score.symbols.push_back({mw::BodyPart::SupportRight, mw::Direction::Forward, mw::Level::Low, 1.0, 1.0, 0});
  auto matches = mw::match_query(*query, score);
  (void)matches;
  return 0;
}
