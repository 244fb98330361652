// The library as the pose index sees it (index/pose_index_store.h): the one place that fills a PoseLibraryView
// from the catalogue. The index and query commands, the tests and the benchmarks use it.
#pragma once

#include "db/library.h"
#include "index/pose_index_store.h"
#include "motion/result.h"

namespace mw::workflow {

// Its takes (marker takes left out: they have no motion until solved), clips and generation, and a loader that reads
// motions from `library`, which must outlive the view.
Result<PoseLibraryView> pose_library_view(const Library& library);

}  // namespace mw::workflow
