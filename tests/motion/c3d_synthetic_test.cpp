// The C3D reader on small files written by tests/motion/c3d_support.h: integer data, units, the Y-up screen axis,
// the residual word and its missing samples, LABELS2, the 16-bit frame-count conventions, and every refusal with
// its message; then truncated and mutated copies of a real file, which must be read or refused, never crash.
#include <gtest/gtest.h>

#include <cstdint>

#include "common/test_data.h"
#include "motion/c3d.h"
#include "motion/c3d_support.h"

namespace mw::testing {
namespace {

std::string ints(std::initializer_list<int> values) {
  std::string out;
  for (int v : values) out += le16(v);
  return out;
}

// Two markers, three frames of integer data (POINT:SCALE 0.5, in cm), Y up, two analog channels sampled twice a frame
// (skipped), two events.
SyntheticC3d integer_file() {
  SyntheticC3d c3d;
  c3d.points = 2;
  c3d.last_frame = 3;
  c3d.scale = 0.5f;
  c3d.rate = 50.0f;
  c3d.analog_values_per_frame = 4;
  c3d.analog_samples_per_frame = 2;
  c3d.params = {int_param("POINT", "USED", {2}),
                float_param("POINT", "SCALE", {0.5f}),
                float_param("POINT", "RATE", {50.0f}),
                int_param("POINT", "FRAMES", {3}),
                text_param("POINT", "LABELS", {"HEAD", "TOE"}, 4),
                text_param("POINT", "DESCRIPTIONS", {"top of the head", ""}, 16),
                text_param("POINT", "UNITS", {"cm"}, 2, true),
                text_param("POINT", "Y_SCREEN", {"+Y"}, 2, true),
                int_param("ANALOG", "USED", {2}),
                int_param("EVENT", "USED", {2}),
                text_param("EVENT", "LABELS", {"Foot Strike", "Foot Off"}, 11),
                text_param("EVENT", "CONTEXTS", {"Left", "Right"}, 5),
                float_param("EVENT", "TIMES", {0.0f, 0.5f, 1.0f, 2.0f}),
                text_param("MANUFACTURER", "COMPANY", {"Motion Analysis"}, 15, true)};
  const std::string analog = ints({7, 7, 7, 7});
  c3d.data = ints({100, 200, 300, 0x0304, 10, 20, 30, -1}) + analog +  // HEAD: residual 4, cameras 1 and 2
             ints({0, 0, 0, 0, 0, 0, 0, 0x0102}) + analog +            // HEAD all zero; TOE at 0 seen by camera 1
             ints({-100, 50, 7, 0, 1, 2, 3, 0}) + analog;
  return c3d;
}

TEST(C3dSynthetic, IntegerDataInCentimetresWithYUp) {
  const Result<MarkerCapture> c = read_c3d(build_c3d(integer_file()), "int.c3d");
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->marker_names, (std::vector<std::string>{"HEAD", "TOE"}));
  EXPECT_EQ(c->descriptions, (std::vector<std::string>{"top of the head", ""}));
  EXPECT_EQ(c->frame_count, 3);
  EXPECT_DOUBLE_EQ(c->frame_rate, 50.0);
  EXPECT_EQ(c->source_up_axis, "Y");
  EXPECT_EQ(c->system, "Motion Analysis");
  EXPECT_EQ(c->analog_channel_count, 2);
  // 100 x 0.5 cm = 0.5 m; Y up, so no axis is turned.
  EXPECT_EQ(c->sample(0, 0), MarkerSample::Measured);
  EXPECT_FLOAT_EQ(c->position(0, 0)[0], 0.5f);
  EXPECT_FLOAT_EQ(c->position(0, 0)[1], 1.0f);
  EXPECT_FLOAT_EQ(c->position(0, 0)[2], 1.5f);
  EXPECT_FLOAT_EQ(c->residuals_m[0], 0.02f);          // the low byte 4 x 0.5 cm
  EXPECT_EQ(c->sample(0, 1), MarkerSample::Missing);  // residual word -1
  EXPECT_FLOAT_EQ(c->position(0, 1)[0], 0.0f);
  EXPECT_EQ(c->sample(1, 0), MarkerSample::Missing);   // all zero, no residual, no camera
  EXPECT_EQ(c->sample(1, 1), MarkerSample::Measured);  // at the origin, but seen
  EXPECT_FLOAT_EQ(c->residuals_m[3], 0.01f);
  EXPECT_FLOAT_EQ(c->position(2, 0)[0], -0.5f);
  EXPECT_FLOAT_EQ(c->position(2, 1)[2], 0.015f);
  ASSERT_EQ(c->events.size(), 2u);
  EXPECT_EQ(c->events[0].label, "Foot Strike");
  EXPECT_EQ(c->events[0].context, "Left");
  EXPECT_DOUBLE_EQ(c->events[0].time_s, 0.5);
  EXPECT_EQ(c->events[1].context, "Right");
  EXPECT_DOUBLE_EQ(c->events[1].time_s, 62.0);  // 1 minute and 2 seconds
}

TEST(C3dSynthetic, LabelsGoOnInLabels2) {
  SyntheticC3d c3d;
  c3d.points = 300;
  std::vector<std::string> first, second;
  for (int m = 0; m < 300; ++m) (m < 255 ? first : second).push_back("M" + std::to_string(m));
  c3d.params = {int_param("POINT", "USED", {300}), text_param("POINT", "LABELS", first, 4),
                text_param("POINT", "LABELS2", second, 4)};
  c3d.data = std::string(300 * 16, '\0');
  const Result<MarkerCapture> c = read_c3d(build_c3d(c3d), "many.c3d");
  ASSERT_TRUE(c.ok()) << c.error().message;
  ASSERT_EQ(c->marker_count(), 300);
  EXPECT_EQ(c->marker_names[254], "M254");
  EXPECT_EQ(c->marker_names[255], "M255");
  EXPECT_EQ(c->marker_names[299], "M299");
  EXPECT_EQ(c->sample(0, 299), MarkerSample::Missing);  // all zero
}

// One integer marker; frame f stores x = f mod 30000, so the last frame read shows the count was right.
SyntheticC3d long_file(int frames, std::vector<C3dParam> params) {
  SyntheticC3d c3d;
  c3d.scale = 1.0f;
  c3d.last_frame = 1;  // the header's count, which the parameters override
  c3d.params = std::move(params);
  c3d.params.push_back(int_param("POINT", "USED", {1}));
  for (int f = 0; f < frames; ++f) c3d.data += ints({f % 30000 + 1, 0, 0, 0});
  return c3d;
}

void expect_frames(const SyntheticC3d& c3d, int frames, int first_frame) {
  const Result<MarkerCapture> c = read_c3d(build_c3d(c3d), "long.c3d");
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->frame_count, frames);
  EXPECT_EQ(c->first_frame, first_frame);
  EXPECT_FLOAT_EQ(c->position(frames - 1, 0)[0], ((frames - 1) % 30000 + 1) * 0.001f);
}

