// Internal to db/: the state behind a Library, shared by the files that implement its methods (library.cpp,
// bodies.cpp). Not part of the public API (it includes sqlite3.h).
#pragma once

#include <sqlite3.h>

#include <exception>
#include <filesystem>
#include <string>

#include "db/library.h"

namespace mw {

struct Library::Impl {
  std::filesystem::path path;
  std::string label;  // the path as error messages show it
  sqlite3* db = nullptr;
  bool read_only = false;
  bool immutable = false;  // opened with ?immutable=1 (Library::immutable)
  int schema_version = 0;

  ~Impl() { sqlite3_close_v2(db); }

  // Runs `body`, turning any exception into an error and naming the file in every error.
  template <class F>
  auto run(F&& body) const -> decltype(body()) {
    try {
      auto result = body();
      if (!result) return Error{label + ": " + result.error().message, result.error().kind};
      return result;
    } catch (const std::exception& e) {
      return Error{label + ": unexpected failure: " + e.what()};
    } catch (...) {
      return Error{label + ": unexpected failure"};
    }
  }

  Status require_writable() const {
    if (read_only) return Error{"the library is read-only (opened for reading only); this command would change it"};
    return {};
  }
};

}  // namespace mw
