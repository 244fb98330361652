#include "workflow/motion_credit.h"

#include <algorithm>
#include <cctype>

#include "motion/text_scan.h"
#include "workflow/clip_source.h"

namespace mw::workflow {
namespace {

// What a licence text says, read from Creative Commons' names and spellings ("CC BY-NC-SA 4.0",
// "Attribution-NonCommercial", "non-commercial use only").
struct LicenceTerms {
  bool non_commercial = false;
  bool share_alike = false;
  bool no_derivatives = false;
};

LicenceTerms terms_of(const std::string& licence) {
  std::string text;
  for (const char c : licence) text += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::string squashed;  // letters and digits only: "by-nc-sa" -> "byncsa"
  for (const char c : text) {
    if (std::isalnum(static_cast<unsigned char>(c))) squashed += c;
  }
  const auto has = [&](std::string_view word) { return text.find(word) != std::string::npos; };
  const auto token = [&](std::string_view part) {
    // "-nc" or " nc" or "nc-" as a term of a CC name
    for (const std::string_view form : {"-", " ", "_"}) {
      if (has(std::string(form) + std::string(part))) return true;
    }
    return false;
  };
  LicenceTerms terms;
  terms.non_commercial = token("nc") || has("noncommercial") || has("non-commercial") || has("non commercial");
  terms.share_alike = token("sa") || has("sharealike") || has("share-alike") || has("share alike");
  terms.no_derivatives = token("nd") || has("noderiv") || has("no-deriv") || has("no deriv");
  return terms;
}

std::string described(const MotionSource& source) {
  return "take " + std::to_string(source.take_id) + " (" + source.name + ", \"" + source.licence + "\")";
}

}  // namespace

std::string MotionCredit::line() const {
  std::vector<std::string> parts;
  for (const MotionSource& source : sources) {
    std::string part = source.name;
    if (!source.performers.empty()) part += " performed by " + join_text(source.performers, ", ");
    part += source.licence.empty() ? ", licence not recorded" : ", licence " + source.licence;
    if (!source.rights_holder.empty()) part += ", rights " + source.rights_holder;
    parts.push_back(part);
  }
  return "Motion: " + join_text(parts, "; ");
}

nlohmann::ordered_json MotionCredit::json() const {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const MotionSource& source : sources) {
    list.push_back({{"take", source.take_id},
                    {"name", source.name},
                    {"performers", source.performers},
                    {"licence", source.licence},
                    {"rights_holder", source.rights_holder},
                    {"source", source.source}});
  }
  return list;
}

Result<MotionCredit> credit_of_takes(const Library& library, const std::vector<int64_t>& take_ids) {
  MotionCredit credit;
  for (const int64_t id : take_ids) {
    if (std::any_of(credit.sources.begin(), credit.sources.end(),
                    [&](const MotionSource& source) { return source.take_id == id; })) {
      continue;
    }
    MW_ASSIGN_OR_RETURN(const TakeRecord take, library.get_take(id));
    MotionSource source{take.id, take.source_name, take.performers, take.licence, "", take.source_path};
    for (const RecordField& field : take.fields) {
      if (field.name == "rights_holder") source.rights_holder = field.value;
    }
    credit.sources.push_back(std::move(source));
  }
  return credit;
}

Result<std::vector<int64_t>> recipe_take_ids(const Library& library, const Recipe& recipe) {
  std::vector<int64_t> ids;
  for (const RecipeStep& step : recipe.steps) {
    MW_ASSIGN_OR_RETURN(const ClipRef ref, parse_clip_ref(step.ref));
    if (ref.kind == ClipRef::Kind::File) continue;
    MW_ASSIGN_OR_RETURN(const LibraryItem item, find_referenced_item(library, ref));
    ids.push_back(item.take_id);
  }
  return ids;
}

std::vector<std::string> licence_conflicts(const MotionCredit& credit) {
  std::vector<std::string> conflicts;
  if (credit.sources.size() < 2) return conflicts;
  for (size_t i = 0; i < credit.sources.size(); ++i) {
    const MotionSource& a = credit.sources[i];
    const LicenceTerms ta = terms_of(a.licence);
    if (ta.no_derivatives) {
      conflicts.push_back(described(a) +
                          " allows no derivatives: a composition of it needs the rights holder's "
                          "permission");
    }
    for (size_t j = i + 1; j < credit.sources.size(); ++j) {
      const MotionSource& b = credit.sources[j];
      const LicenceTerms tb = terms_of(b.licence);
      if ((ta.non_commercial && tb.share_alike && !tb.non_commercial) ||
          (tb.non_commercial && ta.share_alike && !ta.non_commercial)) {
        conflicts.push_back(described(a) + " and " + described(b) +
                            ": non-commercial terms cannot be kept under a share-alike licence that allows "
                            "commercial use");
      } else if (ta.share_alike && tb.share_alike && trim(a.licence) != trim(b.licence)) {
        conflicts.push_back(described(a) + " and " + described(b) +
                            ": two share-alike licences of different terms each require the work under their own");
      }
    }
  }
  return conflicts;
}

}  // namespace mw::workflow
