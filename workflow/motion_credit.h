// Licences travel with the motion: who performed a motion, under what licence, from where, and whose rights,
// for every take a motion comes from (one for a take or clip, each source of a composition). Exports carry it
// (GLB asset.copyright and asset.extras, bags' records), `show composition` lists it, and composing sources whose
// licences conflict warns (docs/archival.md).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "compose/recipe.h"
#include "db/library.h"
#include "motion/result.h"

namespace mw::workflow {

struct MotionSource {
  int64_t take_id = 0;
  std::string name;  // the take's file name
  std::vector<std::string> performers;
  std::string licence;
  std::string rights_holder;
  std::string source;  // where its original came from
};

struct MotionCredit {
  std::vector<MotionSource> sources;  // each take once, in the order first used

  // "Motion: 005_02.bvh performed by CMU subject 5, licence CMU terms, rights CMU; ..."
  std::string line() const;
  // [{"take", "name", "performers", "licence", "rights_holder", "source"}]
  nlohmann::ordered_json json() const;
};

// The credit of the takes, each once, in the order given.
Result<MotionCredit> credit_of_takes(const Library& library, const std::vector<int64_t>& take_ids);

// The takes a recipe's library references read ("clip:3" its take's, "take:1:0-300" take 1), in order; file
// references have none.
Result<std::vector<int64_t>> recipe_take_ids(const Library& library, const Recipe& recipe);

// Why these licences cannot all hold for one work made of the sources: non-commercial terms with a share-alike
// licence that allows commercial use, share-alike licences of different terms, a no-derivatives licence in a
// composition. One line each; empty when none is found (a licence text it cannot read is not a conflict).
std::vector<std::string> licence_conflicts(const MotionCredit& credit);

}  // namespace mw::workflow
