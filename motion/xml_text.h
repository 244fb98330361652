// Text for XML 1.0 documents (Dublin Core records, OAI-PMH replies, SVG staves): escaped, and without the
// characters XML 1.0 forbids (C0 controls other than tab, line feed and carriage return), which no parser accepts.
#pragma once

#include <string>
#include <string_view>

namespace mw {

// `text` (UTF-8) as XML character data or an attribute value: & < > " ' escaped, forbidden characters dropped.
std::string xml_text(std::string_view text);

}  // namespace mw
