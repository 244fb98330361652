// `motionwave export catalogue`: the whole catalogue as Dublin Core XML (workflow/dublin_core.h), as JSON (the
// records `list --json` prints), or as an import manifest (CSV) that `import --manifest` reads back into the same
// catalogue (docs/archival.md).
#pragma once

#include <string>

#include "db/library.h"
#include "motion/result.h"
#include "workflow/dublin_core.h"

namespace mw::workflow {

// One row per take: `path` (where its original came from, else its name), then the manifest's columns
// (workflow/manifest.h) that any take fills, then a column per local field. A dance without takes has no row.
Result<std::string> catalogue_csv(const Library& library);

// {"dances": [...], "takes": [...]}, each record as `list --json` prints it.
Result<std::string> catalogue_json(const Library& library);

Result<std::string> catalogue_dc_xml(const Library& library, const DcOptions& options);

}  // namespace mw::workflow
