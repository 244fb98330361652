// A library's records as a BagIt bag (workflow/bagit.h; docs/archival.md has the layout): the takes' originals
// under their own names, their catalogue records (JSON and Dublin Core XML), clips, scores (native and
// LabanotationSuite JSON) and compositions with their pins; and a bag restored into another library, in one
// transaction, so that it holds the same originals byte for byte and exports the same.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "db/library.h"
#include "motion/result.h"
#include "workflow/bagit.h"
#include "workflow/dublin_core.h"

namespace mw::workflow {

struct BagSelection {
  enum class Kind { Take, Dance, Composition, All };
  Kind kind = Kind::All;
  int64_t id = 0;
};

// The bag of the selection: a take; a dance's takes; a composition with the takes its pins read; or everything.
// The compositions of a bag are those whose every source is a take of the bag (a composition's own bag has it).
Result<Bag> make_library_bag(const Library& library, const BagSelection& selection, const DcOptions& options);

struct BagRestore {
  std::vector<std::string> lines;  // one per record restored: "take 3 -> take 1 (005_02.bvh)", ...
  int takes = 0, skipped_takes = 0, clips = 0, scores = 0, compositions = 0;
};

// Restores a validated bag (read_bag) made by make_library_bag into `library`, all in one write transaction:
// nothing is written unless everything is. A take whose originals the library holds already is not imported
// again; its clips, scores and compositions are then added to that take. Ids are the library's own: references in
// recipes and pins are rewritten to them.
Result<BagRestore> restore_library_bag(Library& library, const Bag& bag);

}  // namespace mw::workflow