TEST(C3dSynthetic, FrameCountsPast16Bits) {
  // POINT:FRAMES 40000 is the int16 -25536: read unsigned.
  expect_frames(long_file(40000, {int_param("POINT", "FRAMES", {-25536})}), 40000, 1);
  // TRIAL:ACTUAL_END_FIELD 4464 1 is 4464 + 65536 = 70000 (and START 3 0 the first frame 3).
  expect_frames(
      long_file(69998, {int_param("TRIAL", "ACTUAL_START_FIELD", {3, 0}),
                        int_param("TRIAL", "ACTUAL_END_FIELD", {4464, 1}), int_param("POINT", "FRAMES", {-1})}),
      69998, 3);
  // POINT:LONG_FRAMES, a float, over a wrapped POINT:FRAMES.
  expect_frames(
      long_file(70000, {float_param("POINT", "LONG_FRAMES", {70000.0f}), int_param("POINT", "FRAMES", {4464})}), 70000,
      1);
  // No count in the parameters: the header's first and last frames.
  SyntheticC3d header_only = long_file(3, {});
  header_only.first_frame = 5;
  header_only.last_frame = 7;
  expect_frames(header_only, 3, 5);
}

std::string message_of(const std::string& bytes) {
  const Result<MarkerCapture> c = read_c3d(bytes, "x.c3d");
  if (c.ok()) return "(read)";
  EXPECT_EQ(c.error().kind, ErrorKind::Invalid);
  return c.error().message;
}

std::string with_param(SyntheticC3d c3d, const C3dParam& param) {
  c3d.params.insert(c3d.params.begin(), param);
  return build_c3d(c3d);
}

TEST(C3dSynthetic, RefusesBrokenHeadersAndSections) {
  const std::string good = build_c3d(integer_file());
  EXPECT_EQ(message_of(good.substr(0, 100)),
            "x.c3d: offset 0: expected a 512-byte C3D header, found a file of 100 bytes");
  std::string bytes = good;
  bytes[1] = 0;
  EXPECT_EQ(message_of(bytes), "x.c3d: offset 1: expected the C3D key 0x50, found 0x00");
  bytes = good;
  bytes[0] = 1;
  EXPECT_EQ(message_of(bytes),
            "x.c3d: offset 0: the parameter section is said to start at block 1, not after the header (block 2 or "
            "later)");
  bytes = good;
  bytes[515] = 83;
  EXPECT_EQ(message_of(bytes), "x.c3d: offset 515: processor type 83 is none of 84 (Intel), 85 (DEC) and 86 (MIPS)");
  bytes = good;
  bytes[514] = static_cast<char>(200);
  EXPECT_EQ(message_of(bytes),
            "x.c3d: offset 514: the parameter section of 200 blocks ends at byte 102912; the file has " +
                std::to_string(good.size()) + " bytes");
  // The first record is the group POINT (name at 518, link at 523): a link of -4 would go backwards.
  bytes = good;
  bytes.replace(523, 2, le16(-4));
  EXPECT_EQ(message_of(bytes),
            "x.c3d: offset 523: record POINT links to the offset -4; expected 0 (the last record) or at least 2 (the "
            "next record, counted from here)");
}

