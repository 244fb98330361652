// db_make_fixture OUT: writes the fixture library of this build's schema version, tests/db/fixtures/library-vN.sqlite
// (run with MOTIONWAVE_BODIES_DIR pointing at an empty folder, so that it holds no bodies and stays small).
//
// Run it once per released schema version and commit the result; never regenerate an old version's fixture
// with newer code (the fixture stands for files written by that release). Contents, checked by
// migration_test.cpp: take 1 is the first 60 frames of data/bvh/wspr/walk.bvh with full metadata and three clips,
// take 2 its first 5 frames with no metadata, take 3 the first 30 frames of data/amc/cmu86/86_01.amc with
// 86.asf kept as its companion file. Since version 7 take 1 also has archive fields and a source path, and its
// dance a field.
#include <sqlite3.h>

#include <cstdio>
#include <filesystem>

#include "db/library.h"
#include "fixture_source.h"
#include "motion/asf_amc.h"
#include "motion/bvh.h"
#include "motion/motion_file.h"

namespace {

int fail(const std::string& message) {
  std::fprintf(stderr, "db_make_fixture: %s\n", message.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return fail("usage: db_make_fixture OUT.sqlite");
  const std::filesystem::path out = argv[1];
  if (std::filesystem::exists(out)) return fail(out.string() + " exists; remove it first");
  const std::filesystem::path data_dir = MW_DATA_DIR;
  {
    auto library = mw::Library::open(out, mw::OpenMode::CreateIfMissing);
    if (!library) return fail(library.error().message);

    const std::string walk60 = mw::test::walk_bvh_prefix(data_dir, 60);
    auto parsed60 = mw::read_bvh(walk60, "walk.bvh");
    if (!parsed60) return fail(parsed60.error().message);
    mw::TakeMetadata metadata;
    metadata.dance = {"Walk study",       "pedestrian", "", "CMU motion capture", "Fixture of schema version 1.",
                      {"walk", "fixture"}};
    metadata.dance.fields = {{"music_title", "Silence"}};
    metadata.fields = {{"accession", "MW-FIX-1"}, {"roles", "Walker; Second walker"}};
    metadata.source_path = "/archive/fixture/walk.bvh";
    metadata.performers = {"CMU subject", "Second performer"};
    metadata.date = "2003-06";
    metadata.place = "CMU Graphics Lab";
    metadata.capture_system = "Vicon, 12 cameras";
    metadata.licence = "Apache-2.0 (bvh-matlab); CMU Graphics Lab Motion Capture Database terms";
    metadata.notes = "first 60 frames";
    auto first = library->import_take(metadata, "walk.bvh", walk60, *parsed60);
    if (!first) return fail(first.error().message);

    auto clip = library->add_clip(first->take_id, {.begin_frame = 0, .end_frame = 30, .label = "first step"});
    if (!clip) return fail(clip.error().message);
    const std::string parameters = R"({"min_length_s":0.1,"smoothing_s":0.05})";
    auto clips = library->replace_clips_made_by(
        first->take_id, "energy", {{0, 20, "unit 1", "energy", parameters}, {20, 60, "unit 2", "energy", parameters}});
    if (!clips) return fail(clips.error().message);

    const std::string walk5 = mw::test::walk_bvh_prefix(data_dir, 5);
    auto parsed5 = mw::read_bvh(walk5, "walk_start.bvh");
    if (!parsed5) return fail(parsed5.error().message);
    auto second = library->import_take({}, "walk_start.bvh", walk5, *parsed5);
    if (!second) return fail(second.error().message);

    const std::string amc30 = mw::test::cmu86_amc_prefix(data_dir, 30);
    auto asf = mw::read_file_bytes(data_dir / "amc/cmu86/86.asf");
    if (!asf) return fail(asf.error().message);
    auto parsed_amc = mw::read_asf_amc(*asf, "86.asf", amc30, "86_01.amc");
    if (!parsed_amc) return fail(parsed_amc.error().message);
    mw::TakeMetadata amc_metadata;
    amc_metadata.dance = {"Action sequence", "", "", "", "", {"walk", "jump", "punch"}};
    amc_metadata.performers = {"CMU subject 86"};
    mw::ImportOptions amc_options;
    amc_options.companion_files = {{"86.asf", *asf}};
    auto third = library->import_take(amc_metadata, "86_01.amc", amc30, *parsed_amc, amc_options);
    if (!third) return fail(third.error().message);

    auto problems = library->check();
    if (!problems) return fail(problems.error().message);
    if (!problems->empty()) return fail(problems->front().what);
  }
  // Compact the file into 1 KiB pages (a page size can only change outside WAL), then back to WAL. Closing the
  // last connection checkpoints and removes the WAL, leaving one file.
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(out.string().c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK ||
      sqlite3_exec(db, "PRAGMA journal_mode = DELETE; PRAGMA page_size = 1024; VACUUM; PRAGMA journal_mode = WAL",
                   nullptr, nullptr, nullptr) != SQLITE_OK) {
    const std::string message = sqlite3_errmsg(db);
    sqlite3_close(db);
    return fail("VACUUM: " + message);
  }
  sqlite3_close(db);
  std::printf("%s: %lld bytes\n", out.string().c_str(), static_cast<long long>(std::filesystem::file_size(out)));
  return 0;
}
