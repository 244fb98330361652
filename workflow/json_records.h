// Catalogue records and query results as JSON objects, shared by the command's --json output and the viewer's API
// (one encoder, so both print the same fields).
#pragma once

#include <nlohmann/json.hpp>

#include "compose/composition.h"
#include "compose/seam_quality.h"
#include "db/records.h"
#include "index/pose_index.h"

namespace mw {

nlohmann::ordered_json to_json(const TakeRecord& take);
// Each original's last fixity check: [{"file", "checked_at" (null when never), "outcome" ("pass", "fail",
// "never verified")}], the imported file first, then its companions.
nlohmann::ordered_json last_fixity_json(const TakeRecord& take, const std::vector<FixityEvent>& events);
// A record's archive and local fields (RecordField) as a JSON array, each marked local or not.
nlohmann::ordered_json fields_json(const std::vector<RecordField>& fields, bool of_dance);
nlohmann::ordered_json to_json(const DanceRecord& dance);
nlohmann::ordered_json to_json(const ClipRecord& clip, double frame_rate);
// A full-text search hit (`search --json`, the viewer's /api/search).
nlohmann::ordered_json to_json(const SearchHit& hit);
// A pose-query match (`query pose --json`, the viewer's pose query).
nlohmann::ordered_json to_json(const PoseMatch& match);
// One join of a composition: the clip, policy, blend, feet, frames, join frames, alignment and transition
// (`compose --json`, `export composition --json`, the viewer's compose results and compositions).
nlohmann::ordered_json to_json(const JoinReport& join);
// A seam's quality figures (`compose --report --json`), named as compose/seam_report.h lists them.
nlohmann::ordered_json to_json(const SeamQuality& seam);

}  // namespace mw
