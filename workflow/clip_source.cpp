#include "workflow/clip_source.h"

#include <charconv>

#include "motion/motion_file.h"
#include "workflow/library_item.h"

namespace mw::workflow {
namespace {

template <class Int>
std::optional<Int> parse_whole_number(std::string_view text) {
  Int value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size() || value < 0) return std::nullopt;
  return value;
}

}  // namespace

bool is_library_ref(std::string_view text) { return text.starts_with("clip:") || text.starts_with("take:"); }

Result<ClipRef> parse_clip_ref(std::string_view text) {
  ClipRef ref;
  ref.text = std::string(text);
  if (!is_library_ref(text)) {
    ref.file = ref.text;
    return ref;
  }
  const bool is_clip = text.starts_with("clip:");
  ref.kind = is_clip ? ClipRef::Kind::Clip : ClipRef::Kind::Take;
  const std::string_view rest = text.substr(5);
  const size_t colon = rest.find(':');
  const auto id = parse_whole_number<int64_t>(rest.substr(0, colon));
  if (!id || *id == 0) return Error{"'" + ref.text + "' is not clip:ID, take:ID or take:ID:BEGIN-END"};
  ref.id = *id;
  if (colon != std::string_view::npos) {
    const std::string_view frames = rest.substr(colon + 1);
    const size_t dash = frames.find('-');
    const auto begin = dash == std::string_view::npos ? std::nullopt : parse_whole_number<int>(frames.substr(0, dash));
    const auto end = dash == std::string_view::npos ? std::nullopt : parse_whole_number<int>(frames.substr(dash + 1));
    if (is_clip || !begin || !end) return Error{"'" + ref.text + "': the frame range is BEGIN-END, e.g. take:3:0-240"};
    ref.range = FrameRange{*begin, *end};
  }
  return ref;
}

Result<LibraryItem> find_referenced_item(const Library& library, const ClipRef& ref) {
  switch (ref.kind) {
    case ClipRef::Kind::File:
      return Error{"'" + ref.text + "' is a file, not a take or clip of the library"};
    case ClipRef::Kind::Clip:
      return find_library_item(library, ScoreOwner{ScoreOwner::Kind::Clip, ref.id});
    case ClipRef::Kind::Take:
      break;
  }
  return ref.range ? find_take_range(library, ref.id, *ref.range)
                   : find_library_item(library, ScoreOwner{ScoreOwner::Kind::Take, ref.id});
}

Result<SourceClip> load_clip_source(const ClipRef& ref, const LibraryAccess& library_access) {
  if (ref.kind == ClipRef::Kind::File) {
    MW_ASSIGN_OR_RETURN(ParsedMotion parsed, read_skeleton_motion(ref.file));
    return SourceClip{ref.file.filename().string(), std::move(parsed.skeleton), std::move(parsed.motion), std::nullopt};
  }
  const Library* library = library_access ? library_access() : nullptr;
  if (!library) return Error{"no library"};
  MW_ASSIGN_OR_RETURN(const LibraryItem item, find_referenced_item(*library, ref));
  auto parsed = load_item_motion(*library, item);
  if (!parsed) {
    // A clip or range the motion cannot be cut to is the reference's fault: say which one.
    return ref.kind == ClipRef::Kind::Clip || ref.range ? with_context(ref.text + ": ", parsed.error())
                                                        : parsed.error();
  }
  MW_ASSIGN_OR_RETURN(std::optional<Score> score, find_item_score(*library, item));
  return SourceClip{ref.text, std::move(parsed->skeleton), std::move(parsed->motion), std::move(score)};
}

Result<SourceClip> resolve_clip_source(std::string_view text, const LibraryAccess& library) {
  MW_ASSIGN_OR_RETURN(const ClipRef ref, parse_clip_ref(text));
  return load_clip_source(ref, library);
}

}  // namespace mw::workflow
