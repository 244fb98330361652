// Until the workflow library (issue 9) is merged, the viewer cannot compose or replay compositions: these say so.
// view/api_compose.cpp replaces this file when it is.
#include "view/api.h"

namespace mw::view {

nlohmann::ordered_json ComposedMotion::info(const std::string& kind, int64_t id) const {
  return {
      {"kind", kind}, {"id", id}, {"name", name}, {"frames", motion.frame_count}, {"frame_rate", motion.frame_rate}};
}

Result<const ComposedMotion*> LibraryApi::composition_motion(int64_t id) {
  return Error{"composition " + std::to_string(id) + ": this build cannot replay compositions in the viewer yet"};
}

Reply LibraryApi::compose(const std::string&) {
  return error_reply(501, "this build cannot compose in the viewer yet (use motionwave compose)");
}

}  // namespace mw::view
