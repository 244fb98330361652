#include "workflow/performance.h"

#include <algorithm>
#include <charconv>

#include "body/glb_export.h"
#include "workflow/motion_credit.h"

namespace mw::workflow {

Result<PerformanceRecord> find_performance_ref(const Library& library, std::string_view ref) {
  int64_t id = 0;
  const auto [end, ec] = std::from_chars(ref.data(), ref.data() + ref.size(), id);
  if (!ref.empty() && ec == std::errc() && end == ref.data() + ref.size()) {
    if (id <= 0)
      return Error{"'" + std::string(ref) + "' is not a performance id (a positive whole number)", ErrorKind::Invalid};
    return library.get_performance(id);
  }
  return library.find_performance(ref);
}

namespace {

Result<PerformanceView> view_of(const Library& library, const PerformanceRecord& record) {
  PerformanceView view;
  view.record = record;
  for (const PerformanceMember& member : record.members) {
    PerformanceDancer dancer;
    dancer.member = member;
    MW_ASSIGN_OR_RETURN(dancer.take, library.get_take(member.take_id));
    dancer.title =
        dancer.take.source_name + (dancer.take.dance_title.empty() ? "" : " (" + dancer.take.dance_title + ")");
    MW_ASSIGN_OR_RETURN(const std::optional<Score> score,
                        library.load_score(ScoreOwner{ScoreOwner::Kind::Take, member.take_id}));
    dancer.has_score = score.has_value();
    view.duration_s = std::max(view.duration_s, dancer.end_s());
    view.dancers.push_back(std::move(dancer));
  }
  return view;
}

}  // namespace

Result<PerformanceView> load_performance_view(const Library& library, const PerformanceRecord& record) {
  std::optional<PerformanceView> view;
  MW_TRY(library.read_transaction([&]() -> Status {
    MW_ASSIGN_OR_RETURN(PerformanceView read, view_of(library, record));
    view = std::move(read);
    return {};
  }));
  return std::move(*view);
}

Result<std::vector<PerformanceView>> list_performance_views(const Library& library) {
  std::vector<PerformanceView> views;
  MW_TRY(library.read_transaction([&]() -> Status {
    MW_ASSIGN_OR_RETURN(const std::vector<PerformanceRecord> records, library.list_performances());
    for (const PerformanceRecord& record : records) {
      MW_ASSIGN_OR_RETURN(PerformanceView view, view_of(library, record));
      views.push_back(std::move(view));
    }
    return {};
  }));
  return views;
}

nlohmann::ordered_json to_json(const PerformanceView& view) {
  nlohmann::ordered_json dancers = nlohmann::ordered_json::array();
  for (const PerformanceDancer& dancer : view.dancers) {
    dancers.push_back({{"take", dancer.take.id},
                       {"ref", "take:" + std::to_string(dancer.take.id)},
                       {"title", dancer.title},
                       {"performers", dancer.take.performers},
                       {"offset_s", dancer.member.offset_s},
                       {"frames", dancer.take.frame_count},
                       {"frame_rate", dancer.take.frame_rate},
                       {"duration_s", dancer.take.duration_s()},
                       {"has_score", dancer.has_score}});
  }
  return {{"kind", "performance"},
          {"id", view.record.id},
          {"name", view.record.name},
          {"notes", view.record.notes},
          {"created_at", view.record.created_at},
          {"duration_s", view.duration_s},
          {"dancers", dancers}};
}

nlohmann::ordered_json summary_json(const PerformanceView& view) {
  return {{"id", view.record.id},
          {"name", view.record.name},
          {"dancers", view.dancers.size()},
          {"duration_s", view.duration_s}};
}

Result<PerformanceGlb> export_performance_glb(const Library& library, const PerformanceView& view,
                                              const MotionEncoding& encoding) {
  const std::string label = "performance " + std::to_string(view.record.id) + " (" + view.record.name + ")";
  if (view.dancers.empty()) return Error{label + " has no dancers; add takes with 'performance edit --add'"};
  MW_ASSIGN_OR_RETURN(const BodyRecord body, library.get_body(encoding.body));
  MW_ASSIGN_OR_RETURN(const std::string body_bytes, library.body_glb(encoding.body));
  MW_ASSIGN_OR_RETURN(const GlbBody glb_body, GlbBody::parse(body_bytes, "body " + body.name));
  PerformanceGlb out;
  std::vector<Motion> motions;
  motions.reserve(view.dancers.size());
  std::vector<GlbFigure> figures;
  for (size_t k = 0; k < view.dancers.size(); ++k) {
    const PerformanceDancer& dancer = view.dancers[k];
    const std::string name = "take " + std::to_string(dancer.take.id);
    MW_ASSIGN_OR_RETURN(const ParsedMotion parsed, library.load_motion(dancer.take.id));
    auto standard = standard_motion(parsed.skeleton, parsed.motion, encoding.allow_partial, name);
    if (!standard) return with_context(name + ": ", standard.error());
    out.retarget_summaries.push_back(standard->retarget_summary);
    motions.push_back(std::move(standard->motion));
    out.duration_s =
        std::max(out.duration_s, dancer.member.offset_s + (motions.back().frame_count - 1) / motions.back().frame_rate);
  }
  for (size_t k = 0; k < view.dancers.size(); ++k) {
    figures.push_back({&motions[k], view.dancers[k].member.offset_s,
                       "dancer " + std::to_string(k + 1) + " (take " + std::to_string(view.dancers[k].take.id) + ")"});
  }
  GlbExportOptions options;
  options.animation_name = label;
  std::vector<int64_t> takes;
  for (const PerformanceDancer& dancer : view.dancers) takes.push_back(dancer.take.id);
  MW_ASSIGN_OR_RETURN(const MotionCredit credit, credit_of_takes(library, takes));
  options.motion_copyright = credit.line();
  options.motion_credit_json = credit.json().dump();
  MW_ASSIGN_OR_RETURN(out.bytes, export_glb_figures(glb_body, figures, options));
  out.body_credit = body.credit;
  return out;
}

namespace {

// The items of `dancer`'s staff, as dancer 0, `offset_s` earlier; those ending by the new time 0 are left out, those
// that began before it are cut there.
template <class Item>
std::vector<Item> staff_items(const std::vector<Item>& items, int dancer, double offset_s) {
  std::vector<Item> out;
  for (Item item : items) {
    if (item.dancer != dancer) continue;
    item.dancer = 0;
    item.start_s -= offset_s;
    if (item.start_s < 0.0) {
      if (item.start_s + item.duration_s <= 0.0) continue;
      item.duration_s += item.start_s;
      item.start_s = 0.0;
    }
    out.push_back(std::move(item));
  }
  return out;
}

}  // namespace

Score dancer_staff(const Score& score, int dancer, double offset_s) {
  Score staff;
  staff.title = score.title;
  if (static_cast<size_t>(dancer) < score.dancers.size()) {
    const std::string& name = score.dancers[static_cast<size_t>(dancer)];
    staff.title = score.title.empty() ? name : score.title + ": " + name;
  }
  staff.source = score.source;
  staff.tempo_bpm = score.tempo_bpm;
  staff.beats_per_bar = score.beats_per_bar;
  staff.symbols = staff_items(score.symbols, dancer, offset_s);
  staff.turns = staff_items(score.turns, dancer, offset_s);
  staff.holds = staff_items(score.holds, dancer, offset_s);
  staff.marks = staff_items(score.marks, dancer, offset_s);
  staff.normalize();
  return staff;
}

Result<std::vector<int64_t>> save_performance_score(Library& library, const PerformanceView& view, const Score& score,
                                                    std::string_view file_name) {
  const std::string label = "performance " + std::to_string(view.record.id) + " (" + view.record.name + ")";
  const size_t staves = static_cast<size_t>(score.dancer_count());
  if (staves != view.dancers.size()) {
    return Error{std::string(file_name) + " has " + std::to_string(staves) + (staves == 1 ? " staff; " : " staves; ") +
                     label + " has " + std::to_string(view.dancers.size()) +
                     (view.dancers.size() == 1 ? " dancer" : " dancers") +
                     ": a performance's score has one staff per dancer, staff k for dancer k",
                 ErrorKind::Invalid};
  }
  std::vector<OwnedScore> scores;
  for (size_t k = 0; k < view.dancers.size(); ++k) {
    const PerformanceDancer& dancer = view.dancers[k];
    OwnedScore owned{ScoreOwner{ScoreOwner::Kind::Take, dancer.take.id},
                     dancer_staff(score, static_cast<int>(k), dancer.member.offset_s),
                     "imported: " + std::string(file_name) + ", staff " + std::to_string(k + 1) + " of " + label};
    owned.score.take_id = dancer.take.id;
    scores.push_back(std::move(owned));
  }
  return library.save_scores(scores);
}

}  // namespace mw::workflow
