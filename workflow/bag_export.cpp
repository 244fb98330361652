#include "workflow/bag_export.h"

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "laban/labanotationsuite_json.h"
#include "laban/native_json.h"
#include "motion/motion_file.h"
#include "motion/units.h"
#include "workflow/composition.h"
#include "workflow/json_records.h"
#include "workflow/motion_credit.h"

namespace mw::workflow {
namespace {

using Json = nlohmann::ordered_json;
constexpr std::string_view kBagFormat = "motionwave-bag";
constexpr int kBagFormatVersion = 1;

std::string owner_name(const ScoreOwner& owner) {
  return (owner.kind == ScoreOwner::Kind::Take ? "take-" : "clip-") + std::to_string(owner.id);
}

// What goes into a bag, gathered from the library before anything is encoded.
struct BagContents {
  std::vector<int64_t> takes;
  std::vector<int64_t> compositions;
};

Result<std::vector<int64_t>> composition_takes(const Library& library, int64_t id) {
  MW_ASSIGN_OR_RETURN(const std::vector<CompositionSource> pins, library.composition_sources(id));
  std::vector<int64_t> takes;
  for (const CompositionSource& pin : pins) takes.push_back(pin.take_id);
  if (!takes.empty()) return takes;
  MW_ASSIGN_OR_RETURN(const StoredRecipe stored, load_composition_recipe(library, id));
  return recipe_take_ids(library, stored.recipe);
}

Result<BagContents> select_contents(const Library& library, const BagSelection& selection) {
  BagContents contents;
  MW_ASSIGN_OR_RETURN(const std::vector<CompositionRecord> compositions, library.list_compositions());
  if (selection.kind == BagSelection::Kind::Take) {
    MW_TRY(library.get_take(selection.id));
    contents.takes = {selection.id};
  } else if (selection.kind == BagSelection::Kind::Dance) {
    MW_ASSIGN_OR_RETURN(const DanceRecord dance, library.get_dance(selection.id));
    MW_ASSIGN_OR_RETURN(const std::vector<TakeRecord> takes, library.list_takes(TakeFilter{{}, {}, dance.info.title}));
    for (const TakeRecord& take : takes) contents.takes.push_back(take.id);
  } else if (selection.kind == BagSelection::Kind::Composition) {
    MW_TRY(library.get_composition(selection.id));
    MW_ASSIGN_OR_RETURN(contents.takes, composition_takes(library, selection.id));
    contents.compositions = {selection.id};
  } else {
    MW_ASSIGN_OR_RETURN(const std::vector<TakeRecord> takes, library.list_takes());
    for (const TakeRecord& take : takes) contents.takes.push_back(take.id);
  }
  std::sort(contents.takes.begin(), contents.takes.end());
  contents.takes.erase(std::unique(contents.takes.begin(), contents.takes.end()), contents.takes.end());
  if (selection.kind == BagSelection::Kind::Composition) return contents;
  // The compositions made only of the bag's takes travel with them.
  const std::set<int64_t> in_bag(contents.takes.begin(), contents.takes.end());
  for (const CompositionRecord& composition : compositions) {
    auto takes = composition_takes(library, composition.id);
    if (takes && !takes->empty() &&
        std::all_of(takes->begin(), takes->end(), [&](int64_t id) { return in_bag.count(id) > 0; })) {
      contents.compositions.push_back(composition.id);
    }
  }
  return contents;
}

Json pin_json(const CompositionSource& pin) {
  Json json = {{"position", pin.position},
               {"ref", pin.ref},
               {"take", pin.take_id},
               {"clip", pin.clip_id ? Json(*pin.clip_id) : Json(nullptr)},
               {"begin_frame", pin.begin_frame},
               {"end_frame", pin.end_frame},
               {"motion_sha256", pin.motion_sha256}};
  json["score_json"] = pin.score_json ? Json(*pin.score_json) : Json(nullptr);
  return json;
}

// A take's originals, record, clips and scores into the payload and the catalogue document.
Status add_take(const Library& library, int64_t take_id, const std::vector<StoredScore>& scores,
                std::vector<BagFile>& payload, Json& catalogue, std::vector<DcRecord>& dc) {
  MW_ASSIGN_OR_RETURN(const TakeRecord take, library.get_take(take_id));
  const std::string folder = "takes/" + std::to_string(take.id) + "/";
  MW_ASSIGN_OR_RETURN(std::string original, library.original_bytes(take.id));
  Json files = Json::array({folder + take.source_name});
  payload.push_back({folder + take.source_name, std::move(original)});
  MW_ASSIGN_OR_RETURN(std::vector<StoredFile> companions, library.companion_files(take.id));
  for (StoredFile& file : companions) {
    files.push_back(folder + file.name);
    payload.push_back({folder + file.name, std::move(file.bytes)});
  }
  std::optional<DanceRecord> dance;
  if (take.dance_id) {
    MW_ASSIGN_OR_RETURN(dance, library.get_dance(*take.dance_id));
  }
  MW_ASSIGN_OR_RETURN(DcRecord record, dublin_core_record(library, "take:" + std::to_string(take.id), {}));
  dc.push_back(std::move(record));
  Json take_record = to_json(take);
  if (take.kind == TakeKind::Marker) {
    // How its tracks were gap-filled, so that a restore fills them again the same way.
    MW_ASSIGN_OR_RETURN(const StoredMarkers markers, library.load_markers(take.id));
    take_record["gap_fill"] = Json::parse(markers.gap_fill_json, nullptr, false);
  }
  catalogue["takes"].push_back(
      {{"record", take_record}, {"dance", dance ? to_json(*dance) : Json(nullptr)}, {"files", files}});
  MW_ASSIGN_OR_RETURN(const std::vector<ClipRecord> clips, library.list_clips(ClipFilter{take.id, {}, {}}));
  std::vector<ScoreOwner> owners = {{ScoreOwner::Kind::Take, take.id}};
  for (const ClipRecord& clip : clips) {
    catalogue["clips"].push_back(to_json(clip, take.frame_rate));
    owners.push_back({ScoreOwner::Kind::Clip, clip.id});
  }
  for (const ScoreOwner& owner : owners) {
    const auto stored = std::find_if(scores.begin(), scores.end(), [&](const StoredScore& s) {
      return s.owner.kind == owner.kind && s.owner.id == owner.id;
    });
    if (stored == scores.end()) continue;
    const std::string base = "scores/" + owner_name(owner);
    payload.push_back({base + ".json", write_native_json(stored->score)});
    payload.push_back({base + ".labanotationsuite.json", write_labanotationsuite_json(stored->score)});
    catalogue["scores"].push_back({{"owner", owner_name(owner)},
                                   {"source", stored->source},
                                   {"native", base + ".json"},
                                   {"labanotationsuite", base + ".labanotationsuite.json"}});
  }
  return {};
}

Status add_composition(const Library& library, int64_t id, std::vector<BagFile>& payload, Json& catalogue) {
  MW_ASSIGN_OR_RETURN(const CompositionRecord record, library.get_composition(id));
  MW_ASSIGN_OR_RETURN(const std::vector<CompositionSource> pins, library.composition_sources(id));
  const std::string file = "compositions/" + std::to_string(id) + ".json";
  payload.push_back({file, record.recipe_json});
  Json pin_list = Json::array();
  for (const CompositionSource& pin : pins) pin_list.push_back(pin_json(pin));
  catalogue["compositions"].push_back({{"id", id}, {"name", record.name}, {"recipe", file}, {"pins", pin_list}});
  return {};
}

// bag-info.txt: who made the bag, and the Dublin Core title, creators, dates and rights of what it holds.
BagInfo bag_info(const BagSelection& selection, const std::vector<DcRecord>& dc, const Library& library,
                 const DcOptions& options) {
  BagInfo info = {{"Source-Organization", options.publisher.empty() ? "MotionWave library" : options.publisher}};
  const char* kinds[] = {"take", "dance", "composition", "library"};
  const std::string what = kinds[static_cast<int>(selection.kind)];
  info.push_back({"External-Identifier", selection.kind == BagSelection::Kind::All
                                             ? library.path().filename().string()
                                             : what + ":" + std::to_string(selection.id)});
  info.push_back({"External-Description", "MotionWave " + what +
                                              " bag: originals, catalogue records (JSON and "
                                              "Dublin Core XML), clips, scores and compositions (docs/archival.md)"});
  // The dances' records first: a dance's bag is titled by the dance, then by its takes.
  std::vector<const DcRecord*> records;
  for (const bool dances : {true, false}) {
    for (const DcRecord& record : dc) {
      if ((record.kind == RecordStamp::Kind::Dance) == dances) records.push_back(&record);
    }
  }
  std::set<std::string> seen;
  for (const char* term : {"dc:title", "dc:creator", "dc:date", "dc:rights"}) {
    for (const DcRecord* record_pointer : records) {
      const DcRecord& record = *record_pointer;
      for (const DcStatement& statement : record.statements) {
        if (statement.term != term || !seen.insert(statement.term + statement.value).second) continue;
        std::string label = std::string("DC-") + char(std::toupper(term[3])) + std::string(term + 4);
        info.push_back({label, statement.value});
      }
    }
  }
  return info;
}

}  // namespace

Result<Bag> make_library_bag(const Library& library, const BagSelection& selection, const DcOptions& options) {
  Bag bag;
  const auto read = [&]() -> Status {
    MW_ASSIGN_OR_RETURN(const BagContents contents, select_contents(library, selection));
    Json catalogue = {{"format", kBagFormat},   {"version", kBagFormatVersion}, {"takes", Json::array()},
                      {"clips", Json::array()}, {"scores", Json::array()},      {"compositions", Json::array()}};
    std::vector<DcRecord> dc;
    MW_ASSIGN_OR_RETURN(const std::vector<StoredScore> scores, library.list_scores());  // once, not per take
    for (const int64_t take : contents.takes) MW_TRY(add_take(library, take, scores, bag.payload, catalogue, dc));
    for (const int64_t id : contents.compositions) MW_TRY(add_composition(library, id, bag.payload, catalogue));
    std::set<int64_t> dances;
    for (const Json& take : catalogue["takes"]) {
      if (!take["dance"].is_null()) dances.insert(take["dance"]["id"].get<int64_t>());
    }
    for (const int64_t id : dances) {
      MW_ASSIGN_OR_RETURN(const DanceRecord dance, library.get_dance(id));
      std::vector<int64_t> takes;
      for (const Json& take : catalogue["takes"]) {
        if (!take["dance"].is_null() && take["dance"]["id"] == id) takes.push_back(take["record"]["id"]);
      }
      dc.push_back(dublin_core_of_dance(dance, takes, options));
    }
    bag.payload.push_back({"catalogue.json", catalogue.dump(2, ' ', false, Json::error_handler_t::replace) + "\n"});
    bag.payload.push_back({"catalogue.xml", dc_xml(dc)});
    bag.info = bag_info(selection, dc, library, options);
    return {};
  };
  MW_TRY(library.read_transaction(read));
  std::sort(bag.payload.begin(), bag.payload.end(), [](const BagFile& a, const BagFile& b) { return a.path < b.path; });
  return bag;
}

}  // namespace mw::workflow
