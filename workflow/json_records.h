// Catalogue records and query results as JSON objects, shared by the command's --json output and the viewer's API
// (one encoder, so both print the same fields).
#pragma once

#include <nlohmann/json.hpp>

#include "db/records.h"
#include "index/pose_index.h"

namespace mw {

nlohmann::ordered_json to_json(const TakeRecord& take);
nlohmann::ordered_json to_json(const DanceRecord& dance);
nlohmann::ordered_json to_json(const ClipRecord& clip, double frame_rate);
// A full-text search hit (`search --json`, the viewer's /api/search).
nlohmann::ordered_json to_json(const SearchHit& hit);
// A pose-query match (`query pose --json`, the viewer's pose query).
nlohmann::ordered_json to_json(const PoseMatch& match);

}  // namespace mw
