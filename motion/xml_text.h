// Text for XML 1.0 documents (Dublin Core records, OAI-PMH replies, SVG staves), so that a document always parses
// whatever the catalogue holds.
#pragma once

#include <string>
#include <string_view>

namespace mw {

// `text` as XML character data or (`attribute`) an attribute value: markup characters (& < > " ') escaped, the
// characters XML 1.0 forbids (most C0 controls, U+FFFE, U+FFFF) dropped and bytes that are not UTF-8 replaced by
// U+FFFD. A carriage return, and in an attribute a tab or line feed, is written as a reference: a parser would
// otherwise normalise it away and the value would not round-trip.
std::string xml_text(std::string_view text, bool attribute = false);

}  // namespace mw
