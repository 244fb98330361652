// Internal to db/: adding the shipped body models to a library (by init and by the schema-3 migration).
#pragma once

#include "motion/result.h"

struct sqlite3;

namespace mw::impl {

// Inserts every body listed in bodies.json of the shipped bodies folder ($MOTIONWAVE_BODIES_DIR, else the source
// tree's data/bodies) that the library does not have yet, by name. Does nothing when the folder is absent.
Status insert_shipped_bodies(sqlite3* db);

}  // namespace mw::impl
