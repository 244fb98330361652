// Performances of several dancers (db: Library::create_performance ...) as the command and the viewer show them:
// each dancer's take, title, performers, offset, frames, rate and duration; JSON shared by `performance show
// --json` and GET /api/performances/ID; and the GLB with one figure per dancer (`export performance`).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "db/library.h"
#include "motion/result.h"
#include "workflow/motion_encoding.h"

namespace mw::workflow {

struct PerformanceDancer {
  PerformanceMember member;
  TakeRecord take;
  std::string title;  // "005_02.bvh (Modern dance study)": the take's file and its dance, as the viewer titles it
  bool has_score = false;
  double end_s() const { return member.offset_s + take.duration_s(); }
};

struct PerformanceView {
  PerformanceRecord record;
  std::vector<PerformanceDancer> dancers;  // in dancer order
  double duration_s = 0.0;                 // the latest end of a dancer: its offset plus its take's duration
};

// The performance `ref` names: an id ("2"), else a name ("trio", case-insensitively).
Result<PerformanceRecord> find_performance_ref(const Library& library, std::string_view ref);

// The performance with its dancers' takes, read in one read transaction.
Result<PerformanceView> load_performance_view(const Library& library, const PerformanceRecord& record);
Result<std::vector<PerformanceView>> list_performance_views(const Library& library);

// {"kind": "performance", "id", "name", "notes", "created_at", "duration_s", "dancers": [{"take", "ref", "title",
// "performers", "offset_s", "frames", "frame_rate", "duration_s", "has_score"}]}
nlohmann::ordered_json to_json(const PerformanceView& view);
// {"id", "name", "dancers": N, "duration_s"}
nlohmann::ordered_json summary_json(const PerformanceView& view);

// What export_performance_glb wrote.
struct PerformanceGlb {
  std::string bytes;
  std::vector<std::string> retarget_summaries;  // per dancer; empty for a take on the standard skeleton already
  std::string body_credit;
  double duration_s = 0.0;  // the animation's: the latest offset + (frames - 1) / frame_rate
};

// One GLB with a figure per dancer: each dancer's take retargeted onto the standard skeleton (as `export take
// --format glb` does), posed on the body `encoding.body`, in one animation with every figure's channels, each
// shifted by its offset. A performance without dancers is refused.
Result<PerformanceGlb> export_performance_glb(const Library& library, const PerformanceView& view,
                                              const MotionEncoding& encoding);

// Staff `dancer` of a score of several staves (an LED file's: Score::dancers), as a score of one dancer on its take's
// time: the staff's symbols, turns, holds and marks, shifted back by the dancer's offset (what lies before the
// take's start is cut there), titled "TITLE: NAME". Unsupported symbols name no dancer and stay out.
Score dancer_staff(const Score& score, int dancer, double offset_s);

// Gives each dancer of the performance its staff of `score` (one staff per dancer, in the dancers' order: staff k is
// dancer k's) as its take's score, replacing the take's previous one, all in one transaction. A score whose staves
// do not match the dancers one for one is refused (Invalid), changing nothing. Returns the scores' ids, by dancer.
Result<std::vector<int64_t>> save_performance_score(Library& library, const PerformanceView& view, const Score& score,
                                                    std::string_view file_name);

}  // namespace mw::workflow