TEST(C3dSynthetic, RefusesBrokenParameters) {
  const SyntheticC3d file = integer_file();
  C3dParam typed = int_param("POINT", "ODD", {1});
  typed.type = 3;
  EXPECT_NE(
      message_of(with_param(file, typed)).find("parameter ODD has type 3; expected -1 (char), 1 (byte), 2 (int16)"),
      std::string::npos);
  C3dParam huge = int_param("POINT", "HUGE", {1});
  huge.dims = {255, 255, 255};
  EXPECT_NE(message_of(with_param(file, huge))
                .find("parameter HUGE's data of 33162750 bytes runs past the end of the "
                      "parameter section at byte 1024"),
            std::string::npos);
  EXPECT_NE(message_of(with_param(file, text_param("POINT", "UNITS", {"in"}, 2, true)))
                .find(": POINT:UNITS is 'in'; expected mm, cm or m"),
            std::string::npos);
  EXPECT_NE(message_of(with_param(file, int_param("POINT", "USED", {0}))).find(": no markers: POINT:USED is 0"),
            std::string::npos);
  EXPECT_NE(message_of(with_param(file, int_param("POINT", "USED", {20000})))
                .find(": POINT:USED gives 20000 markers; at most 10000 are read"),
            std::string::npos);
  EXPECT_NE(message_of(with_param(file, float_param("POINT", "RATE", {0.0f})))
                .find(": POINT:RATE: frame rate 0 fps is outside 1-10000 fps"),
            std::string::npos);
  EXPECT_NE(message_of(with_param(file, float_param("POINT", "SCALE", {0.0f})))
                .find(": POINT:SCALE is 0.000000; expected a non-zero number"),
            std::string::npos);
  EXPECT_NE(message_of(with_param(file, int_param("POINT", "DATA_START", {2})))
                .find(": the data is said to start at block 2, within the header or the parameter section (which ends "
                      "at byte 1024)"),
            std::string::npos);
  EXPECT_NE(message_of(with_param(file, float_param("EVENT", "TIMES", {0.0f, 1.0f})))
                .find(": EVENT:TIMES holds 1 times for the 2 events of EVENT:USED"),
            std::string::npos);
}

TEST(C3dSynthetic, RefusesFramesTheFileDoesNotHold) {
  SyntheticC3d file = integer_file();
  // Each frame is (2 x 4 + 4 analog) int16s = 24 bytes, from byte 1024 (block 3): 58 bytes hold 2 frames.
  file.data.resize(24 * 2 + 10);
  EXPECT_EQ(message_of(build_c3d(file)), "x.c3d: offset 1082: the file holds 2 of the 3 frames its parameters give");
  file.params.erase(file.params.begin() + 3);  // POINT:FRAMES: the header's 1 to 3 decide
  EXPECT_EQ(message_of(build_c3d(file)), "x.c3d: offset 1082: the file holds 2 of the 3 frames its header gives");
}

// Every prefix of a real file's first 16 KB, and 300 copies with a few bytes of the header or parameters changed,
// are read or refused; the sanitizers see any read past the buffer.
TEST(C3dSynthetic, TruncatedAndMutatedFilesAreReadOrRefused) {
  const std::string real = read_data_file("c3d/Qualisys.c3d");
  ASSERT_GT(real.size(), 16384u);
  for (size_t size = 0; size <= 16384; size += 61) {
    const Result<MarkerCapture> c = read_c3d(std::string_view(real).substr(0, size), "cut.c3d");
    EXPECT_FALSE(c.ok()) << size;
  }
  uint32_t state = 12345;
  auto next = [&state] { return state = state * 1664525u + 1013904223u; };
  int read = 0;
  for (int k = 0; k < 300; ++k) {
    std::string bytes = real;
    for (int change = 0; change < 3; ++change) bytes[next() % 14336] = static_cast<char>(next() >> 24);
    read += read_c3d(bytes, "mutated.c3d").ok();
  }
  EXPECT_GT(read, 0);  // most changes touch bytes that do not matter
}

}  // namespace
}  // namespace mw::testing
