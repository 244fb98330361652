// The marker blob: a marker take's tracks round-trip bit for bit, and a damaged blob is an error, never a read out of
// bounds.
#include "db/marker_blob.h"

#include <gtest/gtest.h>

#include <cstring>

#include "db_test_support.h"

namespace mw {
namespace {

TEST(MarkerBlob, RoundTripsARealTakesMarkersBitForBit) {
  const MarkerCapture capture = test::walk_markers(40);
  ASSERT_EQ(capture.marker_count(), 6);
  auto blob = encode_marker_blob(capture);
  ASSERT_TRUE(blob) << blob.error().message;
  // 40 + F M (12 + 4 + 1) bytes: 40 frames of 6 markers with residuals.
  EXPECT_EQ(blob->size(), 40u + 40u * 6u * 17u);
  EXPECT_EQ(blob->size(), marker_blob_size(40, 6, true));
  EXPECT_EQ(blob->substr(0, 4), "MWMK");
  auto tracks = decode_marker_blob(*blob);
  ASSERT_TRUE(tracks) << tracks.error().message;
  EXPECT_EQ(tracks->frame_count, 40);
  EXPECT_EQ(tracks->marker_count, 6);
  EXPECT_EQ(tracks->frame_rate, capture.frame_rate);
  ASSERT_EQ(tracks->positions.size(), capture.positions.size());
  EXPECT_EQ(std::memcmp(tracks->positions.data(), capture.positions.data(), capture.positions.size() * 4), 0);
  EXPECT_EQ(tracks->residuals_m, capture.residuals_m);
  EXPECT_EQ(tracks->samples, capture.samples);
  EXPECT_EQ(tracks->samples[12 * 6 + 1], MarkerSample::Missing);
  EXPECT_EQ(tracks->samples[21 * 6 + 4], MarkerSample::Filled);
}

TEST(MarkerBlob, WithoutResidualsTheyAreLeftOut) {
  MarkerCapture capture = test::walk_markers(30);
  capture.residuals_m.clear();
  auto blob = encode_marker_blob(capture);
  ASSERT_TRUE(blob) << blob.error().message;
  EXPECT_EQ(blob->size(), marker_blob_size(30, 6, false));
  auto tracks = decode_marker_blob(*blob);
  ASSERT_TRUE(tracks) << tracks.error().message;
  EXPECT_TRUE(tracks->residuals_m.empty());
}

TEST(MarkerBlob, RefusesACaptureWhoseArraysDoNotMatchItsCounts) {
  MarkerCapture capture = test::walk_markers(30);
  capture.samples.pop_back();
  auto blob = encode_marker_blob(capture);
  ASSERT_FALSE(blob);
  EXPECT_NE(blob.error().message.find("30 frames x 6 markers"), std::string::npos) << blob.error().message;
}

TEST(MarkerBlob, ADamagedBlobIsAnErrorNamingTheProblem) {
  const std::string blob = encode_marker_blob(test::walk_markers(30)).value();
  const auto error_of = [](const std::string& bytes) {
    auto tracks = decode_marker_blob(bytes);
    return tracks ? std::string() : tracks.error().message;
  };
  EXPECT_NE(error_of(blob.substr(0, blob.size() - 1)).find("expected " + std::to_string(blob.size())),
            std::string::npos);
  EXPECT_NE(error_of(blob.substr(0, 20)).find("shorter than its 40-byte header"), std::string::npos);
  std::string flipped = blob;
  flipped[100] ^= 0x01;
  EXPECT_NE(error_of(flipped).find("CRC mismatch"), std::string::npos);
  std::string magic = blob;
  magic[3] = 'O';
  EXPECT_NE(error_of(magic).find("wrong magic"), std::string::npos);
  std::string version = blob;
  version[4] = 2;
  EXPECT_NE(error_of(version).find("format version 2"), std::string::npos);
  // A huge marker count in the header is refused by size before anything is allocated.
  std::string huge = blob;
  huge[16] = static_cast<char>(0xFF);
  huge[17] = static_cast<char>(0xFF);
  EXPECT_NE(error_of(huge).find("bytes, expected"), std::string::npos) << error_of(huge);
}

}  // namespace
}  // namespace mw
