// The C3D reader on the three real files of data/c3d (ezc3d's test files: Vicon Nexus, Qualisys Track Manager and a
// truncated Optotrak export), on DEC and MIPS rewrites of the Qualisys file, and on small synthetic files for the
// integer data, the frame-count conventions and the refusals.
//
// The expected values were read from the bytes by tools/c3d/c3d_inspect.py, which walks the format on its own in
// Python (`c3d_inspect.py FILE params` lists the parameters, `points FILE F,M ...` prints raw samples, `missing FILE`
// counts the samples whose residual is negative).
#include "motion/c3d.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "common/test_data.h"
#include "motion/c3d_support.h"
#include "motion/motion_file.h"

namespace mw::testing {
namespace {

MarkerCapture read_real(const std::string& name) {
  const std::string bytes = read_data_file("c3d/" + name);
  Result<MarkerCapture> capture = read_c3d(bytes, name);
  EXPECT_TRUE(capture.ok()) << (capture.ok() ? "" : capture.error().message);
  return capture.ok() ? std::move(*capture) : MarkerCapture();
}

int marker_index(const MarkerCapture& capture, const std::string& name) {
  const auto found = std::find(capture.marker_names.begin(), capture.marker_names.end(), name);
  return found == capture.marker_names.end() ? -1 : static_cast<int>(found - capture.marker_names.begin());
}

int missing_count(const MarkerCapture& capture) {
  return static_cast<int>(std::count(capture.samples.begin(), capture.samples.end(), MarkerSample::Missing));
}

TEST(C3d, ReadsVicon) {
  const MarkerCapture c = read_real("Vicon.c3d");
  ASSERT_EQ(c.marker_count(), 51);
  EXPECT_EQ(c.frame_count, 580);  // TRIAL:ACTUAL_START_FIELD 1 0 to ACTUAL_END_FIELD 580 0
  EXPECT_EQ(c.first_frame, 1);
  EXPECT_DOUBLE_EQ(c.frame_rate, 100.0);
  EXPECT_EQ(c.analog_channel_count, 38);  // ANALOG:USED; 20 samples a frame (header word 10): 2000 Hz
  EXPECT_EQ(c.system, "Vicon");
  EXPECT_EQ(c.source_up_axis, "Z");  // POINT:Y_SCREEN "+Z"
  EXPECT_EQ(c.marker_names[0], "boite:gauche_ext");
  EXPECT_EQ(c.marker_names[50], "Daphnee:LATH");
  EXPECT_EQ(c.descriptions[0], "");
  EXPECT_TRUE(c.events.empty());  // EVENT:USED 0
  // Daphnee:ASISr in frame 0: (667.1199340820312, 305.7992858886719, 175.2090606689453) mm, Z up, residual word 0.
  const int asis = marker_index(c, "Daphnee:ASISr");
  ASSERT_EQ(asis, 8);
  EXPECT_EQ(c.sample(0, asis), MarkerSample::Measured);
  EXPECT_FLOAT_EQ(c.position(0, asis)[0], 0.6671199f);
  EXPECT_FLOAT_EQ(c.position(0, asis)[1], 0.1752091f);
  EXPECT_FLOAT_EQ(c.position(0, asis)[2], -0.3057993f);
  EXPECT_FLOAT_EQ(c.residuals_m[asis], 0.0f);
  // 305 samples have a negative residual word; Daphnee:LASTC is missing in frames 118 to 120, at (0, 0, 0, -1).
  EXPECT_EQ(missing_count(c), 305);
  const int lastc = marker_index(c, "Daphnee:LASTC");
  ASSERT_EQ(lastc, 48);
  for (int f : {118, 119, 120}) {
    EXPECT_EQ(c.sample(f, lastc), MarkerSample::Missing) << f;
    EXPECT_FLOAT_EQ(c.residuals_m[f * 51 + lastc], -1.0f);
  }
  EXPECT_EQ(c.sample(117, lastc), MarkerSample::Measured);
  const int scap = marker_index(c, "Daphnee:SCAP_CP");
  int scap_missing = 0;
  for (int f = 0; f < c.frame_count; ++f) scap_missing += c.sample(f, scap) == MarkerSample::Missing;
  EXPECT_EQ(scap_missing, 92);
}

TEST(C3d, ReadsQualisysWithItsEvents) {
  const MarkerCapture c = read_real("Qualisys.c3d");
  ASSERT_EQ(c.marker_count(), 55);
  EXPECT_EQ(c.frame_count, 340);  // POINT:LONG_FRAMES 340.0; header frames 705 to 1044
  EXPECT_EQ(c.first_frame, 705);
  EXPECT_DOUBLE_EQ(c.frame_rate, 200.0);
  EXPECT_EQ(c.analog_channel_count, 69);
  EXPECT_EQ(c.system, "Qualisys");
  EXPECT_EQ(c.source_up_axis, "Z");  // POINT:Y_SCREEN "-Z"
  EXPECT_EQ(c.marker_names[0], "L_IAS");
  EXPECT_EQ(c.descriptions[0], "L_IAS");
  EXPECT_EQ(missing_count(c), 0);  // every residual word is >= 0
  // L_FM1 in frame 0: (135.3945770263672, 291.3751525878906, 106.16742706298828) mm, residual word 16.0 with
  // POINT:SCALE -0.07623225450515747: 16 x 0.0762 mm.
  const int fm1 = marker_index(c, "L_FM1");
  ASSERT_EQ(fm1, 23);
  EXPECT_FLOAT_EQ(c.position(0, fm1)[0], 0.13539458f);
  EXPECT_FLOAT_EQ(c.position(0, fm1)[1], 0.10616743f);
  EXPECT_FLOAT_EQ(c.position(0, fm1)[2], -0.29137515f);
  EXPECT_FLOAT_EQ(c.residuals_m[fm1], static_cast<float>(16 * 0.07623225450515747 * 0.001));
  // EVENT:TIMES are (0, 3.59), (0, 3.685), ... seconds from the uncropped trial's frame 1; frame 705 is at 3.52 s.
  const std::vector<std::string> labels = {"LHS", "RTO", "RHS", "LTO", "LHS", "RTO", "RHS"};
  const std::vector<double> times = {3.59, 3.685, 4.05, 4.16, 4.535, 4.65, 5.03};
  ASSERT_EQ(c.events.size(), 7u);
  for (size_t k = 0; k < 7; ++k) {
    EXPECT_EQ(c.events[k].label, labels[k]);
    EXPECT_EQ(c.events[k].context, "");  // the file has no EVENT:CONTEXTS
    EXPECT_NEAR(c.events[k].time_s, times[k] - 704.0 / 200.0, 1e-6) << k;
  }
}

// With Y up, the feet touch the floor and the head is at a standing height (the bytes give heel markers down to
// 8.07 mm and head markers at a median 1.46 m).
TEST(C3d, QualisysStandsOnTheFloorWithYUp) {
  const MarkerCapture c = read_real("Qualisys.c3d");
  for (const char* foot : {"L_FCC", "L_FM1", "L_FM5", "R_FCC", "R_FM1", "R_FM5"}) {
    const int m = marker_index(c, foot);
    ASSERT_GE(m, 0) << foot;
    float lowest = 1e9f;
    for (int f = 0; f < c.frame_count; ++f) lowest = std::min(lowest, c.position(f, m)[1]);
    EXPECT_GT(lowest, 0.0f) << foot;
    EXPECT_LT(lowest, 0.025f) << foot;
  }
  const int head = marker_index(c, "L_HDF");
  for (int f = 0; f < c.frame_count; f += 50) {
    EXPECT_GT(c.position(f, head)[1], 1.4f);
    EXPECT_LT(c.position(f, head)[1], 1.5f);
  }
}

TEST(C3d, RefusesTheTruncatedOptotrak) {
  const std::string bytes = read_data_file("c3d/Optotrak.c3d");
  ASSERT_EQ(bytes.size(), 28640u);
  const Result<MarkerCapture> c = read_c3d(bytes, "Optotrak.c3d");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().kind, ErrorKind::Invalid);
  // 54 markers x 4 floats = 864 bytes a frame from block 8 (byte 3584): 29 frames fit, POINT:FRAMES says 1149.
  EXPECT_EQ(c.error().message, "Optotrak.c3d: offset 28640: the file holds 29 of the 1149 frames its parameters give");
}

void expect_same_capture(const MarkerCapture& a, const MarkerCapture& b) {
  EXPECT_EQ(a.marker_names, b.marker_names);
  EXPECT_EQ(a.descriptions, b.descriptions);
  EXPECT_EQ(a.frame_count, b.frame_count);
  EXPECT_EQ(a.first_frame, b.first_frame);
  EXPECT_EQ(a.frame_rate, b.frame_rate);
  EXPECT_TRUE(a.positions == b.positions);
  EXPECT_TRUE(a.samples == b.samples);
  EXPECT_TRUE(a.residuals_m == b.residuals_m);
  ASSERT_EQ(a.events.size(), b.events.size());
  for (size_t k = 0; k < a.events.size(); ++k) EXPECT_EQ(a.events[k].time_s, b.events[k].time_s);
  EXPECT_EQ(a.analog_channel_count, b.analog_channel_count);
  EXPECT_EQ(a.system, b.system);
}

TEST(C3d, DecAndMipsReadAsTheIntelOriginal) {
  const std::string intel = read_data_file("c3d/Qualisys.c3d");
  const MarkerCapture original = read_real("Qualisys.c3d");
  for (int processor : {85, 86}) {
    const std::string bytes = convert_c3d(intel, processor);
    ASSERT_EQ(bytes.size(), intel.size());
    EXPECT_NE(bytes, intel);
    const Result<MarkerCapture> c = read_c3d(bytes, "converted.c3d");
    ASSERT_TRUE(c.ok()) << processor << ": " << c.error().message;
    SCOPED_TRACE(processor);
    expect_same_capture(*c, original);
  }
}

// VAX F-floats as DEC writes them, worked out by hand from the format's definition (a sign bit, 8 exponent bits biased
// by 128, a mantissa 0.1fff... of 23 stored bits; the first 16-bit word holds the sign, the exponent and the high 7
// bits): 1.0 = 0.5 x 2^1 is the words 0x4080 0x0000, -2.5 = -0.625 x 2^2 is 0xC120 0x0000, 0.1 = 0.8 x 2^-3 is
// 0x3ECC 0xCCCD (rounded), each word little-endian in the file.
TEST(C3d, DecFloatsMatchKnownValues) {
  const unsigned char one[4] = {0x80, 0x40, 0x00, 0x00};
  const unsigned char minus_two_and_a_half[4] = {0x20, 0xC1, 0x00, 0x00};
  const unsigned char tenth[4] = {0xCC, 0x3E, 0xCD, 0xCC};
  const unsigned char zero[4] = {0, 0, 0, 0};
  EXPECT_EQ(dec_float(one), 1.0f);
  EXPECT_EQ(dec_float(minus_two_and_a_half), -2.5f);
  EXPECT_EQ(dec_float(tenth), 0.1f);
  EXPECT_EQ(dec_float(zero), 0.0f);
}

TEST(C3d, TheFrontDoorKeepsTheBytes) {
  auto file = read_motion_file(data_path("c3d/Qualisys.c3d"));
  ASSERT_TRUE(file.ok()) << file.error().message;
  EXPECT_EQ(file->kind, "C3D");
  EXPECT_FALSE(file->motion);
  ASSERT_TRUE(file->markers);
  EXPECT_EQ(file->markers->marker_count(), 55);
  ASSERT_EQ(file->files.size(), 1u);
  EXPECT_EQ(file->files[0].name, "Qualisys.c3d");
  EXPECT_TRUE(file->files[0].bytes == read_data_file("c3d/Qualisys.c3d"));
  auto skeleton = read_skeleton_motion(data_path("c3d/Vicon.c3d"));
  ASSERT_FALSE(skeleton.ok());
  EXPECT_NE(skeleton.error().message.find("a C3D file holds marker tracks only, no skeleton"), std::string::npos)
      << skeleton.error().message;
}

}  // namespace
}  // namespace mw::testing
