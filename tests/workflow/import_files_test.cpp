// Importing files with their originals: planning folders and manifests, the ASF kept with an AMC, known bytes
// skipped, a bad file reported with its manifest line.
#include "workflow/import_files.h"

#include <gtest/gtest.h>

#include <fstream>

#include "workflow/workflow_test_support.h"

namespace mw::workflow {
namespace {

TEST(ImportFiles, PlansFoldersInNameOrderAndReportsMissingPaths) {
  ImportRequest request;
  request.paths = {mw::testing::data_path("bvh/cmu05"), "/no/such/file.bvh"};
  request.fields["genre"] = "modern";
  auto plan = plan_import(request);
  ASSERT_TRUE(plan.ok()) << plan.error().message;
  ASSERT_EQ(plan->items.size(), 3u);
  EXPECT_EQ(plan->items[0].path.filename(), "005_02.bvh");
  EXPECT_EQ(plan->items[2].path.filename(), "005_11.bvh");
  EXPECT_EQ(import_metadata(plan->items[1]).dance.genre, "modern");
  ASSERT_EQ(plan->failures.size(), 1u);
  EXPECT_EQ(plan->failures[0].message, "no such file or folder: /no/such/file.bvh");
}

TEST(ImportFiles, AManifestRowGivesItsFieldsListsAndOrigin) {
  const auto dir = mw::testing::scratch_dir("manifest");
  std::ofstream(dir / "m.csv") << "path,dance,performer,tags\n"
                               << mw::testing::data_path("amc/cmu86/86_01.amc").string()
                               << ",Walks,A; B ,walk;demo\nmissing.bvh,,,\n";
  ImportRequest request;
  request.manifest = dir / "m.csv";
  auto plan = plan_import(request);
  ASSERT_TRUE(plan.ok()) << plan.error().message;
  ASSERT_EQ(plan->items.size(), 1u);
  EXPECT_EQ(plan->items[0].origin, (dir / "m.csv").string() + ":2");
  EXPECT_EQ(plan->items[0].performers, (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(plan->items[0].tags, (std::vector<std::string>{"walk", "demo"}));
  ASSERT_EQ(plan->failures.size(), 1u);
  EXPECT_EQ(plan->failures[0].message.rfind((dir / "m.csv").string() + ":3: no such file", 0), 0u);

  ImportRequest broken;
  std::ofstream(dir / "bad.csv") << "dance\nx\n";
  broken.manifest = dir / "bad.csv";
  EXPECT_FALSE(plan_import(broken).ok());
}

TEST(ImportFiles, AnAmcIsArchivedWithItsAsfAndTheSameBytesAreSkipped) {
  Library library = mw::testing::open_new_library("amc");
  ImportItem item;
  item.path = mw::testing::data_path("amc/cmu86/86_01.amc");
  item.fields["dance"] = "Walks";
  ImportFileOptions options;
  options.segment = SegmentMethod::Energy;
  auto imported = import_file(library, item, options);
  ASSERT_TRUE(imported.ok()) << imported.error().message;
  EXPECT_EQ(imported->outcome, ImportOutcome::Imported);
  EXPECT_GT(imported->frames, 0);
  EXPECT_EQ(imported->joints, library.load_motion(imported->take_id).value().skeleton.joint_count());
  ASSERT_TRUE(imported->clips);
  EXPECT_GT(*imported->clips, 1u);
  EXPECT_TRUE(imported->segment_error.empty());
  const auto companions = library.companion_files(imported->take_id).value();
  ASSERT_EQ(companions.size(), 1u);
  EXPECT_EQ(companions[0].name, "86.asf");
  EXPECT_EQ(companions[0].bytes, mw::testing::read_data_file("amc/cmu86/86.asf"));
  EXPECT_EQ(library.original_bytes(imported->take_id).value(), mw::testing::read_data_file("amc/cmu86/86_01.amc"));
  EXPECT_EQ(library.get_dance(library.get_take(imported->take_id).value().dance_id.value()).value().info.title,
            "Walks");

  const std::string before = library.dump().value();
  auto again = import_file(library, item, {});
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->outcome, ImportOutcome::Skipped);
  EXPECT_EQ(again->take_id, imported->take_id);
  EXPECT_EQ(library.dump().value(), before);
}

TEST(ImportFiles, ABadFileFailsWithItsOriginAndChangesNothing) {
  Library library = mw::testing::open_new_library("bad");
  const auto dir = mw::testing::scratch_dir("badfile");
  std::ofstream(dir / "broken.bvh") << "HIERARCHY\nROOT Hips\n{\n";
  ImportItem item;
  item.path = dir / "broken.bvh";
  item.origin = "m.csv:4";
  const std::string before = library.dump().value();
  auto failed = import_file(library, item, {});
  ASSERT_FALSE(failed.ok());
  EXPECT_EQ(failed.error().message.rfind("m.csv:4: ", 0), 0u) << failed.error().message;
  EXPECT_EQ(library.dump().value(), before);
  item.path = dir / "none.bvh";
  item.origin.clear();
  EXPECT_FALSE(import_file(library, item, {}).ok());
}

}  // namespace
}  // namespace mw::workflow
