// The current time in UTC as archives write it: OAI-PMH response dates, bags' Bagging-Date.
#pragma once

#include <string>

namespace mw {

// The current UTC time formatted by strftime's `format`: "%Y-%m-%dT%H:%M:%SZ" (the default) or "%Y-%m-%d".
std::string utc_now(const char* format = "%Y-%m-%dT%H:%M:%SZ");

}  // namespace mw
