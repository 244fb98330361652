// Helpers for the workflow tests: a library with real takes of the sample data, imported as the command does.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "common/test_data.h"
#include "db/library.h"
#include "workflow/import_files.h"

namespace mw::testing {

// Imports data/`relative` into `library` through the import workflow; returns the take's id (0 on failure).
inline int64_t import_data_file(Library& library, const std::string& relative) {
  workflow::ImportItem item;
  item.path = data_path(relative);
  auto imported = workflow::import_file(library, item, {});
  EXPECT_TRUE(imported.ok()) << (imported.ok() ? "" : imported.error().message);
  return imported.ok() ? imported->take_id : 0;
}

inline Library open_new_library(const std::string& name) {
  const std::filesystem::path path = scratch_dir(name) / "library.db";
  auto library = Library::open(path, OpenMode::CreateIfMissing);
  EXPECT_TRUE(library.ok()) << (library.ok() ? "" : library.error().message);
  return std::move(library).value();
}

}  // namespace mw::testing
